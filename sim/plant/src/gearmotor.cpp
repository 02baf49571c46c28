// Worm-mesh friction and the fit of the motor's parameters to the paper's figures
// (docs/simulation.md, "The gearmotor").
#include "tendril/sim/gearmotor.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace tendril::sim {
namespace {

double friction_angle(const WormMesh& w, bool at_rest) {
  return std::atan(at_rest ? w.static_friction : w.friction);
}

[[noreturn]] void bad_spec(const char* field, double value, const char* why) {
  std::ostringstream s;
  s << "gearmotor spec: " << field << " = " << value << ": " << why;
  throw std::invalid_argument(s.str());
}

}  // namespace

double forward_efficiency(const WormMesh& w, bool at_rest) {
  return std::tan(w.lead_angle_rad) / std::tan(w.lead_angle_rad + friction_angle(w, at_rest));
}

double back_efficiency(const WormMesh& w, bool at_rest) {
  return std::tan(w.lead_angle_rad - friction_angle(w, at_rest)) / std::tan(w.lead_angle_rad);
}

bool self_locking(const WormMesh& w) { return w.lead_angle_rad < friction_angle(w, false); }

MeshEfficiencies efficiencies(const WormMesh& w) {
  return MeshEfficiencies{forward_efficiency(w, false), back_efficiency(w, false),
                          forward_efficiency(w, true), back_efficiency(w, true)};
}

double mesh_torque_nm(const MeshEfficiencies& e, double ratio, double load_out_nm, int dir,
                      bool at_rest) {
  if (static_cast<double>(dir) * load_out_nm > 0) {
    return load_out_nm / (ratio * (at_rest ? e.forward_static : e.forward));
  }
  return load_out_nm * (at_rest ? e.back_static : e.back) / ratio;
}

double mesh_torque_nm(const WormMesh& w, double ratio, double load_out_nm, int dir,
                      bool at_rest) {
  return mesh_torque_nm(efficiencies(w), ratio, load_out_nm, dir, at_rest);
}

GearmotorSpec paper_gearmotor_spec() {
  GearmotorSpec s{};
  s.supply_v = 24.0;
  s.no_load_output_rpm = 28.0;
  s.ratio = 280.0;
  s.operating_output_torque_nm = 5.0;
  s.operating_speed_fraction = 0.75;
  s.no_load_current_a = 0.10;
  s.coulomb_share = 0.5;
  s.static_to_coulomb = 1.3;
  s.inductance_h = 2.0e-3;
  s.rotor_inertia_kgm2 = 1.5e-6;
  s.worm = WormMesh{5.0 * std::numbers::pi / 180.0, 0.10, 0.13};
  return s;
}

Gearmotor fit_gearmotor(const GearmotorSpec& s) {
  if (!(s.supply_v > 0)) bad_spec("supply_v", s.supply_v, "must be > 0");
  if (!(s.no_load_output_rpm > 0)) bad_spec("no_load_output_rpm", s.no_load_output_rpm, "must be > 0");
  if (!(s.ratio > 0)) bad_spec("ratio", s.ratio, "must be > 0");
  if (!(s.operating_output_torque_nm > 0))
    bad_spec("operating_output_torque_nm", s.operating_output_torque_nm, "must be > 0");
  if (!(s.operating_speed_fraction > 0 && s.operating_speed_fraction < 1))
    bad_spec("operating_speed_fraction", s.operating_speed_fraction, "must be in (0, 1)");
  if (!(s.no_load_current_a > 0)) bad_spec("no_load_current_a", s.no_load_current_a, "must be > 0");
  if (!(s.coulomb_share >= 0 && s.coulomb_share <= 1))
    bad_spec("coulomb_share", s.coulomb_share, "must be in [0, 1]");
  if (!(s.static_to_coulomb >= 1)) bad_spec("static_to_coulomb", s.static_to_coulomb, "must be >= 1");
  if (!(s.inductance_h > 0)) bad_spec("inductance_h", s.inductance_h, "must be > 0");
  if (!(s.rotor_inertia_kgm2 > 0)) bad_spec("rotor_inertia_kgm2", s.rotor_inertia_kgm2, "must be > 0");
  if (!(s.worm.lead_angle_rad > 0 && s.worm.lead_angle_rad < std::numbers::pi / 4))
    bad_spec("worm.lead_angle_rad", s.worm.lead_angle_rad, "must be in (0, pi/4)");
  if (!(s.worm.friction >= 0 && s.worm.static_friction >= s.worm.friction))
    bad_spec("worm.static_friction", s.worm.static_friction, "must be >= worm.friction >= 0");

  // Motor-shaft quantities: no-load speed w0, the torque the gearbox needs at the operating
  // point, and the friction there (the no-load friction K I0 split into Coulomb and viscous).
  const double v = s.supply_v, i0 = s.no_load_current_a, f = s.operating_speed_fraction;
  const double c = s.coulomb_share;
  const double w0 = s.no_load_output_rpm * 2.0 * std::numbers::pi / 60.0 * s.ratio;
  const double t_op = s.operating_output_torque_nm / (s.ratio * forward_efficiency(s.worm, false));
  const double kf = c + (1.0 - c) * f;  // friction at f w0, in units of K I0
  // No load:  K w0 + R I0 = V.   Operating point:  K f w0 + R I_op = V,  K I_op = t_op + K I0 kf.
  // Eliminating R and I_op:  a K^2 + b K + c0 = 0.
  const double a = w0 * i0 * c * (f - 1.0);
  const double b = -(w0 * t_op + v * i0 * (1.0 - kf));
  const double c0 = v * t_op;
  double k = 0;
  if (a == 0) {
    k = -c0 / b;
  } else {
    const double disc = b * b - 4.0 * a * c0;
    if (!(disc >= 0)) bad_spec("operating_output_torque_nm", s.operating_output_torque_nm, "no real fit");
    k = (-b - std::sqrt(disc)) / (2.0 * a);
  }
  const double r = (v - k * w0) / i0;
  if (!(k > 0) || !(r > 0))
    bad_spec("no_load_current_a", i0, "leaves no positive resistance and motor constant");

  Gearmotor g{};
  g.motor.resistance_ohm = r;
  g.motor.inductance_h = s.inductance_h;
  g.motor.torque_constant_nm_a = k;
  g.motor.rotor_inertia_kgm2 = s.rotor_inertia_kgm2;
  g.motor.coulomb_nm = c * k * i0;
  g.motor.viscous_nm_s_rad = (1.0 - c) * k * i0 / w0;
  g.motor.static_nm = s.static_to_coulomb * g.motor.coulomb_nm;
  g.ratio = s.ratio;
  g.worm = s.worm;
  return g;
}

SteadyState steady_state(const Gearmotor& g, double terminal_v, double load_out_nm) {
  const MotorParams& m = g.motor;
  const double k = m.torque_constant_nm_a, r = m.resistance_ohm;
  const double mesh = mesh_torque_nm(g.worm, g.ratio, load_out_nm, +1, false);
  // v = R i + K w with K i = Tc + b w + mesh.
  const double w = (terminal_v - r * (m.coulomb_nm + mesh) / k) / (k + r * m.viscous_nm_s_rad / k);
  if (!(w > 0)) {
    const double i_stall = terminal_v / r;
    return SteadyState{0.0, i_stall, k * i_stall};
  }
  const double i = (m.coulomb_nm + m.viscous_nm_s_rad * w + mesh) / k;
  return SteadyState{w / g.ratio, i, k * i};
}

}  // namespace tendril::sim
