// The servo axis: the drive's loops at servo_rate_hz on the quantised encoder, the physics in
// k_substep_us substeps (servo_axis.hpp draws the structure).
#include "tendril/sim/lingxtend/servo_axis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tendril::sim::lingxtend {
namespace {

constexpr double k_two_pi = 2.0 * std::numbers::pi;
constexpr double k_counts_per_motor_rad = 131072.0 / k_two_pi;
// A kinetic brake torque of 80 % of the holding torque once the brake slips.
constexpr double k_brake_kinetic_ratio = 0.8;
// Time at standstill after the quick-stop ramp before the brake engages (s).
constexpr double k_standstill_hold_s = 0.005;
// Longest the axis may take past the end of its ramp to come to standstill: an axis that
// cannot stop (driven by an external load beyond its torque) is braked then regardless (s).
constexpr double k_stop_overrun_s = 0.5;

double sign_of(double x) {
  return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
}

// Backlash as a dead band of width `play` centred on zero deflection.
double past_play(double deflection, double play) {
  const double half = 0.5 * play;
  if (deflection > half) return deflection - half;
  if (deflection < -half) return deflection + half;
  return 0.0;
}

}  // namespace

ServoAxis::ServoAxis(ServoParams p) : p_(std::move(p)), rng_(p_.seed) {
  const LoopParams& l = p_.loops;
  if (!(l.servo_rate_hz > 0) || !(p_.transmission.load_per_motor_rad > 0) ||
      !(p_.load.inertia > 0) || !(p_.motor.rotor_inertia_kgm2 > 0)) {
    throw std::invalid_argument("servo axis " + p_.name +
                                ": servo rate, transmission ratio and inertias must be > 0");
  }
  const double tick_us = 1e6 / l.servo_rate_hz;
  substeps_per_tick_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(tick_us / static_cast<double>(k_substep_us))));
  servo_dt_ = static_cast<double>(substeps_per_tick_ * k_substep_us) * 1e-6;
  kp_ = k_two_pi * l.position_loop_hz;
  kv_ = reflected_inertia_kgm2(p_) * k_two_pi * l.velocity_loop_hz;
  ki_ = k_two_pi * l.velocity_integral_hz;
  damping_ =
      2.0 * p_.transmission.damping_ratio * std::sqrt(p_.transmission.stiffness * p_.load.inertia);
  coulomb_now_ = p_.load.coulomb;
  static_now_ = p_.load.static_friction;
  s_.load_position = p_.initial_position;
  s_.motor_angle_rad = p_.initial_position / p_.transmission.load_per_motor_rad;
  measure();
  last_counts_ = s_.position_counts;
  s_.reference_position = s_.measured_position;
  interp_from_ = interp_to_ = s_.measured_position;
}

void ServoAxis::enable(bool on) {
  if (on) {
    if (s_.fault != 0 || s_.phase == Phase::Running || s_.phase == Phase::Stopping) return;
    s_.phase = Phase::Running;
    s_.brake_engaged = false;
    integral_ = 0;
    following_s_ = 0;
    s_.reference_position = s_.measured_position;
    interp_from_ = interp_to_ = s_.measured_position;
    interp_s_ = interp_t_ = 0;
    target_ = Setpoint{s_.measured_position, 0, 0};
    return;
  }
  s_.phase = Phase::Off;
  s_.brake_engaged = true;
  current_cmd_a_ = 0;
  s_.current_a = 0;
  integral_ = 0;
}

void ServoAxis::quick_stop() {
  if (s_.phase != Phase::Running) return;
  s_.phase = Phase::Stopping;
  ramp_velocity_ = s_.measured_velocity;
  ramp_position_ = s_.measured_position;
  standstill_s_ = overrun_s_ = 0;
}

void ServoAxis::set_mode(DriveMode m) {
  if (m == s_.mode) return;
  s_.mode = m;
  // Bumpless: the new mode starts from where the axis is.
  s_.reference_position = s_.measured_position;
  interp_from_ = interp_to_ = s_.measured_position;
  interp_s_ = interp_t_ = 0;
  target_ = Setpoint{s_.measured_position, 0, 0};
}

void ServoAxis::set_setpoint(const Setpoint& s, double interpolation_s) {
  target_ = s;
  bool limited = false;
  if (s_.mode == DriveMode::Position) {
    double to = s.position;
    if (to < p_.loops.min_position || to > p_.loops.max_position) {
      to = std::clamp(to, p_.loops.min_position, p_.loops.max_position);
      limited = true;
    }
    interp_from_ = s_.reference_position;
    interp_to_ = to;
    interp_s_ = std::max(0.0, interpolation_s);
    interp_t_ = 0;
    if (interp_s_ <= 0) s_.reference_position = to;
  }
  target_limited_ = limited;
}

void ServoAxis::raise_fault(std::uint16_t code) {
  if (code == 0) return;
  if (s_.fault == 0) s_.fault = code;
  if (s_.phase == Phase::Running) {
    s_.phase = Phase::Stopping;
    ramp_velocity_ = s_.measured_velocity;
    ramp_position_ = s_.measured_position;
    standstill_s_ = overrun_s_ = 0;
  }
}

void ServoAxis::clear_fault() {
  if (s_.phase == Phase::Stopping) return;  // the fault reaction finishes first
  s_.fault = 0;
  if (s_.phase == Phase::Halted) s_.phase = Phase::Off;
}

void ServoAxis::run_us(std::uint64_t us) {
  const std::uint64_t total = leftover_us_ + us;
  const std::uint64_t steps = total / k_substep_us;
  leftover_us_ = total % k_substep_us;
  const double h = static_cast<double>(k_substep_us) * 1e-6;
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (substep_count_ % substeps_per_tick_ == 0) servo_tick();
    substep(h);
    ++substep_count_;
    s_.time_us += k_substep_us;
  }
}

double ServoAxis::limit_current(double i_cmd) const {
  const double peak = p_.motor.peak_current_a;
  return std::clamp(i_cmd, -peak, peak);
}

void ServoAxis::measure() {
  const double counts = std::floor(s_.motor_angle_rad * k_counts_per_motor_rad);
  s_.position_counts = static_cast<std::int32_t>(counts);
  s_.measured_position = static_cast<double>(s_.position_counts) / p_.counts_per_unit;
}

// One cycle of the drive's firmware: measure, generate the reference, position P, velocity PI,
// current command; supervise the following error and the current.
void ServoAxis::servo_tick() {
  const double dt = servo_dt_;
  const double lpm = p_.transmission.load_per_motor_rad;
  measure();
  // Encoder-differenced speed, low-pass filtered (motor rad/s, then load units).
  const double raw_w =
      static_cast<double>(s_.position_counts - last_counts_) / k_counts_per_motor_rad / dt;
  last_counts_ = s_.position_counts;
  const double a = 1.0 - std::exp(-k_two_pi * p_.loops.velocity_filter_hz * dt);
  filtered_w_ += a * (raw_w - filtered_w_);
  s_.measured_velocity = filtered_w_ * lpm;
  noise_a_ = p_.motor.current_noise_a * normal_(rng_);
  s_.measured_current_a = s_.current_a + noise_a_;

  if (s_.phase != Phase::Running && s_.phase != Phase::Stopping) {
    current_cmd_a_ = 0;
    integral_ = 0;
    s_.following_error = 0;
    s_.internal_limit = false;
    s_.reference_position = s_.measured_position;
    return;
  }

  if (std::fabs(s_.measured_current_a) > p_.motor.overcurrent_trip_a) {
    raise_fault(k_fault_overcurrent);
  }

  const double vmax = p_.loops.max_speed;
  bool limited = target_limited_;
  double v_cmd = 0;  // load units/s, to the velocity loop
  double i_ff = 0;   // A, torque feed-forward
  bool torque_mode = false;
  if (s_.phase == Phase::Stopping) {
    // The quick-stop ramp: a velocity reference falling to zero at quick_stop_decel, tracked
    // with the position loop on its integral.
    const double dv = p_.loops.quick_stop_decel * dt;
    ramp_velocity_ =
        std::fabs(ramp_velocity_) <= dv ? 0.0 : ramp_velocity_ - dv * sign_of(ramp_velocity_);
    ramp_position_ += ramp_velocity_ * dt;
    s_.reference_position = ramp_position_;
    v_cmd = kp_ * (ramp_position_ - s_.measured_position) + ramp_velocity_;
    s_.following_error = 0;
    if (ramp_velocity_ == 0) overrun_s_ += dt;
    if (ramp_velocity_ == 0 && std::fabs(s_.measured_velocity) < p_.loops.standstill_speed) {
      standstill_s_ += dt;
    } else {
      standstill_s_ = 0;
    }
    if (standstill_s_ >= k_standstill_hold_s || overrun_s_ >= k_stop_overrun_s) {
      {
        s_.phase = Phase::Halted;
        s_.brake_engaged = true;
        current_cmd_a_ = 0;
        integral_ = 0;
        return;
      }
    }
  } else if (s_.mode == DriveMode::Position) {
    if (interp_s_ > 0 && interp_t_ < interp_s_) {
      interp_t_ = std::min(interp_s_, interp_t_ + dt);
      s_.reference_position = interp_from_ + (interp_to_ - interp_from_) * (interp_t_ / interp_s_);
    } else {
      s_.reference_position = interp_to_;
    }
    s_.following_error = s_.reference_position - s_.measured_position;
    v_cmd = kp_ * s_.following_error + target_.velocity;
    i_ff = target_.effort * lpm / p_.motor.torque_constant_nm_a;
    if (std::fabs(s_.following_error) > p_.loops.following_error_window) {
      following_s_ += dt;
      if (following_s_ > p_.loops.following_error_timeout_s) raise_fault(k_fault_following_error);
    } else {
      following_s_ = 0;
    }
  } else if (s_.mode == DriveMode::Velocity) {
    s_.reference_position = s_.measured_position;
    s_.following_error = 0;
    v_cmd = target_.velocity;
    i_ff = target_.effort * lpm / p_.motor.torque_constant_nm_a;
  } else {
    s_.reference_position = s_.measured_position;
    s_.following_error = 0;
    torque_mode = true;
  }

  double i_cmd = 0;
  if (torque_mode) {
    i_cmd = target_.effort * lpm / p_.motor.torque_constant_nm_a;
    // A torque-controlled axis still stops at the software limits and at its speed limit.
    const double x = s_.measured_position, v = s_.measured_velocity;
    if ((x >= p_.loops.max_position && i_cmd > 0) || (x <= p_.loops.min_position && i_cmd < 0) ||
        (v > vmax && i_cmd > 0) || (v < -vmax && i_cmd < 0)) {
      i_cmd = 0;
      limited = true;
    }
    integral_ = 0;
  } else {
    if (v_cmd > vmax || v_cmd < -vmax) {
      v_cmd = std::clamp(v_cmd, -vmax, vmax);
      limited = true;
    }
    // Software limits: no velocity further out once there.
    if ((s_.measured_position >= p_.loops.max_position && v_cmd > 0) ||
        (s_.measured_position <= p_.loops.min_position && v_cmd < 0)) {
      if (s_.mode == DriveMode::Velocity) {
        v_cmd = 0;
        limited = true;
      }
    }
    const double w_err = v_cmd / lpm - filtered_w_;  // motor rad/s
    const double i_p = kv_ * w_err / p_.motor.torque_constant_nm_a;
    const double i_unlimited = i_p + kv_ * ki_ * integral_ / p_.motor.torque_constant_nm_a + i_ff;
    i_cmd = limit_current(i_unlimited);
    // Conditional integration: the integral stops growing while the current is saturated in
    // the direction of the error (anti-windup).
    if (i_cmd == i_unlimited || sign_of(w_err) != sign_of(i_unlimited)) integral_ += w_err * dt;
  }
  i_cmd = limit_current(i_cmd);
  if (std::fabs(i_cmd) >= p_.motor.peak_current_a) limited = true;
  s_.internal_limit = limited;
  // The current loop regulates the measured current: the actual one is off by the sense noise.
  current_cmd_a_ = i_cmd - noise_a_;
}

double ServoAxis::friction_step(double v, double net, double mass, double stat, double kinetic,
                                double viscous, double h, bool& stuck, bool is_load) {
  if (stuck) {
    if (std::fabs(net) <= stat) return 0.0;
    stuck = false;
    if (is_load) draw_coulomb();
  }
  if (v == 0 && std::fabs(net) <= stat) {
    // At rest after a reversal, with the force now below breakaway: it sticks.
    stuck = true;
    if (is_load) draw_static();
    return 0.0;
  }
  const double dir = v != 0 ? sign_of(v) : sign_of(net);
  const double f = net - dir * kinetic;
  const double v_new = (v + h * f / mass) / (1.0 + h * viscous / mass);  // implicit viscous
  if ((v != 0 && sign_of(v_new) != sign_of(v)) || (v == 0 && sign_of(v_new) != dir)) {
    // The friction would reverse the motion: the body stops here, and sticks unless the
    // applied force exceeds breakaway.
    if (std::fabs(net) <= stat) {
      stuck = true;
      if (is_load) draw_static();
    }
    return 0.0;
  }
  return v_new;
}

void ServoAxis::draw_coulomb() {
  const double r = 1.0 + p_.load.friction_scatter * normal_(rng_);
  coulomb_now_ = p_.load.coulomb * std::clamp(r, 0.5, 1.5);
}

void ServoAxis::draw_static() {
  const double r = 1.0 + p_.load.friction_scatter * normal_(rng_);
  static_now_ = std::max(coulomb_now_, p_.load.static_friction * std::clamp(r, 0.5, 1.5));
}

// One physics substep: current loop, transmission, motor shaft, load (semi-implicit Euler).
void ServoAxis::substep(double h) {
  const MotorParams& m = p_.motor;
  const TransmissionParams& t = p_.transmission;
  const double lpm = t.load_per_motor_rad;
  const bool powered = s_.phase == Phase::Running || s_.phase == Phase::Stopping;

  // Current loop (first order) inside the inverter's voltage: R i + Ke w <= Vmax.
  if (powered) {
    const double v_max = p_.supply_v * p_.pwm_voltage_factor;
    const double e = m.back_emf_v_s_rad * s_.motor_speed_rad_s;
    const double i_hi = (v_max - e) / m.resistance_ohm;
    const double i_lo = (-v_max - e) / m.resistance_ohm;
    const double i_target = std::clamp(current_cmd_a_, std::min(i_lo, i_hi), std::max(i_lo, i_hi));
    const double a = 1.0 - std::exp(-k_two_pi * p_.loops.current_loop_hz * h);
    s_.current_a += a * (i_target - s_.current_a);
  } else {
    s_.current_a = 0;
  }
  const double torque = m.torque_constant_nm_a * s_.current_a;

  // The transmission: a spring and damper past the play, at the load.
  const double deflection = s_.motor_angle_rad * lpm - s_.load_position;
  const double stretch = past_play(deflection, t.backlash);
  const double rate = s_.motor_speed_rad_s * lpm - s_.load_velocity;
  const double effort = stretch != 0 ? t.stiffness * stretch + damping_ * rate : 0.0;
  s_.transmission_effort = effort;

  // The motor shaft: drive torque, the transmission's reaction, bearing friction, the brake.
  const double net_m = torque - effort * lpm;
  const double brake = s_.brake_engaged ? m.brake_holding_nm : 0.0;
  s_.motor_speed_rad_s = friction_step(
      s_.motor_speed_rad_s, net_m, m.rotor_inertia_kgm2, m.coulomb_nm + brake,
      m.coulomb_nm + k_brake_kinetic_ratio * brake, m.viscous_nm_s_rad, h, motor_stuck_, false);
  s_.motor_angle_rad += s_.motor_speed_rad_s * h;

  // The load: the transmission, gravity, the external effort, friction with stick-slip.
  const double gravity = p_.linear ? 0.0 : -p_.load.gravity_at_level * std::cos(s_.load_position);
  const double net_l = effort + gravity + external_;
  s_.load_velocity = friction_step(s_.load_velocity, net_l, p_.load.inertia, static_now_,
                                   coulomb_now_, p_.load.viscous, h, load_stuck_, true);
  s_.load_position += s_.load_velocity * h;

  // What the 48 V supply delivers: mechanical plus copper power (negative when braking).
  s_.supply_current_a =
      (torque * s_.motor_speed_rad_s + m.resistance_ohm * s_.current_a * s_.current_a) /
      p_.supply_v;
}

}  // namespace tendril::sim::lingxtend
