// The Monte Carlo workspace of both arms (host/analysis/workspace.hpp): forward kinematics per
// core through the analysis interface, the whole sampler (FK, statistics and occupancy bitmaps)
// on one core, and the sampler on every core. The target is 20 million worm3dof samples per
// second per core. A 1e8-sample run is `tendril analyze workspace --samples 1e8`;
// here the largest run is 1e7 samples so that `./run bench` stays quick.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/host/analysis/lingxtend_arm.hpp"
#include "tendril/host/analysis/random.hpp"
#include "tendril/host/analysis/workspace.hpp"
#include "tendril/host/analysis/worm3dof_arm.hpp"

namespace tendril::bench {
namespace {

namespace an = host::analysis;

// Arm 0: worm3dof, arm 1: lingxtend.
const an::Arm& arm(std::int64_t which) {
  static const std::unique_ptr<an::Arm> worm =
      an::make_worm3dof_arm(worm3dof::default_model<double>());
  static const std::unique_ptr<an::Arm> lx =
      an::make_lingxtend_arm(lingxtend::default_model<double>());
  return which == 0 ? *worm : *lx;
}

// FK (with |det J| and the section coordinates) of batches of 256 seeded random configurations,
// as the sampler calls it.
void bm_workspace_fk(benchmark::State& state) {
  const an::WorkspaceModel& ws = arm(state.range(0)).workspace();
  const std::vector<an::Interval> box = ws.sample_box();
  const std::size_t dims = box.size();
  constexpr std::size_t k_batch = 256;
  an::Xoshiro256Plus rng(5, 0, 0);
  std::vector<double> q(k_batch * dims);
  for (std::size_t i = 0; i < k_batch; ++i)
    for (std::size_t a = 0; a < dims; ++a)
      q[i * dims + a] = box[a].min + (box[a].max - box[a].min) * rng.uniform();
  std::vector<an::WorkspaceSample> out(k_batch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    ws.evaluate(q.data(), k_batch, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * k_batch);
}

// The whole sampler: random draw, FK, envelope, sums, voxel and pixel bitmaps, the pilot run
// and the final counts. Items are samples; with threads = 1 the rate is per core. The
// hit-or-miss volume (an IK per point, a separate pass) is left out: this measures sampling.
void bm_workspace_sampler(benchmark::State& state) {
  an::WorkspaceOptions opt;
  opt.max_membership_points = 0;
  opt.samples = static_cast<std::uint64_t>(state.range(0));
  opt.threads = static_cast<unsigned>(state.range(1));
  const an::Arm& a = arm(state.range(2));
  for (auto _ : state) {
    const an::WorkspaceResult r = an::sample_workspace(a.workspace(), opt);
    benchmark::DoNotOptimize(r.volume_m3.estimate);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
  const unsigned cores =
      opt.threads != 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  state.counters["threads"] = cores;
  state.counters["samples_per_s_per_core"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(state.range(0)) / cores,
      benchmark::Counter::kIsRate);
}

BENCHMARK(bm_workspace_fk)->Name("workspace: worm3dof FK + |det J|, 256-sample batches")->Arg(0);
BENCHMARK(bm_workspace_fk)->Name("workspace: lingxtend FK + limits, 256-sample batches")->Arg(1);
BENCHMARK(bm_workspace_sampler)
    ->Name("workspace: worm3dof sampler, 1 core")
    ->Args({4000000, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(bm_workspace_sampler)
    ->Name("workspace: worm3dof sampler, every core, 1e7 samples")
    ->Args({10000000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(bm_workspace_sampler)
    ->Name("workspace: lingxtend sampler, 1 core")
    ->Args({1000000, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace tendril::bench
