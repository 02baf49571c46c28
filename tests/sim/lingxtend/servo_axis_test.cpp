// The servo axis: step responses against the loops' bandwidths, limits, quantisation, friction
// with stick-slip, the play, gravity, the brake, the quick stop, faults and determinism.
#include "tendril/sim/lingxtend/servo_axis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "axis_testing.hpp"

namespace tendril::sim::lingxtend {
namespace {

using test::enabled_axis;
using test::first_crossing;
using test::record_position;

constexpr double k_two_pi = 2 * std::numbers::pi;

// A small position step (1 mm at a slider, 0.01 rad at a joint) rises with the position loop's
// time constant 1 / (2 pi f_p), overshoots little and ends within a few encoder counts.
TEST(ServoAxis, PositionStepFollowsThePositionLoopBandwidth) {
  for (int axis = 0; axis < 6; ++axis) {
    ServoAxis a = enabled_axis(axis);
    const double x0 = a.state().measured_position;
    const double step = axis < 2 ? 0.001 : 0.01;
    a.set_setpoint(Setpoint{x0 + step, 0, 0}, 0);
    const auto x = record_position(a, 400'000, 250);
    double peak = 0;
    for (double v : x) peak = std::max(peak, v - x0);
    const double tau = first_crossing(x, x0 + 0.632 * step, 250e-6);
    const double tau_design = 1 / (k_two_pi * a.params().loops.position_loop_hz);
    std::printf("%s: 63 %% at %.2f ms (1/(2 pi f_p) = %.2f ms), overshoot %.1f %%\n",
                a.params().name.c_str(), 1e3 * tau, 1e3 * tau_design, 100 * (peak / step - 1));
    EXPECT_GT(tau, 0.7 * tau_design) << a.params().name;
    EXPECT_LT(tau, 1.5 * tau_design) << a.params().name;
    EXPECT_LT(peak, 1.12 * step) << a.params().name;
    const double count = 1 / a.params().counts_per_unit;
    EXPECT_LE(std::fabs(x.back() - x0 - step), 3 * count) << a.params().name;
  }
}

// A velocity step in CSV: the motor, which starts free of its load, reaches 63 % no later than
// the rigid design's 1 / (2 pi f_v); the load follows through the compliant belt or gear within
// half a period of its mode on the transmission; both hold the target on average.
TEST(ServoAxis, VelocityStepFollowsTheVelocityLoopBandwidth) {
  for (int axis = 0; axis < 6; ++axis) {
    ServoAxis a = enabled_axis(axis, DriveMode::Velocity);
    const double v = axis < 2 ? 0.2 : 1.0;
    a.set_setpoint(Setpoint{0, v, 0}, 0);
    double t63 = -1, load63 = -1, mean = 0;
    int n = 0;
    for (int i = 1; i <= 2000; ++i) {
      a.run_us(50);
      if (t63 < 0 && a.state().measured_velocity >= 0.632 * v) t63 = i * 50e-6;
      if (load63 < 0 && a.state().load_velocity >= 0.632 * v) load63 = i * 50e-6;
      if (i > 1000) mean += a.state().measured_velocity, ++n;
    }
    mean /= n;
    const double tau_design = 1 / (k_two_pi * a.params().loops.velocity_loop_hz);
    std::printf(
        "%s: motor velocity 63 %% at %.2f ms (1/(2 pi f_v) = %.2f ms), load's at %.2f ms, "
        "mean %.4f of %.4f\n",
        a.params().name.c_str(), 1e3 * t63, 1e3 * tau_design, 1e3 * load63, mean, v);
    const ServoParams& p = a.params();
    const double mode_period = k_two_pi * std::sqrt(p.load.inertia / p.transmission.stiffness);
    EXPECT_GT(t63, 0.2 * tau_design) << p.name;
    EXPECT_LT(t63, 1.2 * tau_design) << p.name;
    EXPECT_GT(load63, t63) << p.name;
    EXPECT_LT(load63, tau_design + 0.5 * mode_period) << p.name;
    EXPECT_NEAR(mean, v, 0.02 * v) << a.params().name;
  }
}

// A long move at the paper's 1.5 m/s (6 m/s^2, to reach it within 0.6 m) runs without a following
// error, the carriage's speed overshooting the profile only by the belt's give; the current
// stays within the drive's peak (plus its sense noise). Asked for more in CSV, the drive clamps
// the velocity to 1.5 m/s and says so.
TEST(ServoAxis, SliderSpeedAndCurrentStayWithinTheirLimits) {
  ServoAxis a = enabled_axis(0);
  const ServoParams& p = a.params();
  const double x0 = a.state().measured_position;
  double vmax = 0, imax = 0;
  test::move_trapezoid(a, x0, x0 + 0.6, 1.5, 6.0, 300'000, [&](ServoAxis& s) {
    vmax = std::max(vmax, std::fabs(s.state().load_velocity));
    imax = std::max(imax, std::fabs(s.state().current_a));
  });
  std::printf("slider1 0.6 m at 1.5 m/s: peak carriage speed %.3f m/s, peak current %.2f A\n", vmax,
              imax);
  EXPECT_EQ(a.state().fault, 0) << "following error " << a.state().following_error;
  EXPECT_LT(vmax, 1.5 * 1.05);
  EXPECT_GT(vmax, 1.45);
  EXPECT_LE(imax, p.motor.peak_current_a + 4 * p.motor.current_noise_a);
  EXPECT_NEAR(a.state().measured_position, x0 + 0.6, 2 / p.counts_per_unit);

  ServoAxis b = enabled_axis(0, DriveMode::Velocity);
  b.set_setpoint(Setpoint{0, 2.5, 0}, 0);
  b.run_us(300'000);
  EXPECT_NEAR(b.state().measured_velocity, p.loops.max_speed, 0.02);
  EXPECT_TRUE(b.state().internal_limit);
}

// In CST an effort far above the rating saturates at the peak current: the effort the motor
// produces is Kt * peak / ratio, and the axis accelerates no faster than that allows.
TEST(ServoAxis, TorqueModeSaturatesAtThePeakCurrent) {
  ServoAxis a = enabled_axis(3, DriveMode::Torque);  // theta2
  const ServoParams& p = a.params();
  a.set_setpoint(Setpoint{0, 0, 10 * p.rated_effort}, 0);
  a.run_us(20'000);
  EXPECT_NEAR(std::fabs(a.state().current_a), p.motor.peak_current_a, 0.05);
  EXPECT_TRUE(a.state().internal_limit);
  const double peak_effort =
      p.motor.torque_constant_nm_a * p.motor.peak_current_a / p.transmission.load_per_motor_rad;
  EXPECT_NEAR(peak_effort, 3 * p.rated_effort, 1e-9);
}

// In CST a moderate effort accelerates the joint as Newton says: (effort - friction) over the
// inertia seen at the joint (the load plus the rotor through the gear).
TEST(ServoAxis, TorqueModeAcceleratesAsTheInertiaAndFrictionSay) {
  ServoAxis a = enabled_axis(3, DriveMode::Torque);  // theta2: no gravity
  const ServoParams& p = a.params();
  const double effort = 8.0;
  a.set_setpoint(Setpoint{0, 0, effort}, 0);
  a.run_us(30'000);
  const double v1 = a.state().load_velocity;
  a.run_us(50'000);
  const double v2 = a.state().load_velocity;
  const double n = 1 / p.transmission.load_per_motor_rad;
  const double inertia = p.load.inertia + p.motor.rotor_inertia_kgm2 * n * n;
  const double v_mid = 0.5 * (v1 + v2);
  const double friction = p.load.coulomb + p.load.viscous * v_mid +
                          (p.motor.coulomb_nm + p.motor.viscous_nm_s_rad * v_mid * n) * n;
  const double expected = (effort - friction) / inertia;
  EXPECT_NEAR((v2 - v1) / 0.050, expected, 0.15 * expected);
}

// A CSP target past the software limit is clamped to it, and the flag says so.
TEST(ServoAxis, TargetsPastTheSoftwareLimitsAreClamped) {
  ServoAxis a = enabled_axis(4);  // theta3, +-90 deg
  const double max = a.params().loops.max_position;
  a.set_setpoint(Setpoint{max + 0.5, 0, 0}, 0.5);
  bool limited = false;
  for (int i = 0; i < 800; ++i) {
    a.run_us(1000);
    limited = limited || a.state().internal_limit;
    EXPECT_LE(a.state().reference_position, max);
  }
  EXPECT_TRUE(limited);
  EXPECT_NEAR(a.state().measured_position, max, 1e-4);
}

// The reported position is whole encoder counts (0.305 um at a slider): a slow ramp reads as
// a staircase, and the reading is never ahead of the motor's true angle by a count or more.
TEST(ServoAxis, EncoderQuantisationIsVisible) {
  ServoAxis a = enabled_axis(0, DriveMode::Velocity);
  const ServoParams& p = a.params();
  a.set_setpoint(Setpoint{0, 0.001, 0}, 0);  // 1 mm/s: 3.3 counts per ms
  a.run_us(100'000);
  int distinct = 0;
  double last = a.state().measured_position;
  for (int i = 0; i < 1000; ++i) {
    a.run_us(25);
    const double x = a.state().measured_position;
    const double counts = x * p.counts_per_unit;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
    const double truth = a.state().motor_angle_rad * p.transmission.load_per_motor_rad;
    EXPECT_LE(x, truth + 1e-12);
    // The drive samples at 8 kHz: 125 us behind at most, 0.4 counts at 1 mm/s.
    EXPECT_GT(x, truth - 2 / p.counts_per_unit);
    if (x != last) ++distinct, last = x;
  }
  // 25 ms at 1 mm/s is 82 counts: each step appears, none is smoothed away.
  EXPECT_GT(distinct, 60);
  EXPECT_LT(distinct, 110);
}

// Stick-slip: an effort below breakaway, raised slowly (a step would ring the belt past
// breakaway), leaves the carriage where it is; above, it slides.
TEST(ServoAxis, StaticFrictionHoldsUntilBreakaway) {
  ServoAxis a = enabled_axis(0, DriveMode::Torque);
  const ServoParams& p = a.params();
  const double x0 = a.state().load_position;
  for (int i = 1; i <= 100; ++i) {
    a.set_setpoint(Setpoint{0, 0, 0.8 * p.load.static_friction * i / 100}, 0);
    a.run_us(1000);
  }
  a.run_us(100'000);
  // The belt stretches under the effort, the carriage stays.
  EXPECT_NEAR(a.state().load_position, x0, 1e-9);
  EXPECT_EQ(a.state().load_velocity, 0.0);
  a.set_setpoint(Setpoint{0, 0, 1.5 * p.load.static_friction}, 0);
  a.run_us(100'000);
  EXPECT_GT(a.state().load_velocity, 0.01);
}

// The play: after a move forward and a move back to the same encoder reading, the carriage
// stands short of where it stood, by about the backlash plus the belt's stretch under
// friction, the dead band the encoder on the motor cannot see.
TEST(ServoAxis, BacklashAndBeltStretchHideFromTheMotorEncoder) {
  for (int axis = 0; axis < 2; ++axis) {
    ServoAxis a = enabled_axis(axis);
    const ServoParams& p = a.params();
    const double x0 = a.state().measured_position;
    a.set_setpoint(Setpoint{x0 + 0.01, 0, 0}, 0.1);
    a.run_us(400'000);
    a.set_setpoint(Setpoint{x0 + 0.02, 0, 0}, 0.1);
    a.run_us(400'000);
    const double fwd = a.state().load_position - a.state().measured_position;
    a.set_setpoint(Setpoint{x0 + 0.03, 0, 0}, 0.1);
    a.run_us(400'000);
    a.set_setpoint(Setpoint{x0 + 0.02, 0, 0}, 0.1);
    a.run_us(400'000);
    const double back = a.state().load_position - a.state().measured_position;
    std::printf(
        "%s: carriage minus encoder %.2f um after a forward move, %.2f um after a "
        "backward one (play %.1f um, breakaway / k %.1f um)\n",
        p.name.c_str(), 1e6 * fwd, 1e6 * back, 1e6 * p.transmission.backlash,
        1e6 * p.load.static_friction / p.transmission.stiffness);
    // Forward: the carriage lags behind (negative), backward: ahead (positive).
    EXPECT_LT(fwd, -0.5 * p.transmission.backlash);
    EXPECT_GT(back, 0.5 * p.transmission.backlash);
    const double span =
        p.transmission.backlash + 2 * 1.5 * p.load.static_friction / p.transmission.stiffness;
    EXPECT_LT(back - fwd, span);
    EXPECT_GT(back - fwd, p.transmission.backlash);
  }
}

// Gravity on the pitch joint: unpowered, the brake holds the payload; powered in CST with no
// effort the joint falls; with the gravity torque as effort it stays.
TEST(ServoAxis, TheBrakeHoldsThePitchJointAgainstGravity) {
  ServoAxis off(paper_servo_params(4));  // theta3, at 0: level, the full gravity torque
  const double q0 = off.state().load_position;
  off.run_us(1'000'000);
  EXPECT_TRUE(off.state().brake_engaged);
  EXPECT_NEAR(off.state().load_position, q0, 1e-3);  // gear stretch and play only

  ServoAxis fall = enabled_axis(4, DriveMode::Torque);
  fall.run_us(200'000);
  EXPECT_LT(fall.state().load_position, q0 - 0.05);

  ServoAxis hold(paper_servo_params(4));
  hold.set_mode(DriveMode::Torque);
  hold.enable(true);
  hold.set_setpoint(Setpoint{0, 0, hold.params().load.gravity_at_level}, 0);
  hold.run_us(200'000);
  EXPECT_NEAR(hold.state().load_position, q0, 2e-3);
}

// Lifting the 3 kg payload on the pitch joint at constant speed: the current is what gravity,
// the gear's friction and the motor's, through the 50:1 gear, ask for.
TEST(ServoAxis, PitchJointLiftsThePayloadOnTheCurrentNewtonSays) {
  ServoAxis a = enabled_axis(4, DriveMode::Velocity);  // theta3
  const ServoParams& p = a.params();
  const double w = 0.2;
  a.set_setpoint(Setpoint{0, w, 0}, 0);
  a.run_us(200'000);
  double current = 0, q = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    a.run_us(1000);
    current += a.state().measured_current_a / n;
    q += a.state().load_position / n;
  }
  const double ratio = 1 / p.transmission.load_per_motor_rad;
  const double effort = p.load.gravity_at_level * std::cos(q) + p.load.coulomb +
                        p.load.viscous * w +
                        (p.motor.coulomb_nm + p.motor.viscous_nm_s_rad * w * ratio) * ratio;
  const double expected = effort / (p.motor.torque_constant_nm_a * ratio);
  std::printf("theta3 lifting 3 kg at 0.2 rad/s: %.3f A, expected %.3f A\n", current, expected);
  // The Coulomb level is drawn anew at breakaway (10 % rms of 0.8 N m): a few percent.
  EXPECT_NEAR(current, expected, 0.06 * expected);
}

// Quick stop from 1 m/s: the carriage decelerates on the quick-stop ramp, stops in about
// v^2 / (2 a), then the brake engages and the power stage turns off.
TEST(ServoAxis, QuickStopRampsDownThenBrakes) {
  ServoAxis a = enabled_axis(0, DriveMode::Velocity);
  a.set_setpoint(Setpoint{0, 1.0, 0}, 0);
  a.run_us(300'000);
  ASSERT_NEAR(a.state().measured_velocity, 1.0, 0.02);
  const double x0 = a.state().load_position;
  a.quick_stop();
  EXPECT_EQ(a.state().phase, Phase::Stopping);
  std::uint64_t t = 0;
  while (a.state().phase == Phase::Stopping && t < 1'000'000) a.run_us(1000), t += 1000;
  const double decel = a.params().loops.quick_stop_decel;
  EXPECT_EQ(a.state().phase, Phase::Halted);
  EXPECT_TRUE(a.state().brake_engaged);
  EXPECT_NEAR(a.state().load_position - x0, 1.0 / (2 * decel), 0.01);
  EXPECT_NEAR(t * 1e-6, 1.0 / decel, 0.03);
  // The carriage rings on the belt a little after the motor has stopped, then stands.
  const double x1 = a.state().load_position;
  a.run_us(200'000);
  const double x2 = a.state().load_position;
  EXPECT_NEAR(x2, x1, 2e-4);
  a.run_us(200'000);
  EXPECT_NEAR(a.state().load_position, x2, 1e-9);
  EXPECT_EQ(a.state().current_a, 0.0);
}

// A jammed axis cannot follow its reference: past the window for longer than the timeout the
// drive latches the following error and its fault reaction stops the axis on the brake.
TEST(ServoAxis, FollowingErrorFaultsAndStops) {
  ServoAxis a = enabled_axis(3);  // theta2
  const double q0 = a.state().measured_position;
  a.set_external_effort(-200);  // far beyond the peak torque
  a.set_setpoint(Setpoint{q0 + 0.5, 0, 0}, 0.2);
  std::uint64_t t = 0;
  while (a.state().fault == 0 && t < 500'000) a.run_us(1000), t += 1000;
  EXPECT_EQ(a.state().fault, k_fault_following_error);
  while (a.state().phase == Phase::Stopping && t < 2'000'000) a.run_us(1000), t += 1000;
  EXPECT_EQ(a.state().phase, Phase::Halted);
  EXPECT_TRUE(a.state().brake_engaged);
  // The latched fault blocks enabling until cleared.
  a.enable(true);
  EXPECT_EQ(a.state().phase, Phase::Halted);
  a.clear_fault();
  a.set_external_effort(0);
  a.enable(true);
  EXPECT_EQ(a.state().phase, Phase::Running);
}

// A fault raised from outside (an over-temperature) gets the same reaction.
TEST(ServoAxis, InjectedFaultRampsDownAndKeepsTheFirstCode) {
  ServoAxis a = enabled_axis(1, DriveMode::Velocity);
  a.set_setpoint(Setpoint{0, 0.5, 0}, 0);
  a.run_us(200'000);
  a.raise_fault(0x4310);
  a.raise_fault(0x2310);
  EXPECT_EQ(a.state().fault, 0x4310);
  a.run_us(300'000);
  EXPECT_EQ(a.state().phase, Phase::Halted);
  EXPECT_EQ(a.state().load_velocity, 0.0);
}

// The same seed gives the same run to the bit; another seed another noise.
TEST(ServoAxis, DeterministicForASeed) {
  auto run = [](std::uint64_t seed) {
    ServoParams p = paper_servo_params(1);
    p.seed = seed;
    ServoAxis a(p);
    a.enable(true);
    for (int i = 0; i < 5; ++i) {
      a.set_setpoint(Setpoint{p.initial_position + 0.01 * (i % 2), 0, 0}, 0.05);
      a.run_us(100'000);
    }
    return a.state();
  };
  const AxisState x = run(7), y = run(7), z = run(8);
  EXPECT_EQ(x.load_position, y.load_position);
  EXPECT_EQ(x.position_counts, y.position_counts);
  EXPECT_EQ(x.measured_current_a, y.measured_current_a);
  EXPECT_NE(x.measured_current_a, z.measured_current_a);
}

}  // namespace
}  // namespace tendril::sim::lingxtend
