// The L298N channel and the armature current, integrated piece by piece between PWM edges and
// current zeros (docs/simulation.md, "The H-bridge").
#include "tendril/sim/l298n.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tendril::sim {
namespace {

enum class BridgeState : u8 { DriveForward, DriveReverse, BrakeLow, BrakeHigh, Off, Averaged };

// The loop the current flows through in one direction d (+1, -1): the bridge puts u - r i
// across the motor (V), and `sense` of the current passes the sense resistor.
struct Path {
  double u;
  double r;
  double sense;
};

struct Accumulator {
  double charge = 0;   // integral of i dt (A s)
  double volt_s = 0;   // integral of the terminal voltage (V s)
  double sense = 0;    // integral of |i_sense| dt (A s)
};

Path path(const L298nParams& p, BridgeState st, int d, double vs, double avg_u, double avg_w) {
  const double diode_return = vs + 2.0 * p.diode_drop_v;  // through two diodes into the supply
  const double r_drive = p.source_resistance_ohm + p.sink_resistance_ohm + p.sense_resistor_ohm;
  const double v_drive = vs - p.source_drop_v - p.sink_drop_v;
  switch (st) {
    case BridgeState::DriveForward:
      return d > 0 ? Path{v_drive, r_drive, 1.0} : Path{diode_return, 0.0, 0.0};
    case BridgeState::DriveReverse:
      return d < 0 ? Path{-v_drive, r_drive, 1.0} : Path{-diode_return, 0.0, 0.0};
    case BridgeState::BrakeLow:
      return Path{-d * (p.sink_drop_v + p.diode_drop_v), p.sink_resistance_ohm + p.sense_resistor_ohm,
                  1.0};
    case BridgeState::BrakeHigh:
      return Path{-d * (p.source_drop_v + p.diode_drop_v), p.source_resistance_ohm, 0.0};
    case BridgeState::Averaged:
      return Path{avg_u, r_drive, avg_w};
    case BridgeState::Off:
      break;
  }
  return Path{-d * diode_return, 0.0, 0.0};
}

}  // namespace

L298nParams l298n_params() {
  L298nParams p{};
  p.supply_v = 24.0;
  p.source_drop_v = 0.70;
  p.source_resistance_ohm = 0.65;
  p.sink_drop_v = 0.70;
  p.sink_resistance_ohm = 0.50;
  p.diode_drop_v = 0.9;
  p.sense_resistor_ohm = 0.5;
  p.pwm_frequency_hz = 20000.0;
  p.pwm_top = control::k_pwm_top_20khz;
  p.pwm_model = PwmModel::Switching;
  p.sense_filter_s = 2.0e-3;
  p.adc_bits = 10;
  p.adc_reference_v = 5.0;
  return p;
}

L298nParams l298n_params_490hz() {
  L298nParams p = l298n_params();
  p.pwm_frequency_hz = 16.0e6 / 64.0 / 510.0;  // prescaler 64, phase-correct top 255: 490.2 Hz
  p.pwm_top = control::k_pwm_top_arduino_490hz;
  return p;
}

double drive_drop_v(const L298nParams& p, double current_a) {
  const double i = std::fabs(current_a);
  return p.source_drop_v + p.sink_drop_v +
         (p.source_resistance_ohm + p.sink_resistance_ohm + p.sense_resistor_ohm) * i;
}

BridgePins pins_from_command(const control::HBridgeCommand& c, u16 pwm_top) {
  const double top = pwm_top > 0 ? static_cast<double>(pwm_top) : 1.0;
  const double duty = std::min(static_cast<double>(c.duty) / top, 1.0);
  if (c.brake) return BridgePins{duty, false, false};
  return BridgePins{duty, c.forward, !c.forward};
}

CircuitStep ArmatureCircuit::advance(const L298nParams& p, double resistance_ohm,
                                     double inductance_h, double t0_s, double h_s,
                                     const BridgePins& pins, double emf_v,
                                     const CircuitConditions& cond) {
  if (cond.wire_open || !(h_s > 0)) {
    current_a_ = 0;
    return CircuitStep{0.0, emf_v, 0.0, 0.0};
  }
  BridgePins pn = pins;
  if (cond.reversed) std::swap(pn.in1, pn.in2);
  const double duty = std::isfinite(pn.enable_duty) ? std::clamp(pn.enable_duty, 0.0, 1.0) : 0.0;
  const BridgeState on = pn.in1 != pn.in2
                             ? (pn.in1 ? BridgeState::DriveForward : BridgeState::DriveReverse)
                             : (pn.in1 ? BridgeState::BrakeHigh : BridgeState::BrakeLow);
  // With the supply off the rail keeps its capacitors' charge: the bridge sources nothing,
  // and a flowing current still decays through the diodes into it.
  const double vs = p.supply_v;
  const double v_drive = vs - p.source_drop_v - p.sink_drop_v;
  const double avg_u = (on == BridgeState::DriveForward ? 1.0 : -1.0) * duty * v_drive;
  Accumulator acc;

  // Integrates over dt with the bridge in state st (the back-EMF held).
  auto integrate = [&](BridgeState st, double dt) {
    double t = 0;
    for (int k = 0; k < 4 && t < dt; ++k) {
      int d = current_a_ > 0 ? 1 : (current_a_ < 0 ? -1 : 0);
      if (d == 0) {  // which way, if any, can a current start?
        for (int cand : {1, -1}) {
          const Path c = path(p, st, cand, vs, avg_u, duty);
          if ((c.u - emf_v) * cand > 0) {
            d = cand;
            break;
          }
        }
        if (d == 0) break;  // the diodes block: open terminals for the rest of dt
      }
      const Path c = path(p, st, d, vs, avg_u, duty);
      const double rt = resistance_ohm + c.r;
      const double tau = inductance_h / rt;
      const double i_inf = (c.u - emf_v) / rt;
      const double rem = dt - t;
      double len = rem;
      bool to_zero = false;
      if (d * i_inf < 0) {  // heading through zero: the diodes stop it there
        const double tz = tau * std::log1p(-current_a_ / i_inf);
        if (tz < rem) {
          len = tz;
          to_zero = true;
        }
      }
      const double rise = -std::expm1(-len / tau);  // 1 - exp(-len / tau), exact for short pieces
      const double i0 = current_a_;
      const double q = i_inf * len + (i0 - i_inf) * tau * rise;
      current_a_ = to_zero ? 0.0 : i0 + (i_inf - i0) * rise;
      if (d * current_a_ < 0) current_a_ = 0;  // rounding at a zero
      acc.charge += q;
      acc.volt_s += c.u * len - c.r * q;
      acc.sense += c.sense * std::fabs(q);
      t += len;
    }
    if (t < dt) acc.volt_s += emf_v * (dt - t);  // no current: the terminals show the back-EMF
  };

  if (!cond.supply_on || duty <= 0) {
    integrate(BridgeState::Off, h_s);
  } else if (duty >= 1) {
    integrate(on, h_s);
  } else if (p.pwm_model == PwmModel::Averaged &&
             (on == BridgeState::DriveForward || on == BridgeState::DriveReverse)) {
    integrate(BridgeState::Averaged, h_s);
  } else {
    // Walk the PWM periods: ENABLE is high for the first duty * T of each. Each piece is the
    // overlap of the sub-step with a high or low interval, so rounding at an edge can only
    // make a piece a few ulps long, never stall the walk.
    const double period = 1.0 / p.pwm_frequency_hz;
    const double on_len = duty * period;
    const double t_end = t0_s + h_s;
    for (double n = std::floor(t0_s / period); n * period < t_end; n += 1.0) {
      const double start = n * period, edge = start + on_len, stop = start + period;
      const double high = std::min(edge, t_end) - std::max(start, t0_s);
      if (high > 0) integrate(on, high);
      const double low = std::min(stop, t_end) - std::max(edge, t0_s);
      if (low > 0) integrate(BridgeState::Off, low);
    }
  }
  return CircuitStep{acc.charge / h_s, acc.volt_s / h_s, acc.sense / h_s, current_a_};
}

i16 sense_milliamps(const L298nParams& p, double filtered_sense_a) {
  if (!(p.sense_resistor_ohm > 0) || !(filtered_sense_a > 0)) return 0;
  const double levels = static_cast<double>(1u << p.adc_bits);
  const double code = std::min(std::floor(filtered_sense_a * p.sense_resistor_ohm /
                                          p.adc_reference_v * levels),
                               levels - 1.0);
  const double ma = code * p.adc_reference_v / levels / p.sense_resistor_ohm * 1000.0;
  return static_cast<i16>(std::min(std::lround(ma), 32767L));
}

}  // namespace tendril::sim
