// One call per iteration, cycling through the seeded data set. Inputs go through
// benchmark::DoNotOptimize before the call and results after it, so neither the call nor the
// data can be folded away; the model is laundered the same way once, as if it had been read
// from models/worm3dof.yaml at run time.
#include "benchmarks.hpp"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>

#include "dataset.hpp"
#include "kdl_lma.hpp"
#include "oracle/worm3dof_kdl.hpp"
#include "tendril/arms/worm3dof.hpp"

namespace tendril::bench {
namespace {

template <typename T>
worm3dof::Model<T> runtime_model() {
  worm3dof::Model<T> m = worm3dof::default_model<T>();
  benchmark::DoNotOptimize(m);
  return m;
}

template <typename T>
void bm_forward(benchmark::State& state) {
  const worm3dof::Model<T> m = runtime_model<T>();
  const auto& qs = dataset().joints<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    worm3dof::Joints<T> q = qs[i];
    benchmark::DoNotOptimize(q);
    worm3dof::Endpoint<T> e = worm3dof::forward(m, q);
    benchmark::DoNotOptimize(e);
    i = (i + 1) & kSampleMask;
  }
}

template <typename T>
void bm_pose(benchmark::State& state) {
  const worm3dof::Model<T> m = runtime_model<T>();
  const auto& qs = dataset().joints<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    worm3dof::Joints<T> q = qs[i];
    benchmark::DoNotOptimize(q);
    Mat4<T> h = worm3dof::pose(m, q);
    benchmark::DoNotOptimize(h);
    i = (i + 1) & kSampleMask;
  }
}

template <typename T>
void bm_inverse(benchmark::State& state) {
  const worm3dof::Model<T> m = runtime_model<T>();
  const auto& ps = dataset().targets<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    Vec3<T> p = ps[i];
    benchmark::DoNotOptimize(p);
    worm3dof::IkResult<T> r = worm3dof::inverse(m, p);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & kSampleMask;
  }
}

template <typename T>
void bm_jacobian(benchmark::State& state) {
  const worm3dof::Model<T> m = runtime_model<T>();
  const auto& qs = dataset().joints<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    worm3dof::Joints<T> q = qs[i];
    benchmark::DoNotOptimize(q);
    Mat4<T> j = worm3dof::jacobian(m, q);
    benchmark::DoNotOptimize(j);
    i = (i + 1) & kSampleMask;
  }
}

// KDL's Levenberg-Marquardt IK on the same chain and targets, position only, from the
// canonical posture every time. The solver is built outside the loop (its constructor is the
// only place it allocates).
void bm_kdl_lma(benchmark::State& state) {
  const Dataset& d = dataset();
  const KDL::Chain chain = oracle::worm3dof_kdl_chain();
  const auto solver = make_lma(chain);
  const KDL::JntArray seed = lma_seed();
  KDL::JntArray q_out(4);
  std::size_t i = 0;
  std::int64_t lm_iterations = 0;
  for (auto _ : state) {
    KDL::Frame goal = d.goal[i];
    benchmark::DoNotOptimize(goal);
    int rc = solver->CartToJnt(seed, goal, q_out);
    benchmark::DoNotOptimize(rc);
    benchmark::DoNotOptimize(q_out.data);
    lm_iterations += solver->lastNrOfIter;
    i = (i + 1) & kSampleMask;
  }
  state.counters["lm_iter"] =
      benchmark::Counter(static_cast<double>(lm_iterations), benchmark::Counter::kAvgIterations);
}

template <typename T>
void register_core() {
  benchmark::RegisterBenchmark(Names<T>::forward, bm_forward<T>)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(Names<T>::pose, bm_pose<T>)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(Names<T>::inverse, bm_inverse<T>)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark(Names<T>::jacobian, bm_jacobian<T>)->Unit(benchmark::kNanosecond);
}

}  // namespace

void register_benchmarks() {
  register_core<double>();
  register_core<float>();
  benchmark::RegisterBenchmark(kKdlLmaName, bm_kdl_lma)->Unit(benchmark::kMicrosecond);
}

}  // namespace tendril::bench
