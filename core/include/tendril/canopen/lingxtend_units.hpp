// Conversions between the controller's SI quantities and the LingXtend drives' units
// (lingxtend_bus.hpp): counts and counts/s, per mille of rated torque and current, and the
// CiA 402 mode codes of the HAL's servo modes. The master and the simulated drives both
// convert here, so the two ends of the bus cannot disagree on a factor.
//
// To drive units the result is rounded half away from zero and saturated to the integer's
// range; a NaN gives 0 (callers that must refuse non-finite setpoints check first, as the
// master does).
#pragma once

#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/controller/servo_hal.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {
namespace lingxtend_bus {

namespace detail {
// x rounded half away from zero, saturated to [lo, hi]; 0 for NaN.
//
// Rounded as truncation plus a correction from the exact fraction x - trunc(x), not as
// trunc(x + 0.5): in float, x + 0.5 is itself rounded (above 2^23 an odd count would become
// the next even one) and 0.49999997f + 0.5f gives 1.
template <typename T>
inline i32 round_saturate(T x, i32 lo, i32 hi) {
  if (!(x == x)) return 0;
  // Compared in T: 2^31 is exact in float and double, hi and lo may not be.
  if (x >= static_cast<T>(hi) + static_cast<T>(1)) return hi;
  if (x <= static_cast<T>(lo) - static_cast<T>(1)) return lo;
  // |x| < 2^31 + 1 here, so the truncation fits an i32 (toward zero: at most 2^31 - 1).
  i32 t = static_cast<i32>(x);
  const T frac = x - static_cast<T>(t);  // exact: t is x without its fraction bits
  if (frac >= static_cast<T>(0.5) && t < hi) ++t;
  if (frac <= static_cast<T>(-0.5) && t > lo) --t;
  return t > hi ? hi : (t < lo ? lo : t);
}
}  // namespace detail

// Largest i32 and i16.
constexpr i32 k_i32_max = 2147483647;
constexpr i32 k_i32_min = -k_i32_max - 1;
constexpr i32 k_i16_max = 32767;
constexpr i32 k_i16_min = -32768;

// Counts (position) or counts/s (velocity) of axis `axis` for `si` m | rad (or m/s | rad/s).
template <typename T>
inline i32 to_counts(u8 axis, T si) {
  return detail::round_saturate<T>(si * static_cast<T>(counts_per_unit(axis)), k_i32_min,
                                   k_i32_max);
}

// m | rad (or m/s | rad/s) of axis `axis` for `counts` (or counts/s).
template <typename T>
inline T from_counts(u8 axis, i32 counts) {
  return static_cast<T>(counts) / static_cast<T>(counts_per_unit(axis));
}

// Rated effort behind the per-mille torque objects: N at a slider carriage, N m at a joint.
template <typename T>
constexpr T rated_effort(u8 axis) {
  return static_cast<T>(is_slider(axis) ? k_slider_rated_force_n : k_joint_rated_torque_nm);
}

// Target torque 0x6071 (per mille of rated) for `effort` N | N m.
template <typename T>
inline i16 to_torque_per_mille(u8 axis, T effort) {
  return static_cast<i16>(detail::round_saturate<T>(
      effort * (static_cast<T>(1000) / rated_effort<T>(axis)), k_i16_min, k_i16_max));
}

// N | N m of a per-mille torque value of axis `axis`.
template <typename T>
inline T torque_from_per_mille(u8 axis, i16 per_mille) {
  return static_cast<T>(per_mille) * (rated_effort<T>(axis) / static_cast<T>(1000));
}

// Current actual value 0x6078 (per mille of the rated current) for `amps` A.
template <typename T>
inline i16 to_current_per_mille(T amps) {
  return static_cast<i16>(detail::round_saturate<T>(
      amps * (static_cast<T>(1000) / static_cast<T>(k_rated_current_a)), k_i16_min, k_i16_max));
}

// Amperes of a per-mille current value.
template <typename T>
inline T current_from_per_mille(i16 per_mille) {
  return static_cast<T>(per_mille) * (static_cast<T>(k_rated_current_a) / static_cast<T>(1000));
}

// The CiA 402 mode of operation of a HAL servo mode: 8 CSP, 9 CSV, 10 CST.
constexpr cia402::Mode mode_of(controller::ServoMode m) {
  return m == controller::ServoMode::Position   ? cia402::Mode::CyclicSyncPosition
         : m == controller::ServoMode::Velocity ? cia402::Mode::CyclicSyncVelocity
                                                : cia402::Mode::CyclicSyncTorque;
}

// The HAL servo mode of a CiA 402 mode code; false (and `out` untouched) for a mode that is
// not one of the three cyclic synchronous modes.
inline bool servo_mode_of(i8 code, controller::ServoMode& out) {
  if (code == 8) {
    out = controller::ServoMode::Position;
  } else if (code == 9) {
    out = controller::ServoMode::Velocity;
  } else if (code == 10) {
    out = controller::ServoMode::Torque;
  } else {
    return false;
  }
  return true;
}

}  // namespace lingxtend_bus
}  // namespace canopen
}  // namespace tendril
