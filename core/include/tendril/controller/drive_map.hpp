// The worm arm's output stage: from the voltage a joint controller wants across its motor to
// the L298N channel's ENABLE duty and direction, and back from the duty applied to the mean
// current it gives. The control loop and the collision monitor both speak "mean terminal
// voltage" (V); this is where that meets the bridge.
//
// Why not duty = V / (Vs - drop) (control/hbridge.hpp's map): the worm arm chops ENABLE with
// IN1/IN2 held, and an L298N with ENABLE low has every transistor off, so a flowing current
// returns to the supply through two flyback diodes: in each off-time the motor sees
// -(Vs + 2 Vd), not 0 (fast decay). Over a PWM period of T (50 us at 20 kHz, a tenth of the
// armature's L/R) the current is nearly constant, and
//
//   continuous current:   i = (D Vd_rv - (1 - D) Vr - E) / (R + D r)     Vd_rv = Vs - V0, Vr = Vs +
//   2 Vd
//
// so zero current needs D = (Vr + E) / (Vd_rv + Vr), 53 % at rest: a linear map gives
// nothing below about half duty (docs/simulation.md measures the dead zone). At small
// currents the diodes block before the period ends (discontinuous current: the current rises
// at s1 = (Vd_rv - E) / L for D T, falls at s2 = (Vr + E) / L to zero and stops, the terminals
// then float at E):
//
//   discontinuous:        i = s1 (D T)^2 (1 + s1 / s2) / (2 T)
//
// The mean current is the larger of the two (each is the true one where it applies, and they
// cross where the ripple reaches twice the mean). Either way the mean terminal voltage is
// E + R i (the inductor's mean voltage over a period is zero), so "voltage" V and current
// i = (V - E) / R are the same request. The direction driven is the current's sign, not the
// voltage's: slowing a motor that turns forward takes reverse drive, and reverse drive at
// 43 % gives +5 V across a motor turning at E = 10 V.
//
// A current of zero is coasting (duty 0), not braking: the worm gears hold the arm, and a
// brake would draw a current from any back-EMF above the brake path's 1.6 V. Units: V, A,
// ohm, H, s; duty as a fraction 0..1. Everything is a closed form (one square root), with the
// model's constants gathered once into a DriveMap.
#pragma once

#include "tendril/control/hbridge.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace controller {

template <typename T>
struct DriveModel {
  T supply_v;      // Vs
  T drive_drop_v;  // V0: source + sink saturation voltage extrapolated to 0 A
  T drive_r_ohm;   // r: their slope plus the sense resistor
  T return_v;      // Vr: the diode path back to the supply, Vs + 2 x diode drop
  T motor_r_ohm;   // R: armature resistance
  T motor_l_h;     // L: armature inductance
  T pwm_period_s;  // T: ENABLE's PWM period
};

// The L298N as on the worm arm (datasheet typical saturation 0.7 V + 0.65 ohm source,
// 0.7 V + 0.5 ohm sink, a 0.5 ohm sense resistor, 1N4007-class diodes 0.9 V), 20 kHz PWM,
// on a supply of `supply_v` driving a motor of `r_ohm` and an assumed 2 mH.
template <typename T>
constexpr DriveModel<T> l298n_fast_decay(T supply_v, T r_ohm) {
  return DriveModel<T>{
      supply_v, static_cast<T>(1.4),  static_cast<T>(1.65), supply_v + static_cast<T>(1.8),
      r_ohm,    static_cast<T>(2e-3), static_cast<T>(50e-6)};
}

// The map's constants, derived from a DriveModel once (when a parameter changes) so that a
// cycle divides twice per motor and direction instead of about fourteen times. With
// Vd_rv = Vs - V0 and the sum S = Vd_rv + Vr the two regimes above become
//
//   continuous:      i = (D S - Vr - E) / (R + D r)          D = (R i + E + Vr) / (S - r i)
//   discontinuous:   i = D^2 (T S / 2L) (Vd_rv - E) / (Vr + E)
//                    D = sqrt((2L / T S) i (Vr + E) / (Vd_rv - E))
template <typename T>
struct DriveMap {
  T return_v;     // Vr (V)
  T drive_r_ohm;  // r (ohm)
  T motor_r_ohm;  // R (ohm)
  T drive_v;      // Vd_rv = Vs - V0 (V)
  T sum_v;        // S = Vd_rv + Vr (V)
  T inv_r;        // 1 / R (1/ohm)
  T disc_i;       // T S / 2L (1/ohm): the discontinuous current's factor
  T disc_d;       // 2L / T S (ohm), its inverse
  T inv_drive_v;  // 1 / Vd_rv (1/V)
};

// The largest mean voltage full drive gives across a stalled motor (V): the controllers'
// output limit, Vs - V0 - r i at the stall current.
template <typename T>
inline T full_drive_v(const DriveModel<T>& m) {
  const T v = m.supply_v - m.drive_drop_v;
  return v - m.drive_r_ohm * v / (m.motor_r_ohm + m.drive_r_ohm);
}

// The constants of `m` (every division of the map that does not depend on the cycle's inputs).
template <typename T>
inline DriveMap<T> make_drive_map(const DriveModel<T>& m) {
  DriveMap<T> d{};
  d.return_v = m.return_v;
  d.drive_r_ohm = m.drive_r_ohm;
  d.motor_r_ohm = m.motor_r_ohm;
  d.drive_v = m.supply_v - m.drive_drop_v;
  d.sum_v = d.drive_v + m.return_v;
  d.inv_r = static_cast<T>(1) / m.motor_r_ohm;
  d.disc_i = m.pwm_period_s * d.sum_v / (static_cast<T>(2) * m.motor_l_h);
  d.disc_d = static_cast<T>(2) * m.motor_l_h / (m.pwm_period_s * d.sum_v);
  d.inv_drive_v = static_cast<T>(1) / d.drive_v;
  return d;
}

// Mean armature current (A, + forward) at ENABLE duty `duty` (0..1) driving in direction
// `dir` (+1 forward, -1 reverse) with back-EMF `emf_v` (V, + when turning forward).
template <typename T>
inline T mean_current(const DriveMap<T>& k, T duty, i8 dir, T emf_v) {
  if (!(duty > 0) || dir == 0) return 0;
  const DriveMap<T>& m = k;
  const T d = duty > 1 ? static_cast<T>(1) : duty;
  const T e = dir > 0 ? emf_v : -emf_v;  // back-EMF in the driven direction
  if (!(k.drive_v > e)) return 0;  // turning faster than the drive can push: no current starts
  // The larger regime is found from the numerators and denominators (both denominators are
  // positive), so that only its current is divided out.
  const T num = d * k.sum_v - m.return_v - e, den = m.motor_r_ohm + d * m.drive_r_ohm;
  const T re = m.return_v + e;
  T i;
  if (d < 1 && re > 0) {
    const T disc_num = d * d * k.disc_i * (k.drive_v - e);
    i = disc_num * den > num * re ? disc_num / re : num / den;
  } else {
    i = num / den;
  }
  if (i < 0) i = 0;
  return dir > 0 ? i : -i;
}

template <typename T>
inline T mean_current(const DriveModel<T>& m, T duty, i8 dir, T emf_v) {
  return mean_current(make_drive_map(m), duty, dir, emf_v);
}

// The mean voltage across the motor (V) that a command gives with back-EMF `emf_v`: E + R i.
// Braking commands are treated as coasting (the controller never brakes in the loop).
template <typename T>
inline T mean_voltage(const DriveMap<T>& k, T duty, i8 dir, T emf_v) {
  return emf_v + k.motor_r_ohm * mean_current(k, duty, dir, emf_v);
}

template <typename T>
inline T mean_voltage(const DriveModel<T>& m, T duty, i8 dir, T emf_v) {
  return mean_voltage(make_drive_map(m), duty, dir, emf_v);
}

template <typename T>
struct DriveCommand {
  T duty;  // 0..1
  i8 dir;  // +1 forward, -1 reverse, 0 coast
};

// The duty and direction that put a mean `volts` (V) across a motor with back-EMF `emf_v`:
// the current (volts - E) / R, in the smaller duty of the two regimes (the inverse of the
// larger current), at most full duty. A request within `zero_a` (A) of no current coasts.
template <typename T>
inline DriveCommand<T> drive_for_voltage(const DriveMap<T>& k, T volts, T emf_v, T zero_a) {
  const DriveMap<T>& m = k;
  const T want = (volts - emf_v) * k.inv_r;
  if (!math::isfinite(want) || math::fabs(want) <= zero_a) return DriveCommand<T>{0, 0};
  const i8 dir = want > 0 ? 1 : -1;
  const T i = math::fabs(want);
  const T e = dir > 0 ? emf_v : -emf_v;
  if (!(k.drive_v > e)) return DriveCommand<T>{0, 0};  // nothing this direction can do
  // The continuous regime's duty num / den (1 where den <= 0) and the discontinuous one's
  // sqrt(x / y): the smaller is found by comparing x den^2 with num^2 y (a num <= 0 is the
  // smaller), then computed alone.
  const T num = m.motor_r_ohm * i + e + m.return_v;
  const T den = k.sum_v - m.drive_r_ohm * i;
  const T re = m.return_v + e;
  const T y = k.drive_v - e;  // > 0 here
  const T x = re > 0 ? k.disc_d * i * re : static_cast<T>(0);
  T d;
  if (re > 0 && (den > 0 ? num > 0 && x * den * den < num * num * y : x < y)) {
    d = math::sqrt(x / y);
  } else {
    d = den > 0 ? num / den : static_cast<T>(1);
  }
  if (d > 1) d = 1;
  if (!(d > 0)) return DriveCommand<T>{0, 0};
  return DriveCommand<T>{d, dir};
}

template <typename T>
inline DriveCommand<T> drive_for_voltage(const DriveModel<T>& m, T volts, T emf_v, T zero_a) {
  return drive_for_voltage(make_drive_map(m), volts, emf_v, zero_a);
}

// The bridge command (compare value of `pwm_top`) for a drive command; `reversed` for a motor
// wired the other way round.
template <typename T>
inline control::HBridgeCommand bridge_command(const DriveCommand<T>& c, u16 pwm_top,
                                              bool reversed) {
  if (c.dir == 0) return control::HBridgeCommand{0, true, false};
  const T counts = c.duty * static_cast<T>(pwm_top) + static_cast<T>(0.5);
  const u16 duty = counts >= static_cast<T>(pwm_top) ? pwm_top : static_cast<u16>(counts);
  return control::HBridgeCommand{duty, (c.dir > 0) != reversed, false};
}

// The drive command a bridge command stands for (braking counts as coasting).
template <typename T>
inline DriveCommand<T> from_bridge_command(const control::HBridgeCommand& c, u16 pwm_top,
                                           bool reversed) {
  if (c.brake || c.duty == 0 || pwm_top == 0) return DriveCommand<T>{0, 0};
  const i8 dir = c.forward != reversed ? 1 : -1;
  return DriveCommand<T>{static_cast<T>(c.duty) / static_cast<T>(pwm_top), dir};
}

}  // namespace controller
}  // namespace tendril
