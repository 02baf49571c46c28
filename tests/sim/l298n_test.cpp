// The L298N channel and the armature current: exact pieces between PWM edges, fast decay to
// zero and open terminals, braking, the sense pin, and the pin form of a command.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_testing.hpp"
#include "tendril/sim/l298n.hpp"

namespace tendril::sim {
namespace {

constexpr double k_r = 4.4186;  // armature (ohm)
constexpr double k_l = 2.0e-3;  // (H)

const CircuitConditions k_normal{true, false, false};

TEST(L298n, PinsFromCommand) {
  const BridgePins f = pins_from_command(control::HBridgeCommand{200, true, false}, 799);
  EXPECT_DOUBLE_EQ(f.enable_duty, 200.0 / 799.0);
  EXPECT_TRUE(f.in1);
  EXPECT_FALSE(f.in2);
  const BridgePins r = pins_from_command(control::HBridgeCommand{799, false, false}, 799);
  EXPECT_DOUBLE_EQ(r.enable_duty, 1.0);
  EXPECT_FALSE(r.in1);
  EXPECT_TRUE(r.in2);
  const BridgePins b = pins_from_command(control::HBridgeCommand{255, true, true}, 255);
  EXPECT_DOUBLE_EQ(b.enable_duty, 1.0);
  EXPECT_EQ(b.in1, b.in2);
  EXPECT_DOUBLE_EQ(pins_from_command(control::HBridgeCommand{900, true, false}, 799).enable_duty, 1.0);
}

// Full ENABLE on a standing motor: i(t) = I (1 - exp(-t / tau)) with the bridge's drop
// V0 + r i in the loop, to rounding.
TEST(L298n, DriveCurrentIsTheExactExponential) {
  const L298nParams p = l298n_params();
  ArmatureCircuit c;
  const double r_loop = k_r + p.source_resistance_ohm + p.sink_resistance_ohm + p.sense_resistor_ohm;
  const double i_final = (p.supply_v - p.source_drop_v - p.sink_drop_v) / r_loop;
  const double tau = k_l / r_loop;
  double t = 0, charge = 0;
  for (int k = 0; k < 40; ++k) {
    const CircuitStep s = c.advance(p, k_r, k_l, t, 25e-6, BridgePins{1.0, true, false}, 0.0, k_normal);
    t += 25e-6;
    charge += s.mean_current_a * 25e-6;
    EXPECT_NEAR(s.end_current_a, i_final * (1 - std::exp(-t / tau)), 1e-12);
    EXPECT_NEAR(s.mean_sense_a, s.mean_current_a, 1e-12);  // the sink carries it all
  }
  EXPECT_NEAR(charge, i_final * (t - tau * (1 - std::exp(-t / tau))), 1e-12);
}

// ENABLE low with a current flowing: it returns through two diodes against Vs + 2 Vd, reaches
// zero at the predicted time and stays there; the terminals then show the back-EMF.
TEST(L298n, CoastDecaysFastThenOpens) {
  const L298nParams p = l298n_params();
  ArmatureCircuit c;
  const double emf = 10.0;
  double t = 0;
  while (c.current_a() < 1.0) {
    c.advance(p, k_r, k_l, t, 1e-6, BridgePins{1.0, true, false}, emf, k_normal);
    t += 1e-6;
  }
  const double i0 = c.current_a();
  const double i_inf = (-(p.supply_v + 2 * p.diode_drop_v) - emf) / k_r;
  const double t_zero = k_l / k_r * std::log1p(-i0 / i_inf);  // about 60 us
  const CircuitStep s = c.advance(p, k_r, k_l, t, 200e-6, BridgePins{0.0, true, false}, emf, k_normal);
  EXPECT_EQ(s.end_current_a, 0.0);
  EXPECT_EQ(s.mean_sense_a, 0.0);  // the diodes bypass the sense resistor
  const double tau = k_l / k_r, e = std::exp(-t_zero / tau);
  const double charge = i_inf * t_zero + (i0 - i_inf) * tau * (1 - e);
  EXPECT_NEAR(s.mean_current_a * 200e-6, charge, 1e-12);
  const double volts = -(p.supply_v + 2 * p.diode_drop_v) * t_zero + emf * (200e-6 - t_zero);
  EXPECT_NEAR(s.mean_terminal_v * 200e-6, volts, 1e-12);
  const CircuitStep open = c.advance(p, k_r, k_l, t + 200e-6, 1e-3, BridgePins{0.0, true, false}, emf, k_normal);
  EXPECT_EQ(open.mean_current_a, 0.0);
  EXPECT_DOUBLE_EQ(open.mean_terminal_v, emf);
}

// Brake (IN1 = IN2 = L, ENABLE high): a turning motor's back-EMF drives a reverse current
// through a sink transistor and a diode once it exceeds their drop; below it nothing flows.
TEST(L298n, BrakeConductsAboveTheLoopDrop) {
  const L298nParams p = l298n_params();
  const BridgePins brake_low{1.0, false, false};
  ArmatureCircuit c;
  const double emf = 10.0;
  double t = 0;
  CircuitStep s{};
  for (int k = 0; k < 400; ++k, t += 25e-6) s = c.advance(p, k_r, k_l, t, 25e-6, brake_low, emf, k_normal);
  const double v_loop = p.sink_drop_v + p.diode_drop_v;
  const double r_loop = k_r + p.sink_resistance_ohm + p.sense_resistor_ohm;
  EXPECT_NEAR(s.end_current_a, (v_loop - emf) / r_loop, 1e-9);
  EXPECT_NEAR(s.mean_sense_a, -s.mean_current_a, 1e-9);
  ArmatureCircuit slow;
  s = slow.advance(p, k_r, k_l, 0, 1e-3, brake_low, 0.9 * v_loop, k_normal);
  EXPECT_EQ(s.end_current_a, 0.0);
  // Both sources on (IN1 = IN2 = H) brakes too, outside the sense resistor.
  ArmatureCircuit high;
  for (int k = 0; k < 200; ++k) s = high.advance(p, k_r, k_l, k * 25e-6, 25e-6, BridgePins{1.0, true, true}, emf, k_normal);
  EXPECT_LT(s.end_current_a, -1.0);
  EXPECT_EQ(s.mean_sense_a, 0.0);
}

// The ENABLE pulse is duty / top of each period: with a huge inductance the current hardly
// changes, and the sense resistor carries it for exactly that fraction of the time.
TEST(L298n, DutyIsQuantisedToCountsOfTop) {
  for (const L298nParams& p0 : {l298n_params(), l298n_params_490hz()}) {
    L298nParams p = p0;
    const double big_l = 1e8;
    ArmatureCircuit c;
    c.advance(p, 1.0, 1e-6, 0, 1e-3, BridgePins{1.0, true, false}, 20.0, k_normal);  // about 0.6 A
    const double i0 = c.current_a();
    const double period = 1.0 / p.pwm_frequency_hz;
    const u16 duty = static_cast<u16>(p.pwm_top / 4 + 1);
    const BridgePins pins = pins_from_command(control::HBridgeCommand{duty, true, false}, p.pwm_top);
    // Ten periods in uneven sub-steps, starting mid-period.
    double t = 1000.3 * period, sense = 0;
    const double end = t + 10 * period;
    int k = 0;
    while (t < end) {
      const double h = std::min(end - t, (k++ % 3 + 1) * period / 7.3);
      sense += c.advance(p, 1.0, big_l, t, h, pins, 0.0, k_normal).mean_sense_a * h;
      t += h;
    }
    EXPECT_NEAR(sense / (10 * period) / i0, static_cast<double>(duty) / p.pwm_top, 1e-6) << p.pwm_top;
  }
}

// The averaged model puts duty x (Vs - V0) - r i across the motor, whichever way the current flows.
TEST(L298n, AveragedModelIsTheMeanVoltage) {
  L298nParams p = l298n_params();
  p.pwm_model = PwmModel::Averaged;
  ArmatureCircuit c;
  const double duty = 0.3;
  CircuitStep s{};
  for (int k = 0; k < 400; ++k) s = c.advance(p, k_r, k_l, k * 25e-6, 25e-6, BridgePins{duty, true, false}, 2.0, k_normal);
  const double r_drive = p.source_resistance_ohm + p.sink_resistance_ohm + p.sense_resistor_ohm;
  const double v = duty * (p.supply_v - p.source_drop_v - p.sink_drop_v);
  EXPECT_NEAR(s.end_current_a, (v - 2.0) / (k_r + r_drive), 1e-9);
  EXPECT_NEAR(s.mean_terminal_v, v - r_drive * s.end_current_a, 1e-9);
  EXPECT_NEAR(s.mean_sense_a, duty * s.end_current_a, 1e-9);
}

// The same duty with ENABLE chopping: each off-time reverses the voltage (fast decay), so a
// standing motor sees about (2 D - 1) Vs, not D Vs, once the current is continuous.
TEST(L298n, EnableChoppingIsFastDecay) {
  const L298nParams p = l298n_params();  // 20 kHz: 50 us periods, well under L/R
  ArmatureCircuit c;
  CircuitStep s{};
  const double duty = 0.75;
  double charge = 0;
  for (int k = 0; k < 2000; ++k) {
    s = c.advance(p, k_r, k_l, k * 25e-6, 25e-6, BridgePins{duty, true, false}, 0.0, k_normal);
    if (k >= 1000) charge += s.mean_current_a * 25e-6;
  }
  const double i_mean = charge / (1000 * 25e-6);
  const double v_on = p.supply_v - p.source_drop_v - p.sink_drop_v;
  const double v_off = p.supply_v + 2 * p.diode_drop_v;
  const double r_on = p.source_resistance_ohm + p.sink_resistance_ohm + p.sense_resistor_ohm;
  // Continuous conduction: mean of v_on - r_on i for D and -v_off for 1 - D over R.
  const double expect = (duty * v_on - (1 - duty) * v_off) / (k_r + duty * r_on);
  EXPECT_NEAR(i_mean, expect, 0.01 * expect);
  EXPECT_LT(i_mean, 0.7 * duty * v_on / (k_r + r_on));  // far below the averaged model's
}

TEST(L298n, OpenWireAndSupplyOff) {
  const L298nParams p = l298n_params();
  ArmatureCircuit c;
  CircuitStep s = c.advance(p, k_r, k_l, 0, 1e-3, BridgePins{1.0, true, false}, 3.0, CircuitConditions{true, true, false});
  EXPECT_EQ(s.end_current_a, 0.0);
  EXPECT_EQ(s.mean_terminal_v, 3.0);
  s = c.advance(p, k_r, k_l, 0, 1e-3, BridgePins{1.0, true, false}, 3.0, CircuitConditions{false, false, false});
  EXPECT_EQ(s.end_current_a, 0.0);
  EXPECT_EQ(s.mean_terminal_v, 3.0);
  // Swapped leads: forward pins drive the current negative.
  s = c.advance(p, k_r, k_l, 0, 1e-3, BridgePins{1.0, true, false}, 0.0, CircuitConditions{true, false, true});
  EXPECT_LT(s.end_current_a, -1.0);
}

TEST(L298n, SenseReadsThroughTheAdc) {
  const L298nParams p = l298n_params();  // 0.5 ohm, 10 bits, 5 V: 9.77 mA a count
  EXPECT_EQ(sense_milliamps(p, 0.0), 0);
  EXPECT_EQ(sense_milliamps(p, 0.005), 0);  // under one count
  EXPECT_EQ(sense_milliamps(p, 1.0), 996);  // 102 counts
  EXPECT_EQ(sense_milliamps(p, 100.0), 9990);  // full scale: 1023 counts
  L298nParams grounded = p;
  grounded.sense_resistor_ohm = 0;  // the stock module grounds SENSE
  EXPECT_EQ(sense_milliamps(grounded, 1.0), 0);
}

}  // namespace
}  // namespace tendril::sim
