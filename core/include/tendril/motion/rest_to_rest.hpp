// Closed-form time-optimal S-curve between two states at rest.
//
// The common case (a path segment, a joint move from standstill) needs no root search: for a
// distance h under V, A, J the peak velocity vp of the profile without cruise solves
//   vp (vp / A + A / J) = h        when vp >= A^2 / J (the acceleration reaches A), or
//   2 vp sqrt(vp / J)  = h         otherwise,
// and when vp would exceed V the profile cruises at V. Cheap enough for the Mega to plan a
// segment inside a control cycle; tests prove it equal to the general solver.
#pragma once

#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/velocity_change.hpp"
#include "tendril/port/math.hpp"

namespace tendril {
namespace motion {

// Peak velocity reached when moving the unsigned distance h (no cruise if below V).
template <typename T>
inline T rest_to_rest_peak(T h, const AxisLimits<T>& l) {
  const T A = l.a_max, J = l.j_max;
  const T v_acc = A * A / J;  // peak velocity below which A is never reached
  T vp;
  if (h >= v_acc * (2 * A / J)) {  // distance of the profile whose peak is exactly v_acc
    const T b = A / J;
    vp = (A / 2) * (-b + math::sqrt(b * b + 4 * h / A));
  } else {
    vp = math::cbrt(h * h * J / 4);
  }
  return vp < l.v_max ? vp : l.v_max;
}

// The phases (durations and jerks) of the time-optimal profile over dp, without its knots.
template <typename T>
inline void rest_to_rest_phases(T dp, const AxisLimits<T>& l, AxisProfile<T>& out) {
  const T sign = dp < 0 ? static_cast<T>(-1) : static_cast<T>(1);
  const T h = sign * dp;
  const T vp = rest_to_rest_peak(h, l);
  const VelocityChange<T> up = velocity_change(static_cast<T>(0), static_cast<T>(0), vp, l.a_max, l.j_max);
  // Distance of one velocity change from rest to vp is vp * duration / 2 (the profile is
  // point-symmetric about its middle), so the cruise covers the rest.
  const T ramp_distance = vp * up.duration;
  T cruise = vp > 0 ? (h - ramp_distance) / vp : static_cast<T>(0);
  if (cruise < 0) cruise = 0;
  // Start: jerk (+, 0, -) ramps up to vp; stop: (-, 0, +) mirrors it in time.
  for (usize k = 0; k < 3; ++k) {
    out.t[k] = up.t[k];
    out.j[k] = sign * up.j[k];
    out.t[4 + k] = up.t[2 - k];
    out.j[4 + k] = sign * up.j[2 - k];
  }
  out.t[3] = cruise;
  out.j[3] = 0;
}

// Fills `out` with the time-optimal profile from (p0, 0, 0) to (p0 + dp, 0, 0).
// Limits must be positive and finite.
// The profile is point-symmetric about its middle (the stop is the start reversed in time),
// so the knots after the cruise are those before it mirrored: the end is (p0 + dp, 0, 0)
// exactly, and half the integration is saved.
template <typename T>
inline void rest_to_rest(T p0, T dp, const AxisLimits<T>& l, AxisProfile<T>& out) {
  rest_to_rest_phases(dp, l, out);
  out.knot[0] = AxisState<T>{p0, 0, 0};
  for (usize k = 0; k < 3; ++k) out.knot[k + 1] = integrate(out.knot[k], out.j[k], out.t[k]);
  const T twice_mid = p0 + p0 + dp;
  for (usize k = 0; k < 4; ++k) {
    const AxisState<T>& m = out.knot[3 - k];
    out.knot[4 + k] = AxisState<T>{twice_mid - m.p, m.v, -m.a};
  }
  out.duration = out.phase_sum();
}

// The duration of that profile (s), without integrating its knots: the same sum, in the same
// order, as the full profile's duration.
template <typename T>
inline T rest_to_rest_duration(T dp, const AxisLimits<T>& l) {
  AxisProfile<T> p;
  rest_to_rest_phases(dp, l, p);
  return p.phase_sum();
}

}  // namespace motion
}  // namespace tendril
