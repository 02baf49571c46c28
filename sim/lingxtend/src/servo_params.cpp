// The six axes' parameters (docs/simulation.md, "The LingXtend servo drives", derives each).
#include "tendril/sim/lingxtend/servo_params.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"

namespace tendril::sim::lingxtend {
namespace {

namespace bus = canopen::lingxtend_bus;
constexpr double k_pi = std::numbers::pi;
constexpr double k_g = 9.81;
// Sinusoidal PMSM: line-to-line peak back-EMF per rad/s over Kt (N m per A rms) = sqrt(2/3).
constexpr double k_pmsm_emf_per_kt = 0.816496580927726;

// What both sliders share: a 400 W class motor behind a 40 mm/turn belt pulley.
ServoParams slider(int axis) {
  ServoParams p{};
  p.name = axis == 0 ? "slider1" : "slider2";
  p.linear = true;
  p.supply_v = 48.0;            // paper, section II
  p.pwm_voltage_factor = 1.10;  // space-vector PWM run into overmodulation near top speed
  p.counts_per_unit = bus::counts_per_unit(static_cast<tendril::u8>(axis));
  p.rated_effort = bus::k_slider_rated_force_n;
  p.rated_current_a = bus::k_rated_current_a;
  const double r = bus::k_slider_m_per_turn / (2.0 * k_pi);  // m per motor rad
  // Kt from the bus contract: 200 N at the carriage for 5 A.
  p.motor.torque_constant_nm_a = p.rated_effort * r / p.rated_current_a;
  p.motor.back_emf_v_s_rad = k_pmsm_emf_per_kt * p.motor.torque_constant_nm_a;
  p.motor.resistance_ohm = 0.60;
  p.motor.rotor_inertia_kgm2 = 0.6e-4;  // low-inertia rotor plus the drive pulley
  p.motor.coulomb_nm = 0.02;
  p.motor.viscous_nm_s_rad = 2.0e-5;
  p.motor.peak_current_a = 3.0 * p.rated_current_a;
  p.motor.overcurrent_trip_a = 1.2 * p.motor.peak_current_a;
  p.motor.current_noise_a = 0.010;
  p.motor.brake_holding_nm = 2.0;
  p.transmission.load_per_motor_rad = r;
  // Slider 2 runs on the outer, longer belt of the inner-outer pair (paper, Fig. 3): half the
  // stiffness of slider 1's belt and a little more tooth play.
  p.transmission.stiffness = axis == 0 ? 4.0e5 : 2.0e5;
  p.transmission.damping_ratio = 0.05;
  p.transmission.backlash = axis == 0 ? 6.0e-6 : 12.0e-6;
  p.transmission.efficiency = 0.95;
  // Carriage (1.5 kg) plus half of the links, the platform, the serial part and the payload.
  p.load.inertia = 6.0;
  p.load.coulomb = 12.0;
  p.load.static_friction = 15.0;
  p.load.viscous = 5.0;
  p.load.friction_scatter = 0.10;
  p.load.gravity_at_level = 0.0;  // the rail is level
  p.loops.servo_rate_hz = 8000.0;
  p.loops.current_loop_hz = 1500.0;
  p.loops.velocity_loop_hz = 80.0;
  p.loops.velocity_integral_hz = 15.0;
  p.loops.position_loop_hz = 15.0;
  p.loops.velocity_filter_hz = 1000.0;
  p.loops.max_speed = 1.5;  // paper, Table III
  p.loops.quick_stop_decel = 10.0;
  p.loops.following_error_window = 0.010;
  p.loops.following_error_timeout_s = 0.020;
  const tendril::lingxtend::Model<double> m = tendril::lingxtend::default_model<double>();
  p.loops.min_position = 0.0;
  p.loops.max_position = m.rail_length_m - m.slider_length_m;
  p.loops.standstill_speed = 0.010;  // 4 counts per servo tick: above the encoder's jitter
  p.initial_position = axis == 0 ? 0.300 : 0.750;
  p.seed = 0x511D0000u + static_cast<std::uint64_t>(axis);
  return p;
}

// What the four joints share: a 200 W class motor behind a 50:1 harmonic gear.
ServoParams joint(int axis) {
  const int j = axis - 2;  // 0..3: theta1..theta4
  ServoParams p{};
  p.name = std::string("theta") + std::to_string(j + 1);
  p.linear = false;
  p.supply_v = 48.0;
  p.pwm_voltage_factor = 1.10;
  p.counts_per_unit = bus::counts_per_unit(static_cast<tendril::u8>(axis));
  p.rated_effort = bus::k_joint_rated_torque_nm;
  p.rated_current_a = bus::k_rated_current_a;
  const double n = bus::k_joint_gear_ratio;
  p.motor.torque_constant_nm_a = p.rated_effort / n / p.rated_current_a;
  p.motor.back_emf_v_s_rad = k_pmsm_emf_per_kt * p.motor.torque_constant_nm_a;
  p.motor.resistance_ohm = 0.50;
  p.motor.rotor_inertia_kgm2 = 0.25e-4;  // rotor plus the wave generator
  p.motor.coulomb_nm = 0.008;
  p.motor.viscous_nm_s_rad = 1.0e-5;
  p.motor.peak_current_a = 3.0 * p.rated_current_a;
  p.motor.overcurrent_trip_a = 1.2 * p.motor.peak_current_a;
  p.motor.current_noise_a = 0.010;
  p.motor.brake_holding_nm = 0.6;
  p.transmission.load_per_motor_rad = 1.0 / n;
  // Harmonic gears of size 14 (theta4) to 20 (theta1): torsional stiffness at the output.
  static constexpr double k_stiffness[4] = {2.0e4, 1.5e4, 1.0e4, 0.6e4};
  p.transmission.stiffness = k_stiffness[j];
  p.transmission.damping_ratio = 0.05;
  // "Lost motion" of a harmonic gear, about 0.3 arc-minute.
  p.transmission.backlash = 0.3 / 60.0 * k_pi / 180.0;
  p.transmission.efficiency = 0.80;
  // Inertia about each joint's axis of what it carries, with the 3 kg payload at the tip
  // (docs/simulation.md): theta1 carries d2 + d3 + d4, theta2 d3 + d4, theta3 d4, theta4 the
  // gripper about its own axis.
  static constexpr double k_inertia[4] = {0.80, 0.30, 0.060, 0.006};
  p.load.inertia = k_inertia[j];
  static constexpr double k_coulomb[4] = {1.2, 1.0, 0.8, 0.5};
  p.load.coulomb = k_coulomb[j];
  p.load.static_friction = 1.3 * k_coulomb[j];
  p.load.viscous = 0.5;
  p.load.friction_scatter = 0.10;
  // Pitch: the paper's 3 kg payload at d4 plus 0.6 kg of wrist and gripper at 70 mm.
  const tendril::lingxtend::Model<double> m = tendril::lingxtend::default_model<double>();
  p.load.gravity_at_level = j == 2 ? (3.0 * m.d4_m + 0.6 * 0.070) * k_g : 0.0;
  p.loops.servo_rate_hz = 8000.0;
  p.loops.current_loop_hz = 1500.0;
  p.loops.velocity_loop_hz = 100.0;
  p.loops.velocity_integral_hz = 20.0;
  // theta1 moves the whole serial part on its softest mode (about 25 Hz at the joint): a
  // slower position loop keeps its step's overshoot under 10 %.
  p.loops.position_loop_hz = j == 0 ? 12.0 : 20.0;
  p.loops.velocity_filter_hz = 1000.0;
  p.loops.max_speed = 6.0;  // 2865 rpm at the motor
  p.loops.quick_stop_decel = 30.0;
  p.loops.following_error_window = 0.05;
  p.loops.following_error_timeout_s = 0.020;
  p.loops.min_position = m.joint_rad[j].min;
  p.loops.max_position = m.joint_rad[j].max;
  p.loops.standstill_speed = 0.020;  // 2.6 counts per servo tick
  p.initial_position = 0.0;
  p.seed = 0x701A0000u + static_cast<std::uint64_t>(axis);
  return p;
}

}  // namespace

ServoParams paper_servo_params(int axis) {
  if (axis < 0 || axis >= bus::k_drives) {
    throw std::out_of_range("LingXtend servo axis " + std::to_string(axis) + " is not 0..5");
  }
  return axis < 2 ? slider(axis) : joint(axis);
}

double reflected_inertia_kgm2(const ServoParams& p) {
  const double r = p.transmission.load_per_motor_rad;
  return p.motor.rotor_inertia_kgm2 + p.load.inertia * r * r;
}

}  // namespace tendril::sim::lingxtend
