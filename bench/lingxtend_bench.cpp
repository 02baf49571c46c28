// Benchmarks of the LingXtend arm's kinematics, and their section of the summary: the
// closed-form IK family against the paper's 1 mm sweep on the same seeded targets, and an
// untimed check that the two agree on every one of them.
//
// The benchmarks register themselves (Google Benchmark's static registration), so the worm-drive
// arm's registration in benchmarks.cpp needs no change. Inputs go through
// benchmark::DoNotOptimize before each call and results after it, as in benchmarks.cpp.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "summary.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_ik_choose.hpp"
#include "tendril/arms/lingxtend_ik_sweep.hpp"

namespace tendril::bench {
namespace {

namespace lx = tendril::lingxtend;

// The closed form must beat the paper's sweep by at least this factor.
constexpr double kLingxtendTargetSpeedup = 100;

constexpr std::size_t kTargets = 1024;  // a power of two: the benchmarks cycle with a mask
constexpr std::size_t kTargetMask = kTargets - 1;
constexpr std::uint64_t kTargetSeed = 20240611;
constexpr std::size_t kSweepCapacity = 2 * 801;  // every grid point on both branches

template <typename T>
struct Names;
template <>
struct Names<double> {
  static constexpr const char* forward = "lingxtend::forward<double>";
  static constexpr const char* jacobian = "lingxtend::jacobian<double>";
  static constexpr const char* solve = "lingxtend::solve<double>";
  static constexpr const char* inverse = "lingxtend::inverse<double>(nearest)";
  static constexpr const char* sweep = "lingxtend::sweep<double>(paper, 1 mm)";
};
template <>
struct Names<float> {
  static constexpr const char* forward = "lingxtend::forward<float>";
  static constexpr const char* jacobian = "lingxtend::jacobian<float>";
  static constexpr const char* solve = "lingxtend::solve<float>";
  static constexpr const char* inverse = "lingxtend::inverse<float>(nearest)";
  static constexpr const char* sweep = "lingxtend::sweep<float>(paper, 1 mm)";
};

// Seeded configurations inside every limit and the targets (tip, pitch, roll) they reach.
struct Targets {
  std::array<lx::Inputs<double>, kTargets> q;
  std::array<lx::Target<double>, kTargets> t;
  std::array<lx::Inputs<float>, kTargets> q_f;  // rounded to float
  std::array<lx::Target<float>, kTargets> t_f;

  template <typename T>
  const std::array<lx::Inputs<T>, kTargets>& inputs() const {
    if constexpr (std::is_same_v<T, double>)
      return q;
    else
      return q_f;
  }
  template <typename T>
  const std::array<lx::Target<T>, kTargets>& targets() const {
    if constexpr (std::is_same_v<T, double>)
      return t;
    else
      return t_f;
  }
};

std::unique_ptr<Targets> build_targets() {
  auto d = std::make_unique<Targets>();
  const lx::Model<double> m = lx::default_model<double>();
  std::mt19937_64 rng(kTargetSeed);
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (std::size_t i = 0; i < kTargets; ++i) {
    const double span = u(lx::min_span(m), lx::max_span(m));
    const double s1 = u(0, lx::slider1_travel(m, span).max);
    lx::Inputs<double> q{{s1, s1 + span, 0, 0, 0, 0}};
    for (int k = 0; k < 4; ++k) q[2 + k] = u(m.joint_rad[k].min, m.joint_rad[k].max);
    d->q[i] = q;
    d->t[i] = lx::Target<double>{lx::forward(m, q).p_m, q[4], q[5]};
    for (int k = 0; k < 6; ++k) d->q_f[i][k] = static_cast<float>(q[k]);
    for (int k = 0; k < 3; ++k) d->t_f[i].p_m[k] = static_cast<float>(d->t[i].p_m[k]);
    d->t_f[i].pitch_rad = static_cast<float>(q[4]);
    d->t_f[i].roll_rad = static_cast<float>(q[5]);
  }
  return d;
}

const Targets& targets() {
  static const std::unique_ptr<Targets> d = build_targets();
  return *d;
}

template <typename T>
lx::Model<T> runtime_model() {
  lx::Model<T> m = lx::default_model<T>();
  benchmark::DoNotOptimize(m);
  return m;
}

template <typename T>
void bm_forward(benchmark::State& state) {
  const lx::Model<T> m = runtime_model<T>();
  const auto& qs = targets().inputs<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    lx::Inputs<T> q = qs[i];
    benchmark::DoNotOptimize(q);
    lx::Endpoint<T> e = lx::forward(m, q);
    benchmark::DoNotOptimize(e);
    i = (i + 1) & kTargetMask;
  }
}

template <typename T>
void bm_jacobian(benchmark::State& state) {
  const lx::Model<T> m = runtime_model<T>();
  const auto& qs = targets().inputs<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    lx::Inputs<T> q = qs[i];
    benchmark::DoNotOptimize(q);
    lx::Mat6<T> j{};
    Status s = lx::jacobian(m, q, j);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(j);
    i = (i + 1) & kTargetMask;
  }
}

template <typename T>
void bm_solve(benchmark::State& state) {
  const lx::Model<T> m = runtime_model<T>();
  const auto& ts = targets().targets<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    lx::Target<T> t = ts[i];
    benchmark::DoNotOptimize(t);
    lx::IkFamily<T> f = lx::solve(m, t);
    benchmark::DoNotOptimize(f);
    i = (i + 1) & kTargetMask;
  }
}

template <typename T>
void bm_inverse(benchmark::State& state) {
  const lx::Model<T> m = runtime_model<T>();
  const auto& ts = targets().targets<T>();
  const auto& qs = targets().inputs<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    lx::Target<T> t = ts[i];
    // From the previous target's configuration, as a controller tracking a path would be.
    const lx::ChooseOptions<T> o{lx::Policy::Nearest, qs[(i + kTargetMask) & kTargetMask], 0};
    benchmark::DoNotOptimize(t);
    lx::Choice<T> c = lx::inverse(m, t, o);
    benchmark::DoNotOptimize(c);
    i = (i + 1) & kTargetMask;
  }
}

template <typename T>
struct SweepBuffer {
  lx::SweepSolution<T> s[kSweepCapacity];
};

template <typename T>
void bm_sweep(benchmark::State& state) {
  const lx::Model<T> m = runtime_model<T>();
  const auto& ts = targets().targets<T>();
  auto buf = std::make_unique<SweepBuffer<T>>();
  std::size_t i = 0;
  for (auto _ : state) {
    lx::Target<T> t = ts[i];
    benchmark::DoNotOptimize(t);
    lx::SweepResult r = lx::sweep(m, t, buf->s);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(buf->s[0]);
    i = (i + 1) & kTargetMask;
  }
}

BENCHMARK_TEMPLATE(bm_forward, double)->Name(Names<double>::forward)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_forward, float)->Name(Names<float>::forward)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_jacobian, double)
    ->Name(Names<double>::jacobian)
    ->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_jacobian, float)->Name(Names<float>::jacobian)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_solve, double)->Name(Names<double>::solve)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_solve, float)->Name(Names<float>::solve)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_inverse, double)->Name(Names<double>::inverse)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_inverse, float)->Name(Names<float>::inverse)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(bm_sweep, double)->Name(Names<double>::sweep)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_sweep, float)->Name(Names<float>::sweep)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// Agreement of the family and the sweep on the benchmark's targets (untimed)

struct Agreement {
  std::size_t total = 0;
  std::size_t agreed = 0;  // sweep inside the family, the family's grid points swept
  std::size_t sweep_solutions = 0;
  double max_tip_error_m = 0;  // the family's members: ends and middle of every interval
  double tolerance_m = 0;
};

template <typename T>
Agreement agreement(double tol_m) {
  const lx::Model<T> m = lx::default_model<T>();
  const lx::Model<double> md = lx::default_model<double>();
  auto buf = std::make_unique<SweepBuffer<T>>();
  Agreement a;
  a.tolerance_m = tol_m;
  for (std::size_t i = 0; i < kTargets; ++i) {
    const lx::Target<T>& t = targets().targets<T>()[i];
    const lx::IkFamily<T> f = lx::solve(m, t);
    const lx::SweepResult r = lx::sweep(m, t, buf->s);
    ++a.total;
    a.sweep_solutions += r.count;
    auto inside = [&](double s1, lx::Elbow e, double tol) {
      for (std::size_t k = 0; k < f.count; ++k)
        if (f.interval[k].elbow == e && s1 >= f.interval[k].s1_min_m - tol &&
            s1 <= f.interval[k].s1_max_m + tol)
          return true;
      return false;
    };
    bool ok = f.status == Status::Ok && r.count == r.found;
    bool swept[801][2] = {};
    for (std::size_t k = 0; k < r.count && ok; ++k) {
      const double s1 = static_cast<double>(buf->s[k].q[0]);
      ok = inside(s1, buf->s[k].elbow, tol_m);
      const long g = std::lround(s1 * 1000);
      if (g >= 0 && g <= 800) swept[g][buf->s[k].elbow == lx::Elbow::Positive ? 0 : 1] = true;
    }
    for (std::size_t k = 0; k < f.count && ok; ++k) {
      const lx::SliderInterval<T>& iv = f.interval[k];
      const long g0 =
          static_cast<long>(std::ceil((static_cast<double>(iv.s1_min_m) + tol_m) * 1000));
      const long g1 =
          static_cast<long>(std::floor((static_cast<double>(iv.s1_max_m) - tol_m) * 1000));
      for (long g = std::max(g0, 0L); g <= std::min(g1, 800L) && ok; ++g)
        ok = swept[g][iv.elbow == lx::Elbow::Positive ? 0 : 1];
      for (const T s1 : {iv.s1_min_m, iv.s1_max_m, (iv.s1_min_m + iv.s1_max_m) / 2}) {
        const lx::Member<T> mem = lx::member(m, f, s1, iv.elbow);
        if (mem.status != Status::Ok) {
          ok = false;
          break;
        }
        lx::Inputs<double> q{};
        for (int j = 0; j < 6; ++j) q[j] = static_cast<double>(mem.q[j]);
        const Vec3<double> p = lx::forward(md, q).p_m;
        const double e =
            std::hypot(p[0] - static_cast<double>(t.p_m[0]), p[1] - static_cast<double>(t.p_m[1]),
                       p[2] - static_cast<double>(t.p_m[2]));
        a.max_tip_error_m = std::fmax(a.max_tip_error_m, e);
        ok = ok && e <= tol_m;
      }
    }
    if (ok) ++a.agreed;
  }
  return a;
}

void time_line(std::ostream& out, const RecordingReporter& rec, const char* name) {
  const double ns = rec.cpu_ns_per_call(name);
  char buf[112];
  if (ns < 0) {
    std::snprintf(buf, sizeof buf, "  %-40s    (not run)\n", name);
  } else if (ns < 1e4) {
    std::snprintf(buf, sizeof buf, "  %-40s%10.1f ns\n", name, ns);
  } else {
    std::snprintf(buf, sizeof buf, "  %-40s%10.2f us\n", name, ns / 1e3);
  }
  out << buf;
}

}  // namespace

bool print_lingxtend_summary(std::ostream& out, const RecordingReporter& rec) {
  out << "\nLingXtend: CPU time per call (median of the repetitions), " << kTargets
      << " seeded reachable targets (tool tip, pitch, roll), cycled\n";
  for (const char* n :
       {Names<double>::forward, Names<double>::jacobian, Names<double>::solve,
        Names<double>::inverse, Names<double>::sweep, Names<float>::forward, Names<float>::jacobian,
        Names<float>::solve, Names<float>::inverse, Names<float>::sweep})
    time_line(out, rec, n);

  out << "Speed-up of lingxtend::solve (the closed-form family) over the paper's 1 mm sweep "
         "(sweep time / ours):";
  bool any = false, met = true;
  const char* sep = " ";
  for (const auto& [label, ours, paper] :
       {std::tuple{"double", Names<double>::solve, Names<double>::sweep},
        std::tuple{"float", Names<float>::solve, Names<float>::sweep}}) {
    const double ours_ns = rec.cpu_ns_per_call(ours), paper_ns = rec.cpu_ns_per_call(paper);
    out << sep << label;
    sep = ", ";
    if (ours_ns < 0 || paper_ns < 0) {
      out << " not measured (" << (ours_ns < 0 ? ours : paper) << " did not run)";
      continue;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.0fx", paper_ns / ours_ns);
    out << buf;
    any = true;
    met = met && paper_ns / ours_ns >= kLingxtendTargetSpeedup;
  }
  if (any) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "; target >= %.0fx: ", kLingxtendTargetSpeedup);
    out << buf << (met ? "met" : "NOT met");
  }
  out << "\n";

  const Agreement ad = agreement<double>(1e-9), af = agreement<float>(5e-5);
  out << "Family and sweep agree (every sweep solution in an interval, every grid point of an "
         "interval swept,\nevery interval's ends and middle on the target):\n";
  for (const auto& [label, a] : {std::pair{"double", &ad}, std::pair{"float", &af}}) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "  %-6s %4zu/%zu targets, %zu sweep solutions; largest tip error %.1e m "
                  "(tolerance %.0e m)\n",
                  label, a->agreed, a->total, a->sweep_solutions, a->max_tip_error_m,
                  a->tolerance_m);
    out << buf;
  }
  const bool ok = ad.agreed == ad.total && af.agreed == af.total;
  if (!ok) out << "FAILED: lingxtend::solve and the paper's sweep disagree\n";
  return ok;
}

}  // namespace tendril::bench
