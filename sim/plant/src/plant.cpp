// The simulated worm arm: composition of bridge, motor, worm, belt and links, and the
// fixed-step integration (docs/simulation.md, "Integration").
#include "tendril/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "tendril/arms/worm3dof_drive.hpp"

namespace tendril::sim {
namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

template <typename V>
std::string describe(const char* name, V value, const char* rule) {
  std::ostringstream s;
  s << name << " = " << value << ": " << rule;
  return s.str();
}

double deg(double d) { return d * std::numbers::pi / 180.0; }

// Inverse of a symmetric positive-definite 3x3 matrix by cofactors.
Mat3d inverse3(const Mat3d& a) {
  const auto& m = a.m;
  Mat3d c{};
  c.m[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  c.m[0][1] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
  c.m[0][2] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
  c.m[1][0] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  c.m[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
  c.m[1][2] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
  c.m[2][0] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  c.m[2][1] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
  c.m[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const double inv_det = 1.0 / (m[0][0] * c.m[0][0] + m[0][1] * c.m[1][0] + m[0][2] * c.m[2][0]);
  for (auto& row : c.m)
    for (double& x : row) x *= inv_det;
  return c;
}

}  // namespace

Plant::Plant(const PlantParams& p) : p_(p), gripper_(p.gripper) {
  if (!(p_.substep_s > 0 && p_.substep_s <= 1e-3))
    bad(describe("PlantParams::substep_s", p_.substep_s, "must be in (0, 1e-3] s"));
  if (!(p_.bridge.pwm_frequency_hz > 0))
    bad(describe("L298nParams::pwm_frequency_hz", p_.bridge.pwm_frequency_hz, "must be > 0"));
  for (usize i = 0; i < 3; ++i) {
    const BeltParams& b = p_.belts[i];
    if (!(b.stiffness_nm_rad > 0) || !(b.damping_nm_s_rad >= 0) || !(b.backlash_deg >= 0) ||
        !(b.slip_torque_nm > 0) || !(b.joint_teeth > 0))
      bad(describe("PlantParams::belts index", i,
                   "stiffness, slip torque and teeth must be > 0, damping and backlash >= 0"));
    const MotorParams& m = p_.motors[i].motor;
    if (!(m.resistance_ohm > 0) || !(m.inductance_h > 0) || !(m.torque_constant_nm_a > 0) ||
        !(m.rotor_inertia_kgm2 > 0) || !(p_.motors[i].ratio > 0))
      bad(describe("PlantParams::motors index", i,
                   "R, L, K, rotor inertia and ratio must be > 0"));
  }
  for (usize i = 0; i < 3; ++i) mesh_[i] = efficiencies(p_.motors[i].worm);
  const u32 pulses = static_cast<u32>(std::lround(p_.model.drive.encoder_pulses_per_motor_rev));
  for (Axis& a : ax_) a.encoder = HallEncoder(pulses, p_.encoder_phase_cycles);
  power_up();
}

void Plant::check_axis(usize axis, const char* what) const {
  if (axis >= 3) bad(describe(what, axis, "axis index must be 0, 1 or 2"));
}

double Plant::total_ratio(usize i) const {
  return p_.motors[i].ratio * worm3dof::belt_ratio(p_.model);
}

double Plant::gearbox_axis_rad(usize i) const {
  return ax_[i].gearbox_zero_rad + ax_[i].motor_rad / total_ratio(i);
}

double Plant::endpoint_mass_kg() const {
  return p_.gripper.mass_kg + payload_kg_ + gripper_.held_mass_kg();
}

void Plant::power_up() { power_up(p_.model.canonical_rad); }

void Plant::power_up(const Vec3<double>& theta_rad) {
  if (!all_finite(theta_rad)) bad("Plant::power_up: joint angles must be finite");
  const worm3dof::Joints<double> q =
      worm3dof::complete(p_.model, theta_rad[0], theta_rad[1], theta_rad[2]);
  const Vec3<double> a = worm3dof::axis_from_control(worm3dof::control_angles(q));
  time_s_ = 0;
  supply_on_ = true;
  gripper_.power_up();
  for (usize i = 0; i < 3; ++i) {
    Axis& x = ax_[i];
    const HallEncoder enc = x.encoder;
    x = Axis{};
    x.encoder = enc;
    x.encoder.set_fault(Channel::A, ChannelFault::None);
    x.encoder.set_fault(Channel::B, ChannelFault::None);
    x.axis_rad = a[i];
    x.backlash_rad = deg(p_.belts[i].backlash_deg);
    x.slip_torque_nm = p_.belts[i].slip_torque_nm;
  }
  // The arm at rest: each belt stretched by what holds the joint still (the motors locked by
  // their worms), on the loaded side of any backlash.
  const Vec3<double> load = external_loads(true);
  for (usize i = 0; i < 3; ++i) {
    Axis& x = ax_[i];
    const double elastic = -load[i] / p_.belts[i].stiffness_nm_rad;
    const double half = 0.5 * x.backlash_rad;
    const double stretch = elastic + (elastic > 0 ? half : (elastic < 0 ? -half : 0.0));
    x.gearbox_zero_rad = x.axis_rad + stretch;
    x.encoder.power_up(0.0);
    x.belt_torque_nm = -load[i];
  }
  refresh_state();
}

// --- Inputs, environment, faults ---

void Plant::set_bridge(usize axis, const control::HBridgeCommand& c) {
  check_axis(axis, "Plant::set_bridge");
  ax_[axis].pins = pins_from_command(c, p_.bridge.pwm_top);
}

void Plant::set_bridges(const control::HBridgeCommand (&c)[3]) {
  for (usize i = 0; i < 3; ++i) set_bridge(i, c[i]);
}

void Plant::set_bridge_pins(usize axis, const BridgePins& pins) {
  check_axis(axis, "Plant::set_bridge_pins");
  if (!(pins.enable_duty >= 0 && pins.enable_duty <= 1))
    bad(describe("Plant::set_bridge_pins enable_duty", pins.enable_duty, "must be in [0, 1]"));
  ax_[axis].pins = pins;
}

void Plant::disable_bridges() {
  for (Axis& a : ax_) a.pins.enable_duty = 0;
}

void Plant::set_gripper_us(u16 pulse_us) { gripper_.command_us(pulse_us); }

void Plant::set_payload_kg(double kg) {
  if (!(kg >= 0) || !std::isfinite(kg)) bad(describe("Plant::set_payload_kg", kg, "must be >= 0 kg"));
  payload_kg_ = kg;
}

void Plant::set_external_force_n(const Vec3<double>& f_n) {
  if (!all_finite(f_n)) bad("Plant::set_external_force_n: force must be finite");
  external_f_ = f_n;
}

usize Plant::add_obstacle(const Obstacle& o) {
  obstacles_.push_back(o);
  return obstacles_.size() - 1;
}

void Plant::clear_obstacles() { obstacles_.clear(); }

bool Plant::place_object(double width_m, double mass_kg) {
  return gripper_.place_object(width_m, mass_kg);
}

void Plant::remove_object() { gripper_.remove_object(); }

void Plant::set_supply_on(bool on) { supply_on_ = on; }

void Plant::set_motor_open(usize axis, bool open) {
  check_axis(axis, "Plant::set_motor_open");
  ax_[axis].wire_open = open;
}

void Plant::set_encoder_fault(usize axis, Channel ch, ChannelFault f) {
  check_axis(axis, "Plant::set_encoder_fault");
  ax_[axis].encoder.set_fault(ch, f);
}

void Plant::set_jam_nm(usize axis, double extra_friction_nm) {
  check_axis(axis, "Plant::set_jam_nm");
  if (!(extra_friction_nm >= 0) || !std::isfinite(extra_friction_nm))
    bad(describe("Plant::set_jam_nm extra friction", extra_friction_nm, "must be >= 0 N m"));
  ax_[axis].jam_nm = extra_friction_nm;
}

void Plant::set_locked(usize axis, bool locked) {
  check_axis(axis, "Plant::set_locked");
  ax_[axis].locked = locked;
  if (locked) ax_[axis].axis_rad_s = 0;
}

void Plant::set_backlash_deg(usize axis, double d) {
  check_axis(axis, "Plant::set_backlash_deg");
  if (!(d >= 0) || !std::isfinite(d)) bad(describe("Plant::set_backlash_deg", d, "must be >= 0 deg"));
  ax_[axis].backlash_rad = deg(d);
}

void Plant::slip_belt(usize axis, int teeth) {
  check_axis(axis, "Plant::slip_belt");
  const double jump = teeth * 2.0 * std::numbers::pi / p_.belts[axis].joint_teeth;
  ax_[axis].axis_rad += jump;
  ax_[axis].slip_rad -= jump;
  ax_[axis].slips += static_cast<u32>(teeth < 0 ? -teeth : teeth);
  refresh_state();
}

void Plant::set_belt_slip_torque_nm(usize axis, double nm) {
  check_axis(axis, "Plant::set_belt_slip_torque_nm");
  if (!(nm > 0)) bad(describe("Plant::set_belt_slip_torque_nm", nm, "must be > 0 N m"));
  ax_[axis].slip_torque_nm = nm;
}

i32 Plant::encoder_count(usize axis) const {
  check_axis(axis, "Plant::encoder_count");
  return ax_[axis].encoder.count();
}

EncoderLevels Plant::encoder_levels(usize axis) const {
  check_axis(axis, "Plant::encoder_levels");
  return ax_[axis].encoder.levels();
}

// --- Physics ---

// Gravity, endpoint forces and end stops as generalized forces on the axes (N m); also the
// mass matrix and velocity terms (dyn_), the contact force and, when `endpoint` is set or an
// obstacle needs them, the endpoint's position and velocity. (Without obstacles and external
// force the sub-steps skip the kinematics: gravity comes from the mass model alone.)
Vec3<double> Plant::external_loads(bool endpoint) {
  const worm3dof::Model<double>& m = p_.model;
  const Vec3<double> a{{ax_[0].axis_rad, ax_[1].axis_rad, ax_[2].axis_rad}};
  const Vec3<double> ad{{ax_[0].axis_rad_s, ax_[1].axis_rad_s, ax_[2].axis_rad_s}};
  const worm3dof::Joints<double> q =
      worm3dof::joints_from_control(m, worm3dof::control_from_axis(a));
  const double qd[4] = {ad[0], ad[1], ad[2] - ad[1], -ad[2]};
  const double end_kg = endpoint_mass_kg();
  if (end_kg != moments_kg_) {  // the payload or the held object changed
    moments_ = mass_moments(m, p_.masses, end_kg);
    moments_kg_ = end_kg;
  }
  dyn_ = axis_dynamics(moments_, a, ad, p_.gravity_m_s2);

  const bool forces = external_f_[0] != 0 || external_f_[1] != 0 || external_f_[2] != 0;
  Vec4<double> tau{};
  contact_n_ = Vec3<double>{};
  if (endpoint || forces || !obstacles_.empty()) {
    endpoint_m_ = worm3dof::forward(m, q).p_m;
    const Mat4<double> j = worm3dof::jacobian(m, q);
    for (usize r = 0; r < 3; ++r) {
      endpoint_m_s_[r] = 0;
      for (usize c = 0; c < 4; ++c) endpoint_m_s_[r] += j.m[r][c] * qd[c];
    }
    for (const Obstacle& o : obstacles_) contact_n_ = contact_n_ + contact(o, endpoint_m_, endpoint_m_s_).force_n;
    // Endpoint force through J^T (eq. 16), mapped to the axes below by virtual work.
    const Vec3<double> f = external_f_ + contact_n_;
    for (usize c = 0; c < 4; ++c) tau[c] = j.m[0][c] * f[0] + j.m[1][c] * f[1] + j.m[2][c] * f[2];
  }
  // The end stops on theta1..theta3.
  std::array<bool, 3> stop{};
  if (p_.stops.enabled) {
    const double margin = deg(p_.stops.margin_deg);
    for (usize k = 0; k < 3; ++k) {
      const double lo = m.joint_rad[k].min - margin, hi = m.joint_rad[k].max + margin;
      double t = 0;
      if (q[k] > hi) t = std::min(0.0, -p_.stops.stiffness_nm_rad * (q[k] - hi) - p_.stops.damping_nm_s_rad * qd[k]);
      if (q[k] < lo) t = std::max(0.0, p_.stops.stiffness_nm_rad * (lo - q[k]) - p_.stops.damping_nm_s_rad * qd[k]);
      stop[k] = q[k] > hi || q[k] < lo;
      tau[k] += t;
    }
  }
  const Vec3<double> q_end = worm3dof::axis_torques(tau);
  Vec3<double> load{};
  for (usize i = 0; i < 3; ++i) {
    load[i] = dyn_.gravity_nm[i] + q_end[i];
    ax_[i].load_torque_nm = load[i];
  }
  ax_[0].end_stop = stop[0];
  ax_[1].end_stop = stop[1] || stop[2];  // theta3's stop acts on axes 2 and 3
  ax_[2].end_stop = stop[2];
  return load;
}

// The belt's pull on the joint pulley (N m), with the dead band and tooth skipping.
double Plant::belt_torque(usize i) {
  Axis& a = ax_[i];
  const BeltParams& b = p_.belts[i];
  const double pitch = 2.0 * std::numbers::pi / b.joint_teeth;
  const double defl = gearbox_axis_rad(i) - a.axis_rad - a.slip_rad;
  const double rate = a.motor_rad_s / total_ratio(i) - a.axis_rad_s;
  if (a.skipping != 0) {
    // Riding over a tooth: the belt carries its slip torque until it has moved a whole
    // pitch and drops into the next groove, or falls back into the one it left.
    const double moved = a.skipping * (defl - a.skip_start_rad);
    if (moved >= pitch) {
      a.slip_rad += a.skipping * pitch;
      ++a.slips;
      a.skipping = 0;
      return belt_torque(i);
    }
    if (moved <= 0) {
      a.skipping = 0;
      return belt_torque(i);
    }
    return a.skipping * a.slip_torque_nm;
  }
  const double half = 0.5 * a.backlash_rad;
  double t = 0;
  if (half > 0) {
    if (std::fabs(defl) > half) {
      const double e = defl - std::copysign(half, defl);
      t = b.stiffness_nm_rad * e + b.damping_nm_s_rad * rate;
      if (t * e < 0) t = 0;  // the slack side cannot pull
    }
  } else {
    t = b.stiffness_nm_rad * defl + b.damping_nm_s_rad * rate;
  }
  if (std::fabs(t) > a.slip_torque_nm) {
    a.skipping = t > 0 ? 1 : -1;
    a.skip_start_rad = defl;
    return a.skipping * a.slip_torque_nm;
  }
  return t;
}

// Motor shaft: drive torque against brush friction and the worm mesh, with stick-slip.
void Plant::motor_side(usize i, double h, double motor_torque_nm, double belt_torque_nm) {
  Axis& a = ax_[i];
  const Gearmotor& g = p_.motors[i];
  const MotorParams& m = g.motor;
  const double load_out = belt_torque_nm / worm3dof::belt_ratio(p_.model);  // at the output
  const double drive = motor_torque_nm - m.viscous_nm_s_rad * a.motor_rad_s;
  auto net = [&](int s, bool rest) {
    return drive - s * (rest ? m.static_nm : m.coulomb_nm) -
           mesh_torque_nm(mesh_[i], g.ratio, load_out, s, rest);
  };
  const double k = h / m.rotor_inertia_kgm2;
  double w = a.motor_rad_s;
  if (w > 0) {
    w = std::max(0.0, w + k * net(+1, false));
  } else if (w < 0) {
    w = std::min(0.0, w + k * net(-1, false));
  } else if (net(+1, true) > 0) {
    w = k * net(+1, false);
  } else if (net(-1, true) < 0) {
    w = k * net(-1, false);
  }
  a.motor_rad_s = w;
  a.motor_rad += h * w;
}

// Links: M (A'' ) + h = Q, viscous bearing drag implicit, Coulomb friction, jams and locks as
// bounded impulses (projected Gauss-Seidel on the inverse mass matrix).
void Plant::link_side(double h, const Vec3<double>& q_gen) {
  Mat3d lhs = dyn_.mass;
  Vec3<double> rhs{};
  for (usize i = 0; i < 3; ++i) {
    lhs.m[i][i] += h * p_.bearings[i].viscous_nm_s_rad;
    for (usize c = 0; c < 3; ++c) rhs[i] += dyn_.mass.m[i][c] * ax_[c].axis_rad_s;
    rhs[i] += h * (q_gen[i] - dyn_.bias_nm[i]);
  }
  const Mat3d w = inverse3(lhs);
  Vec3<double> v = w * rhs;
  double bound[3];
  for (usize i = 0; i < 3; ++i) {
    bound[i] = ax_[i].locked ? std::numeric_limits<double>::infinity()
                             : h * (p_.bearings[i].coulomb_nm + ax_[i].jam_nm);
  }
  // Axis 1 is decoupled from 2 and 3 (M is block diagonal), so the sweeps converge at once
  // for it and in a few passes for the pair; stop when no velocity moves by 1e-12 rad/s.
  double impulse[3] = {0, 0, 0};
  double inv_w[3];
  for (usize i = 0; i < 3; ++i) inv_w[i] = 1.0 / w.m[i][i];
  for (int it = 0; it < 8; ++it) {
    double largest = 0;
    for (usize i = 0; i < 3; ++i) {
      if (!(bound[i] > 0)) continue;
      const double want = std::clamp(impulse[i] - v[i] * inv_w[i], -bound[i], bound[i]);
      const double d = want - impulse[i];
      impulse[i] = want;
      for (usize r = 0; r < 3; ++r) v[r] += w.m[r][i] * d;
      largest = std::max(largest, std::fabs(d * w.m[i][i]));
    }
    if (largest < 1e-12) break;
  }
  for (usize i = 0; i < 3; ++i) {
    if (ax_[i].locked) v[i] = 0;
    ax_[i].axis_rad_s = v[i];
    ax_[i].axis_rad += h * v[i];
  }
}

void Plant::substep(double h, double sense_alpha, bool report) {
  const Vec3<double> load = external_loads(false);
  Vec3<double> q_gen = load;
  const CircuitConditions base{supply_on_, false, false};
  for (usize i = 0; i < 3; ++i) {
    Axis& a = ax_[i];
    const MotorParams& m = p_.motors[i].motor;
    const double emf = m.torque_constant_nm_a * a.motor_rad_s;
    CircuitConditions cond = base;
    cond.wire_open = a.wire_open;
    cond.reversed = p_.motor_reversed[i];
    a.last = a.circuit.advance(p_.bridge, m.resistance_ohm, m.inductance_h, time_s_, h, a.pins,
                               emf, cond);
    a.sense_a += sense_alpha * (a.last.mean_sense_a - a.sense_a);
    if (report) {
      a.step_charge += a.last.mean_current_a * h;
      a.step_volt_s += a.last.mean_terminal_v * h;
      a.step_s += h;
    }
    a.belt_torque_nm = belt_torque(i);
    q_gen[i] += a.belt_torque_nm;
    motor_side(i, h, m.torque_constant_nm_a * a.last.mean_current_a, a.belt_torque_nm);
  }
  link_side(h, q_gen);
  for (Axis& a : ax_) a.encoder.update(a.motor_rad);
  time_s_ += h;
}

void Plant::step(double dt_s) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) bad(describe("Plant::step dt_s", dt_s, "must be > 0 and finite"));
  const double n = std::ceil(dt_s / p_.substep_s * (1.0 - 1e-12));
  const long count = std::max(1L, static_cast<long>(n));
  const double h = dt_s / static_cast<double>(count);
  const double alpha =
      p_.bridge.sense_filter_s > 0 ? 1.0 - std::exp(-h / p_.bridge.sense_filter_s) : 1.0;
  // The reported means cover the step's last PWM period (whole sub-steps), so that they
  // neither alias with the PWM nor include how the step began.
  const double period = 1.0 / p_.bridge.pwm_frequency_hz;
  const long window = std::min(count, std::max(1L, static_cast<long>(std::ceil(period / h - 1e-9))));
  for (Axis& a : ax_) a.step_charge = a.step_volt_s = a.step_s = 0;
  for (long k = 0; k < count; ++k) substep(h, alpha, k >= count - window);
  gripper_.step(dt_s, supply_on_);
  refresh_state();
}

void Plant::refresh_state() {
  (void)external_loads(true);  // loads, contact and endpoint motion at the final state
  const worm3dof::Model<double>& m = p_.model;
  PlantState& s = state_;
  s.time_s = time_s_;
  for (usize i = 0; i < 3; ++i) {
    const Axis& a = ax_[i];
    const MotorParams& mp = p_.motors[i].motor;
    const double nt = total_ratio(i);
    AxisState& o = s.axis[i];
    o.axis_rad = a.axis_rad;
    o.axis_rad_s = a.axis_rad_s;
    o.gearbox_axis_rad = gearbox_axis_rad(i);
    o.motor_rad = a.motor_rad;
    o.motor_rad_s = a.motor_rad_s;
    o.output_rad_s = a.motor_rad_s / p_.motors[i].ratio;
    o.current_a = a.circuit.current_a();
    const bool stepped = a.step_s > 0;
    o.mean_current_a = stepped ? a.step_charge / a.step_s : a.last.mean_current_a;
    o.terminal_v = stepped ? a.step_volt_s / a.step_s : a.last.mean_terminal_v;
    o.back_emf_v = mp.torque_constant_nm_a * a.motor_rad_s;
    o.motor_torque_nm = mp.torque_constant_nm_a * o.mean_current_a;
    o.belt_torque_nm = a.belt_torque_nm;
    o.load_torque_nm = a.load_torque_nm;
    o.reflected_inertia_kgm2 = dyn_.mass.m[i][i] / (nt * nt);
    o.worm_locked = a.motor_rad_s == 0;
    o.end_stop = a.end_stop;
    o.encoder_count = a.encoder.count();
    o.encoder = a.encoder.levels();
    o.encoder_illegal = a.encoder.illegal_transitions();
    o.sense_a = a.sense_a;
    o.sense_ma = sense_milliamps(p_.bridge, a.sense_a);
    o.belt_slips = a.slips;
  }
  const Vec3<double> ax{{ax_[0].axis_rad, ax_[1].axis_rad, ax_[2].axis_rad}};
  s.joints_rad = worm3dof::joints_from_control(m, worm3dof::control_from_axis(ax));
  s.endpoint_m = endpoint_m_;
  s.endpoint_m_s = endpoint_m_s_;
  s.contact_force_n = contact_n_;
  s.external_force_n = external_f_;
  s.endpoint_mass_kg = endpoint_mass_kg();
  s.gripper = gripper_.state();
  s.supply_on = supply_on_;
}

}  // namespace tendril::sim
