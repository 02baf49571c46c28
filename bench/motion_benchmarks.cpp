// Jerk-limited profile generation: one axis, six synchronised axes, the closed-form
// rest-to-rest case, and sampling a trajectory in a control cycle; double and float.
// Inputs are 1024 seeded random state-to-state problems (limits over two decades, start
// and target states inside them), cycled; each goes through benchmark::DoNotOptimize.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "tendril/motion/otg.hpp"
#include "tendril/motion/rest_to_rest.hpp"
#include "tendril/motion/scurve.hpp"

namespace tendril::bench {
namespace {

constexpr std::size_t kProblems = 1024;

template <typename T>
motion::AxisInput<T> random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  auto decade = [&] { return std::pow(10.0, u(rng)); };
  const double V = decade(), A = decade(), J = decade();
  const double a = std::min(A, std::sqrt(2 * J * V)) * u(rng);
  const double coast = a * std::fabs(a) / (2 * J);
  const double lo = std::max(-V, -V - coast), hi = std::min(V, V - coast);
  const double v = lo + (hi - lo) * (u(rng) + 1) / 2;
  return motion::AxisInput<T>{{static_cast<T>(5 * u(rng)), static_cast<T>(v), static_cast<T>(a)},
                              static_cast<T>(5 * u(rng)),
                              static_cast<T>(0.5 * V * u(rng)),
                              {static_cast<T>(V), static_cast<T>(A), static_cast<T>(J)}};
}

template <typename T>
const std::vector<motion::AxisInput<T>>& axis_problems() {
  static const std::vector<motion::AxisInput<T>> v = [] {
    std::mt19937_64 rng(424242);
    std::vector<motion::AxisInput<T>> out;
    for (std::size_t i = 0; i < kProblems; ++i) out.push_back(random_input<T>(rng));
    return out;
  }();
  return v;
}

template <typename T>
const std::vector<motion::Input<T, 6>>& six_axis_problems() {
  static const std::vector<motion::Input<T, 6>> v = [] {
    std::mt19937_64 rng(434343);
    std::vector<motion::Input<T, 6>> out;
    for (std::size_t i = 0; i < kProblems; ++i) {
      motion::Input<T, 6> in{};
      in.synchronize = true;
      for (std::size_t k = 0; k < 6; ++k) {
        const motion::AxisInput<T> a = random_input<T>(rng);
        in.current_position[k] = a.start.p;
        in.current_velocity[k] = a.start.v;
        in.current_acceleration[k] = a.start.a;
        in.target_position[k] = a.target_p;
        in.target_velocity[k] = a.target_v;
        in.max_velocity[k] = a.limits.v_max;
        in.max_acceleration[k] = a.limits.a_max;
        in.max_jerk[k] = a.limits.j_max;
      }
      out.push_back(in);
    }
    return out;
  }();
  return v;
}

template <typename T>
void bm_scurve_1_axis(benchmark::State& state) {
  const auto& ps = axis_problems<T>();
  std::size_t i = 0;
  for (auto _ : state) {
    motion::AxisInput<T> in = ps[i];
    benchmark::DoNotOptimize(in);
    motion::AxisResult<T> r = motion::time_optimal(in);
    benchmark::DoNotOptimize(r);
    i = (i + 1) % kProblems;
  }
}

template <typename T>
void bm_scurve_6_axes(benchmark::State& state) {
  const auto& ps = six_axis_problems<T>();
  std::size_t i = 0;
  motion::Trajectory<T, 6> tr{};
  for (auto _ : state) {
    motion::Input<T, 6> in = ps[i];
    benchmark::DoNotOptimize(in);
    motion::CalculationError e = motion::calculate(in, tr);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(tr);
    i = (i + 1) % kProblems;
  }
}

template <typename T>
void bm_rest_to_rest(benchmark::State& state) {
  const auto& ps = axis_problems<T>();
  std::size_t i = 0;
  motion::AxisProfile<T> p;
  for (auto _ : state) {
    motion::AxisInput<T> in = ps[i];
    benchmark::DoNotOptimize(in);
    motion::rest_to_rest(in.start.p, in.target_p - in.start.p, in.limits, p);
    benchmark::DoNotOptimize(p);
    i = (i + 1) % kProblems;
  }
}

template <typename T>
void bm_sample_6_axes(benchmark::State& state) {
  motion::Trajectory<T, 6> tr{};
  motion::calculate(six_axis_problems<T>()[0], tr);
  T t = 0;
  const T step = tr.duration / 1000;
  T p[6], v[6], a[6];
  for (auto _ : state) {
    benchmark::DoNotOptimize(t);
    tr.at_time(t, p, v, a);
    benchmark::DoNotOptimize(p);
    t = t + step > tr.duration ? 0 : t + step;
  }
}

BENCHMARK(bm_scurve_1_axis<double>)->Name("motion::time_optimal<double> (1 axis)");
BENCHMARK(bm_scurve_1_axis<float>)->Name("motion::time_optimal<float> (1 axis)");
BENCHMARK(bm_scurve_6_axes<double>)->Name("motion::calculate<double,6> (synchronised)");
BENCHMARK(bm_scurve_6_axes<float>)->Name("motion::calculate<float,6> (synchronised)");
BENCHMARK(bm_rest_to_rest<double>)->Name("motion::rest_to_rest<double>");
BENCHMARK(bm_rest_to_rest<float>)->Name("motion::rest_to_rest<float>");
BENCHMARK(bm_sample_6_axes<double>)->Name("motion::Trajectory<double,6>::at_time");

}  // namespace
}  // namespace tendril::bench
