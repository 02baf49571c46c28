// Random S-curve inputs and the checks every profile must pass.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tendril/motion/scurve.hpp"

namespace tendril::test {

// A random single-axis input: limits over two decades, start and target states inside them.
// Every third has a resting start, every other a resting target.
template <typename T>
motion::AxisInput<T> random_axis_input(std::mt19937_64& rng, long n) {
  std::uniform_real_distribution<double> u(-1, 1), lim(-1, 1);
  auto decade = [&] { return static_cast<T>(std::pow(10.0, lim(rng))); };
  motion::AxisInput<T> in{};
  in.limits = {decade(), decade(), decade()};
  const double V = in.limits.v_max, A = in.limits.a_max, J = in.limits.j_max;
  in.start.p = static_cast<T>(5 * u(rng));
  in.target_p = static_cast<T>(5 * u(rng));
  if (n % 3 != 0) {
    // A start state from which braking at once stays inside the velocity limit.
    const double a = std::min(A, std::sqrt(2 * J * V)) * u(rng);  // |coast| <= V
    const double coast = a * std::fabs(a) / (2 * J);
    const double lo = std::max(-V, -V - coast), hi = std::min(V, V - coast);
    in.start.a = static_cast<T>(a);
    in.start.v = static_cast<T>(lo + (hi - lo) * (u(rng) + 1) / 2);
  }
  if (n % 2 != 0) in.target_v = static_cast<T>(V * u(rng));
  return in;
}

// A random single-axis input that lands on the edges of the family: limits over four decades,
// a start acceleration of zero or at its largest, a start velocity at rest, at the limit or
// braking exactly onto it, a target velocity at rest, at +-V or equal to the start's, and a
// distance of zero, next to nothing, or far.
template <typename T>
motion::AxisInput<T> edge_axis_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, 5);
  auto decade = [&] { return std::pow(10.0, 2 * u(rng)); };
  const double V = decade(), A = decade(), J = decade();
  const double a_top = std::min(A, std::sqrt(2 * J * V));  // |coast| <= V
  const int ka = pick(rng);
  const double a = ka == 0 ? 0 : ka == 1 ? a_top : ka == 2 ? -a_top : a_top * u(rng);
  const double coast = a * std::fabs(a) / (2 * J);
  const double lo = std::max(-V, -V - coast), hi = std::min(V, V - coast);
  const int kv = pick(rng);
  const double v = std::clamp(kv == 0   ? lo
                              : kv == 1 ? hi
                              : kv == 2 ? 0.0
                                        : lo + (hi - lo) * (u(rng) + 1) / 2,
                              lo, hi);
  const int kf = pick(rng);
  const double vf = kf == 0 ? V : kf == 1 ? -V : kf == 2 ? 0.0 : kf == 3 ? v : V * u(rng);
  const int kd = pick(rng);
  const double dp = kd == 0   ? 0.0
                    : kd == 1 ? 1e-9 * u(rng)
                    : kd == 2 ? 1e-4 * u(rng)
                    : kd == 3 ? 100 * u(rng)
                              : 3 * u(rng);
  motion::AxisInput<T> in{};
  in.limits = {static_cast<T>(V), static_cast<T>(A), static_cast<T>(J)};
  in.start = {static_cast<T>(u(rng)), static_cast<T>(v), static_cast<T>(a)};
  in.target_p = static_cast<T>(double(in.start.p) + dp);
  in.target_v = static_cast<T>(vf);
  return in;
}

// Checks one profile: phases non-negative, |j|, |a|, |v| within the limits to `rel` relative,
// and the target state reached to `abs_tol`. Returns false (after reporting) on a failure.
template <typename T>
bool check_profile(const motion::AxisInput<T>& in, const motion::AxisProfile<T>& p, double rel,
                   double abs_tol, long n) {
  for (int k = 0; k < 7; ++k) {
    if (!(p.t[k] >= 0)) {
      ADD_FAILURE() << "sample " << n << ": phase " << k << " has duration " << p.t[k];
      return false;
    }
    if (std::fabs(p.j[k]) > in.limits.j_max * (1 + rel)) {
      ADD_FAILURE() << "sample " << n << ": jerk " << p.j[k] << " over " << in.limits.j_max;
      return false;
    }
  }
  T v_max, a_max;
  p.extremes(v_max, a_max);
  if (v_max > in.limits.v_max * (1 + rel) || a_max > in.limits.a_max * (1 + rel)) {
    ADD_FAILURE() << "sample " << n << ": |v| " << v_max << " of " << in.limits.v_max << ", |a| "
                  << a_max << " of " << in.limits.a_max;
    return false;
  }
  const motion::AxisState<T>& e = p.knot[7];
  const double err = std::max({std::fabs(double(e.p) - double(in.target_p)),
                               std::fabs(double(e.v) - double(in.target_v)), std::fabs(double(e.a))});
  if (err > abs_tol) {
    ADD_FAILURE() << "sample " << n << ": final state off by " << err;
    return false;
  }
  return true;
}

}  // namespace tendril::test
