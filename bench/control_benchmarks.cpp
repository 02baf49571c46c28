// One control cycle of the worm arm's joint controller, double and float: three PIDs on the
// drive axes (derivative filter, anti-windup, rate limit and feed-forward all on), alone and as
// the whole chain from encoder counts to H-bridge duties. Measurements follow a seeded random
// walk so that every branch (saturation, rate limit) is exercised.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/control/hbridge.hpp"
#include "tendril/control/pid.hpp"
#include "tendril/control/worm_drive_output.hpp"

namespace tendril::bench {
namespace {

constexpr std::size_t kCycles = 4096;

template <typename T>
control::PidGains<T> gains() {
  return control::PidGains<T>{T(200), T(200), T(6),   T(0.002), T(-22),
                              T(22),  T(5000), T(10), T(13.6),  false};
}

struct Cycle {
  double setpoint[3];
  double measured[3];
  int counts[3];
};

const std::vector<Cycle>& cycles() {
  static const std::vector<Cycle> v = [] {
    std::mt19937_64 rng(515151);
    std::normal_distribution<double> step(0, 0.01);
    std::vector<Cycle> out(kCycles);
    double s[3] = {0, 0, 0}, m[3] = {0, 0, 0};
    for (Cycle& c : out) {
      for (int i = 0; i < 3; ++i) {
        s[i] += step(rng);
        m[i] += 0.5 * (s[i] - m[i]) + step(rng) * 0.1;
        c.setpoint[i] = s[i];
        c.measured[i] = m[i];
        c.counts[i] = static_cast<int>(m[i] * 20533.33 / 6.2832);
      }
    }
    return out;
  }();
  return v;
}

template <typename T>
void bm_three_pids(benchmark::State& state) {
  control::Pid<T> pid[3];
  for (auto& p : pid) p.set_gains(gains<T>());
  const auto& cs = cycles();
  std::size_t k = 0;
  const T dt = T(0.001);
  for (auto _ : state) {
    const Cycle& c = cs[k];
    T u[3];
    for (int i = 0; i < 3; ++i) {
      T sp = static_cast<T>(c.setpoint[i]), me = static_cast<T>(c.measured[i]);
      benchmark::DoNotOptimize(sp);
      benchmark::DoNotOptimize(me);
      u[i] = pid[i].step(sp, me, dt, T(0.1));
    }
    benchmark::DoNotOptimize(u);
    k = (k + 1) % kCycles;
  }
}

template <typename T>
void bm_counts_to_duty(benchmark::State& state) {
  const worm3dof::Model<T> m = worm3dof::default_model<T>();
  control::Pid<T> pid[3];
  const control::HBridgeParams<T> hb = control::l298n_worm_arm_params<T>();
  const control::HBridgeParams<T> bridges[3] = {hb, hb, hb};
  for (auto& p : pid) p.set_gains(control::with_bridge_limits(gains<T>(), hb));
  const auto& cs = cycles();
  std::size_t k = 0;
  const T dt = T(0.001);
  for (auto _ : state) {
    const Cycle& c = cs[k];
    i32 counts[3] = {c.counts[0], c.counts[1], c.counts[2]};
    benchmark::DoNotOptimize(counts);
    const Vec3<T> measured = control::worm_axis_measurements(m, counts);
    Vec3<T> volts{};
    for (int i = 0; i < 3; ++i)
      volts[i] = pid[i].step(static_cast<T>(c.setpoint[i]), measured[i], dt, T(0));
    control::WormBridgeCommands cmd = control::worm_bridge_commands(bridges, volts);
    benchmark::DoNotOptimize(cmd);
    k = (k + 1) % kCycles;
  }
}

BENCHMARK(bm_three_pids<double>)->Name("control::Pid<double> x3 step");
BENCHMARK(bm_three_pids<float>)->Name("control::Pid<float> x3 step");
BENCHMARK(bm_counts_to_duty<double>)->Name("control: counts -> 3 PIDs -> duties <double>");
BENCHMARK(bm_counts_to_duty<float>)->Name("control: counts -> 3 PIDs -> duties <float>");

}  // namespace
}  // namespace tendril::bench
