// Shared by the controller tests: the scalar types, the gains the closed-loop tests use on the
// worm arm's axis, and a runner that puts a Pid<T> in the loop with the plant.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "plant.hpp"
#include "tendril/control/pid.hpp"

namespace tendril::control::test {

using Scalars = ::testing::Types<float, double>;

// The closed-loop tests' gains for a worm-arm axis (rad in, V out), tuned on worm_axis_plant():
// kp 200 V/rad, ki 200 V/(rad s), kd 6 V s/rad, a 2 ms derivative filter, +-22 V (24 V supply
// less the L298N's 2 V), no rate limit, conditional integration only, no feed-forward.
// These are test gains for an assumed plant, not the arm's: those belong in its model file
// once measured.
template <typename T>
constexpr PidGains<T> worm_test_gains() {
  return PidGains<T>{T(200), T(200), T(6), T(0.002), T(-22), T(22), T(0), T(0), T(0), false};
}

// The same without the integral: the paper's structure (a PD) with our derivative.
template <typename T>
constexpr PidGains<T> worm_test_pd_gains() {
  PidGains<T> g = worm_test_gains<T>();
  g.ki = 0;
  return g;
}

using Reference = std::function<void(double, double&, double&)>;

inline Reference constant(double r) {
  return [r](double, double& p, double& v) {
    p = r;
    v = 0;
  };
}

// Pid<T> on `plant` at period `dt_s`, the plant in double.
template <typename T>
std::vector<Sample> run_pid(Pid<T>& pid, MotorPlant& plant, double duration_s, double dt_s,
                            const Reference& ref,
                            const std::function<void(double, MotorPlant&)>& on_step = nullptr) {
  return simulate(
      plant, duration_s, dt_s, ref,
      [&](double, double r, double y, double v) {
        return static_cast<double>(pid.step(static_cast<T>(r), static_cast<T>(y),
                                            static_cast<T>(dt_s), static_cast<T>(v)));
      },
      on_step);
}

// Tolerance for comparing values computed in T against exact ones of magnitude `scale`.
template <typename T>
constexpr double tol(double scale) {
  return (sizeof(T) == sizeof(float) ? 2e-5 : 1e-12) * (scale > 1 ? scale : 1);
}

}  // namespace tendril::control::test
