// From a requested motor voltage to the PWM duty and direction pins of an L298N H-bridge.
//
// The joint controllers output the voltage (V) they want across the motor terminals; the sign
// is the direction, positive driving the axis's angle up. An L298N channel is driven by
// ENABLE (the PWM) and IN1/IN2 (the direction): IN1 != IN2 drives, IN1 = IN2 with ENABLE high
// short-circuits the motor ("fast motor stop", a brake), ENABLE low lets it coast.
//
// The L298N is bipolar: its source and sink transistors drop voltage in series with the motor.
// The datasheet's "total drop" (V_CEsat(H) + V_CEsat(L)) is 1.8 V min to 3.2 V max at 1 A
// (up to 4.9 V at 2 A), so a 24 V supply leaves about 22 V at full duty, and the duty that
// puts V_req across the motor is
//
//   duty / top = |V_req| / (V_supply - V_drop)        (saturating at 1)
//
// A voltage is preferred to a normalised [-1, 1] command because it keeps the controller's
// gains meaningful (V/rad) when the supply or the driver changes: only these parameters move.
//
// Two low-end corrections: requests below a deadband give no drive (no hunting and buzzing
// around the target), and any drive gets at least min_duty counts, the duty below which the
// motor does not overcome its static friction (and the L298N's few-microsecond switching
// times eat the pulse). The duty fraction is duty / top, which is exact for phase-correct PWM
// (the Arduino default, 490 Hz, top 255) and within one count of fast PWM's (OCR + 1) /
// (TOP + 1) (20 kHz at top 799 on a 16 MHz timer, above hearing and within the L298N's
// 25 kHz typical commutation frequency).
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace control {

// What the PWM timer and the two direction pins of one channel must be set to.
//   brake == false: duty on ENABLE, IN1/IN2 = forward ? (H, L) : (L, H); duty 0 is coasting.
//   brake == true:  IN1 = IN2, ENABLE at duty (top: full brake); `forward` is meaningless.
struct HBridgeCommand {
  u16 duty;  // compare value, 0..top
  bool forward;
  bool brake;
};

// PWM top values of the ATmega2560 at 16 MHz.
constexpr u16 k_pwm_top_20khz = 799;          // fast PWM, prescaler 1, TOP = ICRn: 16e6 / 800
constexpr u16 k_pwm_top_arduino_490hz = 255;  // the Arduino core's 8-bit phase-correct PWM

template <typename T>
struct HBridgeParams {
  T supply_v;            // motor supply (V), 24 for the worm arm
  T drop_v;              // the bridge's total drop at the working current (V), 0 <= drop < supply
  u16 pwm_top;           // duty for 100 % on, > 0
  u16 min_duty;          // smallest duty that moves the motor (counts), <= pwm_top
  T deadband_v;          // |request| below this gives no drive (V), >= 0
  bool brake_when_idle;  // inside the deadband: brake (true) or coast (false)
  bool reversed;         // the motor is wired so that IN1 high drives the axis's angle down
};

// The L298N on a 24 V supply as on the worm arm: 2 V drop (at its 1 A full-load current),
// 20 kHz PWM, a 0.1 V deadband, braking when idle. min_duty is a placeholder until measured.
template <typename T>
constexpr HBridgeParams<T> l298n_worm_arm_params() {
  return HBridgeParams<T>{
      static_cast<T>(24), static_cast<T>(2), k_pwm_top_20khz, 40, static_cast<T>(0.1), true, false};
}

// The largest voltage the bridge can put across the motor (V): the controller's output limit.
template <typename T>
constexpr T max_motor_voltage(const HBridgeParams<T>& p) {
  return p.supply_v - p.drop_v;
}

// Whether the parameters are finite and in their domains (see the fields).
template <typename T>
inline bool valid(const HBridgeParams<T>& p) {
  return math::isfinite(p.supply_v) && math::isfinite(p.drop_v) && math::isfinite(p.deadband_v) &&
         !(p.drop_v < 0) && p.supply_v > p.drop_v && !(p.deadband_v < 0) && p.pwm_top > 0 &&
         p.min_duty <= p.pwm_top;
}

struct HBridgeResult {
  HBridgeCommand command;
  bool saturated;  // the request exceeded supply - drop: the duty is top
  Status status;   // InvalidArgument (with a braking or coasting command) for a non-finite
                   // request or invalid params
};

// The command that puts `motor_v` (V) across the motor: direction from the sign, duty from
// |motor_v| / (supply - drop), rounded, at least min_duty, at most top; idle (brake or coast)
// inside the deadband and for exactly 0.
template <typename T>
inline HBridgeResult hbridge_command(const HBridgeParams<T>& p, T motor_v) {
  const HBridgeCommand idle{p.brake_when_idle ? p.pwm_top : static_cast<u16>(0), false,
                            p.brake_when_idle};
  if (!valid(p) || !math::isfinite(motor_v)) {
    return HBridgeResult{idle, false, Status::InvalidArgument};
  }
  const T magnitude = math::fabs(motor_v);
  if (magnitude < p.deadband_v || magnitude == 0) return HBridgeResult{idle, false, Status::Ok};

  const T fraction = magnitude / max_motor_voltage(p);
  const bool saturated = fraction > 1;
  const T top = static_cast<T>(p.pwm_top);
  const T counts = saturated ? top : fraction * top + static_cast<T>(0.5);  // rounded
  u16 duty = counts >= top ? p.pwm_top : static_cast<u16>(counts);
  if (duty < p.min_duty) duty = p.min_duty;
  const bool positive = motor_v > 0;
  return HBridgeResult{HBridgeCommand{duty, positive != p.reversed, false}, saturated, Status::Ok};
}

// The voltage (V) across the motor that a command gives, the inverse of hbridge_command() for
// duties above min_duty: for simulation and logs. Braking and coasting give 0.
template <typename T>
constexpr T motor_voltage(const HBridgeParams<T>& p, const HBridgeCommand& c) {
  return c.brake ? static_cast<T>(0)
                 : (c.forward != p.reversed ? static_cast<T>(1) : static_cast<T>(-1)) *
                       max_motor_voltage(p) * static_cast<T>(c.duty) / static_cast<T>(p.pwm_top);
}

}  // namespace control
}  // namespace tendril
