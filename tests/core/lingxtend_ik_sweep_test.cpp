// The paper's 1 mm sweep against the closed-form family: every configuration the sweep finds
// lies in an interval, and every grid point inside an interval is found by the sweep, for
// reachable targets and for targets anywhere around the arm (reachable or not).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "lingxtend_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_ik_sweep.hpp"

namespace tendril::lingxtend {
namespace {

constexpr usize kCapacity = 2 * 801;

// The sweep's output: every grid point on both branches (too big for the stack).
template <typename T>
struct Buffer {
  SweepSolution<T> s[kCapacity];
};

// A target anywhere in a box around the arm's workspace, most of them unreachable.
template <typename T>
Target<T> random_target(std::mt19937_64& rng) {
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  return Target<T>{
      {{static_cast<T>(u(-0.5, 1.7)), static_cast<T>(u(-0.4, 0.7)), static_cast<T>(u(0.0, 0.7))}},
      static_cast<T>(u(-M_PI / 2, M_PI / 2)),
      static_cast<T>(u(-M_PI, M_PI))};
}

template <typename T>
bool in_family(const IkFamily<T>& f, double s1, Elbow e, double tol) {
  for (usize i = 0; i < f.count; ++i)
    if (f.interval[i].elbow == e && s1 >= f.interval[i].s1_min_m - tol &&
        s1 <= f.interval[i].s1_max_m + tol)
      return true;
  return false;
}

struct Agreement {
  long targets = 0;
  long sweep_solutions = 0;
  long grid_points_checked = 0;
};

// Compares the sweep and the family on one target; `tol` is how close to an interval's end a
// grid point may be and still be counted either way (at least limit_tolerance(), within which
// both accept a configuration past a limit).
template <typename T>
void compare(const Model<T>& m, const Target<T>& t, double tol, double tip_tol, Agreement& a,
             Buffer<T>& buf) {
  SweepSolution<T>(&out)[kCapacity] = buf.s;
  const SweepResult r = sweep(m, t, out);
  ASSERT_EQ(r.status, Status::Ok);
  ASSERT_EQ(r.count, r.found);
  const IkFamily<T> f = solve(m, t);
  ++a.targets;
  a.sweep_solutions += static_cast<long>(r.count);
  // Sweep -> family.
  for (usize i = 0; i < r.count; ++i) {
    const SweepSolution<T>& s = out[i];
    ASSERT_TRUE(in_family(f, static_cast<double>(s.q[0]), s.elbow, tol))
        << "sweep solution s1 = " << s.q[0] << " (" << elbow_name(s.elbow)
        << ") outside the family (" << status_name(f.status) << ", "
        << constraint_name(f.limit.constraint) << ")";
    ASSERT_FALSE(check_limits(m, s.q).violated);
    const Endpoint<T> e = forward(m, s.q);
    double d = 0;
    for (int k = 0; k < 3; ++k) d += std::pow(static_cast<double>(e.p_m[k] - t.p_m[k]), 2);
    ASSERT_LE(std::sqrt(d), tip_tol);
  }
  // Family -> sweep: every grid point inside an interval (away from its ends) was found.
  bool found_at[801][2] = {};
  for (usize i = 0; i < r.count; ++i) {
    const long g = std::lround(static_cast<double>(out[i].q[0]) * 1000);
    ASSERT_NEAR(static_cast<double>(out[i].q[0]), static_cast<double>(g) * 1e-3, tol + 1e-12);
    found_at[g][out[i].elbow == Elbow::Positive ? 0 : 1] = true;
  }
  for (usize k = 0; k < f.count; ++k) {
    const SliderInterval<T>& iv = f.interval[k];
    const long g0 = static_cast<long>(std::ceil((static_cast<double>(iv.s1_min_m) + tol) * 1000));
    const long g1 = static_cast<long>(std::floor((static_cast<double>(iv.s1_max_m) - tol) * 1000));
    for (long g = std::max(g0, 0L); g <= std::min(g1, 800L); ++g) {
      ASSERT_TRUE(found_at[g][iv.elbow == Elbow::Positive ? 0 : 1])
          << "grid point " << g << " mm (" << elbow_name(iv.elbow)
          << ") in the family, not in the sweep";
      ++a.grid_points_checked;
    }
  }
}

TEST(LingxtendIkSweep, ThePapersGridCoversSlider1sWholeTravel) {
  const auto m = default_model<double>();
  const SweepOptions<double> o = paper_sweep<double>();
  EXPECT_EQ(o.from_m, 0.0);
  EXPECT_NEAR(o.from_m + o.step_m * (o.steps - 1), slider1_travel(m, min_span(m)).max, 1e-12);
}

TEST(LingxtendIkSweep, AgreesWithTheFamilyOnReachableTargets) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed());
  auto buf = std::make_unique<Buffer<double>>();
  Agreement a;
  const long count = test::sweep_count(100000) / 10;
  for (long n = 0; n < count; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    compare(m, Target<double>{forward(m, q).p_m, q[4], q[5]}, 1e-9, 1e-9, a, *buf);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(a.sweep_solutions, 100 * count);  // the families are wide: hundreds of mm of rail
  EXPECT_GT(a.grid_points_checked, 100 * count);
}

TEST(LingxtendIkSweep, AgreesWithTheFamilyAnywhere) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 1);
  auto buf = std::make_unique<Buffer<double>>();
  Agreement a;
  long empty = 0;
  for (long n = 0; n < 10000; ++n) {
    const Target<double> t = random_target<double>(rng);
    compare(m, t, 1e-9, 1e-9, a, *buf);
    if (HasFatalFailure()) return;
    if (solve(m, t).status != Status::Ok) ++empty;
  }
  EXPECT_GT(empty, 1000);  // the box holds plenty of unreachable targets
  EXPECT_LT(empty, 9000);
}

TEST(LingxtendIkSweep, AgreesInFloat) {
  const auto m = default_model<float>();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  auto buf = std::make_unique<Buffer<float>>();
  Agreement a;
  for (long n = 0; n < 2000; ++n) {
    const Inputs<float> q = random_inputs(m, rng);
    // The paper's eq. 14 takes theta1 through acos, which loses half the digits where its
    // argument nears 1 (the reach's edge): in float its configurations are good to ~0.1 mm.
    compare(m, Target<float>{forward(m, q).p_m, q[4], q[5]}, 5e-5, 5e-4, a, *buf);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(a.sweep_solutions, 100 * 2000);
}

TEST(LingxtendIkSweep, ASmallBufferCountsWhatItDrops) {
  const auto m = default_model<double>();
  const Target<double> t{{{0.6, 0.151 + 0.25, 0.40}}, 0.5, 0};
  SweepSolution<double> few[3];
  const SweepResult r = sweep(m, t, few);
  EXPECT_EQ(r.count, 3u);
  EXPECT_GT(r.found, 3u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sweep(m, Target<double>{{{nan, 0, 0}}, 0, 0}, few).status, Status::InvalidArgument);
}

}  // namespace
}  // namespace tendril::lingxtend
