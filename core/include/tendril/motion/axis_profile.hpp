// One axis's jerk-limited motion as a sequence of constant-jerk phases.
//
// A profile is up to seven phases; phase k lasts t[k] seconds at jerk j[k]. The state at each
// phase boundary (knot) is integrated once, exactly, when the profile is built, so sampling at
// any time costs one phase lookup and a cubic. Units are the axis's own: metres or radians,
// per second, per second squared, per second cubed.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace motion {

template <typename T>
struct AxisState {
  T p;  // position
  T v;  // velocity
  T a;  // acceleration
};

template <typename T>
struct AxisLimits {
  T v_max;  // > 0
  T a_max;  // > 0
  T j_max;  // > 0
};

// State after moving for `dt` at constant jerk `j` from `s`.
// The state after dt at constant jerk j. The constant halves and sixths are multiplications
// (a soft-float divide costs four multiplies on the Mega, and this runs every cycle).
template <typename T>
constexpr AxisState<T> integrate(const AxisState<T>& s, T j, T dt) {
  return AxisState<T>{
      s.p + dt * (s.v + dt * (s.a * static_cast<T>(0.5) +
                              dt * j * static_cast<T>(0.16666666666666666667))),
      s.v + dt * (s.a + dt * j * static_cast<T>(0.5)), s.a + dt * j};
}

template <typename T>
struct AxisProfile {
  static constexpr usize k_phases = 7;

  T t[k_phases];     // phase durations (s), each >= 0
  T j[k_phases];     // phase jerks
  AxisState<T> knot[k_phases + 1];  // knot[0] is the start, knot[7] the end
  T duration;        // sum of t

  // Recomputes the knots and the duration from knot[0], t and j.
  void integrate_knots() {
    for (usize k = 0; k < k_phases; ++k) knot[k + 1] = integrate(knot[k], j[k], t[k]);
    duration = phase_sum();
  }

  // The sum of the phase durations, in phase order (s).
  T phase_sum() const {
    T d = 0;
    for (usize k = 0; k < k_phases; ++k) d += t[k];
    return d;
  }

  // State at time `time` (s) from the start; before 0 the start, after the end the end state
  // continued at its velocity (acceleration held at zero there only if it ended at zero).
  AxisState<T> at(T time) const {
    if (!(time > 0)) return knot[0];
    T t0 = 0;
    for (usize k = 0; k < k_phases; ++k) {
      if (time <= t0 + t[k]) return integrate(knot[k], j[k], time - t0);
      t0 += t[k];
    }
    return integrate(knot[k_phases], static_cast<T>(0), time - duration);
  }

  // Largest |v| and |a| over the whole profile, including the extrema inside phases.
  void extremes(T& v_abs_max, T& a_abs_max) const {
    v_abs_max = math::fabs(knot[0].v);
    a_abs_max = math::fabs(knot[0].a);
    for (usize k = 0; k < k_phases; ++k) {
      const AxisState<T>& e = knot[k + 1];
      v_abs_max = math::max(v_abs_max, math::fabs(e.v));
      a_abs_max = math::max(a_abs_max, math::fabs(e.a));
      // Velocity is extreme inside a phase where the acceleration crosses zero.
      if (j[k] != 0 && t[k] > 0) {
        const T tz = -knot[k].a / j[k];
        if (tz > 0 && tz < t[k]) {
          v_abs_max = math::max(v_abs_max, math::fabs(integrate(knot[k], j[k], tz).v));
        }
      }
    }
  }
};

}  // namespace motion
}  // namespace tendril
