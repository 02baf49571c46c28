// The gearmotor's fit to the paper's figures, the worm's efficiencies, and the motor's
// behaviour inside the plant: no-load speed through the bridge, current at the operating
// torque, the armature's L/R.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "plant_testing.hpp"
#include "tendril/sim/gearmotor.hpp"
#include "tendril/sim/plant.hpp"

namespace tendril::sim {
namespace {

constexpr double k_pi = std::numbers::pi;
constexpr double rpm_per_rad_s = 60.0 / (2.0 * k_pi);

TEST(Gearmotor, FitReproducesThePaperFigures) {
  const GearmotorSpec spec = paper_gearmotor_spec();
  const Gearmotor g = fit_gearmotor(spec);
  // 24 V at the terminals, no load: 28 rpm at the output drawing the assumed 0.1 A.
  const SteadyState free = steady_state(g, 24.0, 0.0);
  EXPECT_NEAR(free.output_speed_rad_s * rpm_per_rad_s, 28.0, 1e-9);
  EXPECT_NEAR(free.current_a, 0.10, 1e-12);
  // 5 N m at the output: 75 % of the no-load speed.
  const SteadyState op = steady_state(g, 24.0, 5.0);
  EXPECT_NEAR(op.output_speed_rad_s * rpm_per_rad_s, 21.0, 1e-9);
  // The numbers docs/simulation.md tabulates.
  EXPECT_NEAR(g.motor.torque_constant_nm_a, 0.02869, 5e-6);
  EXPECT_NEAR(g.motor.resistance_ohm, 4.419, 5e-4);
  EXPECT_NEAR(op.current_a, 1.433, 5e-4);
  EXPECT_NEAR(g.motor.inductance_h / g.motor.resistance_ohm, 0.4526e-3, 1e-7);
  EXPECT_NEAR(g.motor.coulomb_nm, 1.435e-3, 1e-6);
  EXPECT_NEAR(g.motor.viscous_nm_s_rad, 1.748e-6, 1e-9);
}

TEST(Gearmotor, TheWormLocksAgainstAnyLoad) {
  const WormMesh w = paper_gearmotor_spec().worm;
  EXPECT_TRUE(self_locking(w));
  EXPECT_NEAR(forward_efficiency(w, false), 0.4626, 1e-4);
  EXPECT_NEAR(back_efficiency(w, false), -0.1418, 1e-4);
  EXPECT_LT(back_efficiency(w, true), back_efficiency(w, false));  // stronger at rest
  // Whichever way the load acts, the mesh resists the motor's motion in both directions.
  for (double load : {-8.0, -1.0, 1.0, 8.0}) {
    EXPECT_GT(mesh_torque_nm(w, 280, load, +1, false), 0) << load;
    EXPECT_LT(mesh_torque_nm(w, 280, load, -1, false), 0) << load;
  }
  // A steep worm (20 deg lead) is back-drivable: a load aiding the motion helps it.
  const WormMesh steep{20.0 * k_pi / 180.0, 0.10, 0.13};
  EXPECT_FALSE(self_locking(steep));
  EXPECT_LT(mesh_torque_nm(steep, 280, -8.0, +1, false), 0);
}

TEST(Gearmotor, BadSpecsAreRefusedByName) {
  GearmotorSpec s = paper_gearmotor_spec();
  s.no_load_current_a = 0;
  try {
    (void)fit_gearmotor(s);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_load_current_a"), std::string::npos) << e.what();
  }
  s = paper_gearmotor_spec();
  s.operating_speed_fraction = 1.2;
  EXPECT_THROW((void)fit_gearmotor(s), std::invalid_argument);
  s = paper_gearmotor_spec();
  s.worm.static_friction = 0.05;  // below the kinetic coefficient
  EXPECT_THROW((void)fit_gearmotor(s), std::invalid_argument);
}

// Axis 1 (no gravity on it) at full duty forward through the L298N: the output turns at the
// fitted motor's speed at the bridge's voltage. The bridge drops 1.4 V + 1.65 ohm x I, so
// the figure is 26.1 rpm, 7 % under the paper's 28 rpm (which holds at 24 V on the motor).
TEST(Gearmotor, NoLoadSpeedThroughTheBridge) {
  PlantParams pp = test::free_axis_params();
  Plant plant(pp);
  plant.set_bridge(0, control::HBridgeCommand{799, true, false});
  plant.step(0.2);  // mechanical time constant about 10 ms
  const double a0 = plant.state().axis[0].gearbox_axis_rad;
  plant.step(0.2);
  const double axis_rate = (plant.state().axis[0].gearbox_axis_rad - a0) / 0.2;
  const double output_rpm = axis_rate * 40.0 / 24.0 * rpm_per_rad_s;
  // The fitted motor at the terminal voltage the bridge leaves at the measured current; the
  // joint bearings add a small load at the output.
  const Gearmotor& g = pp.motors[0];
  const double i = plant.state().axis[0].mean_current_a;
  const double bearing_out_nm =
      (pp.bearings[0].coulomb_nm + pp.bearings[0].viscous_nm_s_rad * axis_rate) * 24.0 / 40.0;
  const SteadyState expect = steady_state(g, 24.0 - drive_drop_v(pp.bridge, i), bearing_out_nm);
  EXPECT_NEAR(output_rpm, expect.output_speed_rad_s * rpm_per_rad_s, 0.01);
  EXPECT_NEAR(i, expect.current_a, 0.002);
  EXPECT_NEAR(output_rpm, 26.1, 0.1);
  EXPECT_NEAR(output_rpm / 28.0, 1.0, 0.08);  // within 8 % of the paper's figure
  EXPECT_NEAR(plant.state().axis[0].terminal_v, 22.42, 0.02);
  // An ideal bridge (no drop) gives the paper's figure, less the bearing load.
  pp.bridge.source_drop_v = pp.bridge.sink_drop_v = 0;
  pp.bridge.source_resistance_ohm = pp.bridge.sink_resistance_ohm = pp.bridge.sense_resistor_ohm = 0;
  Plant ideal(pp);
  ideal.set_bridge(0, control::HBridgeCommand{799, true, false});
  ideal.step(0.3);
  EXPECT_NEAR(ideal.state().axis[0].output_rad_s * rpm_per_rad_s, 28.0, 0.1);
}

// 5 N m at the gearbox output (8.33 N m at the joint, eq. 2) from a tangential force at the
// endpoint of axis 1: the motor draws the fitted operating current.
TEST(Gearmotor, CurrentAtTheOperatingTorque) {
  PlantParams pp = test::free_axis_params();
  pp.bearings[0] = BearingParams{0.0, 0.0};
  Plant plant(pp);
  const double radius = plant.state().endpoint_m[0];  // 0.475 m in the calibration posture
  const double axis_torque = 5.0 * 40.0 / 24.0;
  // A force at right angles to the arm, opposing axis 1's positive turn, kept so as it turns.
  auto push = [&] {
    const double a1 = plant.state().axis[0].axis_rad;
    const double f = axis_torque / radius;
    plant.set_external_force_n(Vec3<double>{{f * std::sin(a1), -f * std::cos(a1), 0.0}});
  };
  push();
  plant.step(0.01);
  plant.set_bridge(0, control::HBridgeCommand{799, true, false});
  for (int k = 0; k < 250; ++k) {
    push();
    plant.step(0.001);
  }
  const AxisState& a = plant.state().axis[0];
  EXPECT_NEAR(a.load_torque_nm, -axis_torque, 1e-3);
  const Gearmotor& g = pp.motors[0];
  const double load_out = -a.load_torque_nm * 24.0 / 40.0;
  const SteadyState expect = steady_state(g, 24.0 - drive_drop_v(pp.bridge, a.mean_current_a), load_out);
  EXPECT_NEAR(a.mean_current_a, expect.current_a, 0.01);
  EXPECT_NEAR(a.output_rad_s, expect.output_speed_rad_s, 0.01);
  EXPECT_NEAR(a.mean_current_a, 1.43, 0.03);
  // Torque balance at the motor shaft: K i = friction + load / (ratio * eta_forward).
  const double eta = forward_efficiency(g.worm, false);
  EXPECT_NEAR(a.motor_torque_nm,
              g.motor.coulomb_nm + g.motor.viscous_nm_s_rad * a.motor_rad_s + load_out / (280.0 * eta),
              2e-4);
  // The belt carries the load to the joint.
  EXPECT_NEAR(a.belt_torque_nm, axis_torque, 0.01);
  // The sense pin reads the same current through its RC filter and the 10-bit ADC.
  EXPECT_NEAR(a.sense_ma, 1000.0 * a.mean_current_a, 12.0);
}

// A voltage step on a standing motor: the current rises with the armature's L/R (the motor
// barely turns in that time, its mechanical time constant being 20 times longer).
TEST(Gearmotor, ElectricalTimeConstant) {
  PlantParams pp = test::free_axis_params();
  Plant plant(pp);
  const Gearmotor& g = pp.motors[0];
  const double r_loop = g.motor.resistance_ohm + pp.bridge.source_resistance_ohm +
                        pp.bridge.sink_resistance_ohm + pp.bridge.sense_resistor_ohm;
  const double tau = g.motor.inductance_h / r_loop;
  const double i_final = (24.0 - pp.bridge.source_drop_v - pp.bridge.sink_drop_v) / r_loop;
  plant.set_bridge(0, control::HBridgeCommand{799, true, false});
  double t63 = -1, prev_t = 0, prev_i = 0;
  for (int k = 0; k < 200 && t63 < 0; ++k) {
    plant.step(5e-6);
    const double i = plant.state().axis[0].current_a;
    if (i >= 0.632 * i_final) t63 = prev_t + (plant.time_s() - prev_t) * (0.632 * i_final - prev_i) / (i - prev_i);
    prev_t = plant.time_s();
    prev_i = i;
  }
  ASSERT_GT(t63, 0);
  EXPECT_NEAR(t63 / tau, 1.0, 0.05) << "tau " << tau << " s";
  EXPECT_NEAR(tau, 0.329e-3, 0.005e-3);  // L over R plus the bridge's 1.65 ohm
}

}  // namespace
}  // namespace tendril::sim
