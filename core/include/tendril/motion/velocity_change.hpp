// Time-optimal jerk- and acceleration-limited change of velocity.
//
// From (v_s, a_s) to (v_e, 0) with |a| <= A and |j| <= J: the acceleration ramps from a_s to a
// peak a_p, holds there if |a_p| hit A, and ramps back to 0:
//
//     a ^      ____ a_p = A (held)
//       |     /    \    .
//   a_s |----/      \   .
//       |            \______ 0
//       +--------------------> t
//
// The velocity gained is (2 a_p^2 - a_s^2) / (2 J) (+ a_p t_hold) for a rising peak, and its
// negative for a falling one. Exactly one of the two patterns applies: the rising one when the
// requested change is at least that of ramping a_s straight to zero, a_s |a_s| / (2 J), the
// falling one otherwise, so the optimal change is unique and continuous in v_e.
#pragma once

#include "tendril/port/math.hpp"

namespace tendril {
namespace motion {

template <typename T>
struct VelocityChange {
  T t[3];  // ramp to the peak, hold at the peak, ramp to zero (s)
  T j[3];  // their jerks: +-J, 0, -+J
  T duration;
};

// Requires J > 0, A > 0, |a_s| <= A.
template <typename T>
inline VelocityChange<T> velocity_change(T v_s, T a_s, T v_e, T A, T J) {
  VelocityChange<T> c{};
  const T dv = v_e - v_s;
  const T dv_direct = a_s * math::fabs(a_s) / (static_cast<T>(2) * J);
  const T sign = dv >= dv_direct ? static_cast<T>(1) : static_cast<T>(-1);
  // In the frame where the peak rises: a' = sign a, dv' = sign dv.
  const T as = sign * a_s;
  const T dvs = sign * dv;
  T peak2 = J * dvs + as * as / 2;  // a_p^2 without the acceleration limit
  if (peak2 < 0) peak2 = 0;           // rounding at the pattern boundary
  T ap = math::sqrt(peak2);
  T hold = 0;
  if (ap > A) {
    ap = A;
    hold = (dvs - (2 * A * A - as * as) / (2 * J)) / A;
    if (hold < 0) hold = 0;
  }
  T up = (ap - as) / J;
  if (up < 0) {  // rounding when a_s is already the peak: ramp down from a_s, to end at zero
    up = 0;
    ap = as;
  }
  c.t[0] = up;
  c.t[1] = hold;
  c.t[2] = ap / J;
  c.j[0] = sign * J;
  c.j[1] = 0;
  c.j[2] = -sign * J;
  c.duration = c.t[0] + c.t[1] + c.t[2];
  return c;
}

}  // namespace motion
}  // namespace tendril
