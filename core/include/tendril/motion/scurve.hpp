// Jerk-limited (seven-phase, "S-curve") profiles for one axis.
//
// From any start state (p0, v0, a0) to a target position and velocity (pf, vf) with zero
// target acceleration, under |v| <= V, |a| <= A, |j| <= J. Every such profile is
//
//   velocity change (v0, a0) -> (vp, 0)  |  cruise at vp  |  velocity change (vp, 0) -> (vf, 0)
//
// with each velocity change the time-optimal one (velocity_change.hpp): jerk +-J ramps with an
// acceleration hold at +-A when the change is large. The free parameter is the peak velocity
// vp. The time-optimal profile either cruises at +-V, or has no cruise and a vp in [-V, V] at
// which the two changes alone cover the distance. That distance D(vp) and the changes' time
// h(vp) are known in closed form (scurve_family.hpp): continuous, and smooth between the
// breakpoints where a peak acceleration reaches A or a change switches direction. So:
//
// - when the changes alone fall short of the distance even at vp = V (or -V), cruising at the
//   limit is the fastest profile: no other can be ahead of it at any time;
// - otherwise D is evaluated at the breakpoints, and on every piece where it crosses the
//   distance the crossing is found by Newton's method (math/roots.hpp), in the square root of
//   the distance from a breakpoint where the slope is infinite. h is concave on each piece, so
//   a piece whose two ends take longer than the best profile found so far is skipped.
//
// Profiles of a prescribed longer duration (to synchronise axes) use the same family with a
// cruise at |vp| <= V: on each interval of peaks whose changes fit into the duration, found by
// Newton on h, the distance covered grows with vp, and its crossing is found by Newton again.
// tests/motion checks both against an independent solver that samples every piece finely and
// keeps every candidate, and minimality against a linear program.
//
// Nothing is allocated; every loop is bounded.
#pragma once

#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/scurve_duration.hpp"
#include "tendril/motion/scurve_family.hpp"
#include "tendril/motion/scurve_fastest.hpp"
#include "tendril/motion/scurve_input.hpp"
#include "tendril/port/math.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace motion {

// The time-optimal profile for one axis.
template <typename T>
inline AxisResult<T> time_optimal(const AxisInput<T>& input) {
  AxisResult<T> r{};
  r.fault = detail::validate(input);
  if (r.fault != AxisFault::None) {
    r.status = Status::InvalidArgument;
    return r;
  }
  const AxisInput<T> in = detail::clamped(input);
  const detail::Family<T> f = detail::family_of(in);
  detail::Candidate<T> c;
  if (!detail::fastest(f, c)) {
    r.status = Status::Infeasible;
    r.fault = AxisFault::NoProfile;
    return r;
  }
  detail::build(in.start, detail::halves(f, c.vp), c.cruise, r.profile);
  r.peak_velocity = c.vp;
  r.status = Status::Ok;
  return r;
}

// A profile that takes exactly `duration` seconds (at least the time-optimal one), for
// synchronising several axes. Returns Infeasible / NoProfile when this duration cannot be met
// exactly, which happens only when the axis starts or ends moving (some durations are then
// blocked: it cannot dawdle without overshooting).
//
// The time the two velocity changes take, h(vp), is concave on each side of its two kinks at
// c1 = v0 + a0|a0|/(2J) (the peak needing no change from the start) and c2 = vf, and monotone
// outside [c1, c2]; so the peaks with h(vp) <= duration form at most two intervals, one around
// each kink. On each, the distance covered in the given time, D + vp (duration - h), grows
// with vp (its slope is (a_p1 + a_p2) / (2J) plus the cruise time), so it crosses the
// distance at most once, on the side of the kink its value there points to; only that side's
// end is solved for. Among the solutions the one with the smaller peak speed is kept.
template <typename T>
inline AxisResult<T> with_duration(const AxisInput<T>& input, T duration) {
  AxisResult<T> r{};
  r.fault = detail::validate(input);
  if (r.fault == AxisFault::None && !(math::isfinite(duration) && duration >= 0))
    r.fault = AxisFault::NotFinite;
  if (r.fault != AxisFault::None) {
    r.status = Status::InvalidArgument;
    return r;
  }
  const AxisInput<T> in = detail::clamped(input);
  if (!detail::fit_profile(in, detail::family_of(in), duration, r.profile, r.peak_velocity)) {
    r.status = Status::Infeasible;
    r.fault = AxisFault::NoProfile;
    return r;
  }
  r.status = Status::Ok;
  return r;
}

}  // namespace motion
}  // namespace tendril
