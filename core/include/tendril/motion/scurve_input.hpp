// What an S-curve is asked for, one axis: the input, the result, and the checks on the input.
//
// The start state (position, velocity, acceleration), the target position and velocity (the
// target acceleration is zero) and the limits. Input that cannot be met is refused with the
// fault named: a value that is not finite, a limit that is not positive, a velocity or
// acceleration above its limit, or a start that passes the velocity limit even when braking at
// once. Units are the axis's own (m or rad, per s, s^2, s^3).
#pragma once

#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/scurve_family.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace motion {

// What is wrong with an axis's input, in more detail than the Status.
enum class AxisFault : u8 {
  None = 0,
  NotFinite = 1,                // a state, target or limit is NaN or infinite
  LimitNotPositive = 2,         // v_max, a_max or j_max <= 0
  StartVelocityAboveLimit = 3,  // |v0| > v_max
  StartAccelerationAboveLimit = 4,  // |a0| > a_max
  TargetVelocityAboveLimit = 5,     // |vf| > v_max
  StartOvershoots = 6,  // even braking at once, v0 + a0|a0|/(2 j_max) passes +-v_max
  NoProfile = 7,        // no profile of the requested duration exists
};

constexpr const char* axis_fault_text(AxisFault f) {
  return f == AxisFault::None                          ? "none"
         : f == AxisFault::NotFinite                   ? "a value is not finite"
         : f == AxisFault::LimitNotPositive            ? "a limit is not positive"
         : f == AxisFault::StartVelocityAboveLimit     ? "start velocity above its limit"
         : f == AxisFault::StartAccelerationAboveLimit ? "start acceleration above its limit"
         : f == AxisFault::TargetVelocityAboveLimit    ? "target velocity above its limit"
         : f == AxisFault::StartOvershoots ? "start state passes the velocity limit while braking"
         : f == AxisFault::NoProfile       ? "no profile of that duration"
                                           : "unknown";
}

template <typename T>
struct AxisInput {
  AxisState<T> start;
  T target_p;
  T target_v;
  AxisLimits<T> limits;
};

template <typename T>
struct AxisResult {
  Status status;
  AxisFault fault;
  AxisProfile<T> profile;  // valid when status == Ok
  T peak_velocity;         // vp
};


namespace detail {

// Relative tolerance for limit checks on the input (rounding of states fed back each cycle).
template <typename T>
constexpr T input_tolerance() {
  return static_cast<T>(64) * math::epsilon<T>();
}
template <typename T>
inline AxisFault validate(const AxisInput<T>& in) {
  const AxisLimits<T>& l = in.limits;
  const T vals[8] = {in.start.p, in.start.v, in.start.a, in.target_p,
                     in.target_v, l.v_max,   l.a_max,    l.j_max};
  for (usize i = 0; i < 8; ++i)
    if (!math::isfinite(vals[i])) return AxisFault::NotFinite;
  if (!(l.v_max > 0 && l.a_max > 0 && l.j_max > 0)) return AxisFault::LimitNotPositive;
  const T tol = input_tolerance<T>();
  if (math::fabs(in.start.v) > l.v_max * (1 + tol)) return AxisFault::StartVelocityAboveLimit;
  if (math::fabs(in.start.a) > l.a_max * (1 + tol)) return AxisFault::StartAccelerationAboveLimit;
  if (math::fabs(in.target_v) > l.v_max * (1 + tol)) return AxisFault::TargetVelocityAboveLimit;
  const T coast = in.start.v + in.start.a * math::fabs(in.start.a) / (2 * l.j_max);
  if (math::fabs(coast) > l.v_max * (1 + tol)) return AxisFault::StartOvershoots;
  return AxisFault::None;
}

// The input with start velocity and acceleration clamped onto their limits (they may exceed
// them by the input tolerance).
template <typename T>
inline AxisInput<T> clamped(AxisInput<T> in) {
  in.start.v = math::clamp(in.start.v, -in.limits.v_max, in.limits.v_max);
  in.start.a = math::clamp(in.start.a, -in.limits.a_max, in.limits.a_max);
  in.target_v = math::clamp(in.target_v, -in.limits.v_max, in.limits.v_max);
  return in;
}

template <typename T>
inline Family<T> family_of(const AxisInput<T>& in) {
  return family(in.start, in.target_p, in.target_v, in.limits);
}
}  // namespace detail
}  // namespace motion
}  // namespace tendril
