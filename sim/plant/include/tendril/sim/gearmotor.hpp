// The worm arm's gearmotor: a brushed DC motor behind a self-locking worm gearbox.
//
// The paper gives four figures for the motor (section 2.5): 24 V, 28 rpm unloaded at the
// gearbox output, an operating torque of 5 N m at the output, up to 1 A; and a 280:1 worm
// reduction that is not back-drivable. fit_gearmotor() turns those figures, plus the
// assumptions the paper is silent on (GearmotorSpec), into the parameters of the model
//
//   L di/dt = v - R i - K w                                   (armature)
//   J dw/dt = K i - b w - Tc sgn(w) - mesh(T_load, sgn w)     (motor shaft)
//
// with w the motor-shaft speed (rad/s) and T_load the torque the belt puts on the gearbox's
// output shaft. docs/simulation.md derives every number.
//
// The worm mesh is modelled by its friction, not by a flag: with lead angle l and friction
// angle phi = atan(mu), the worm drives the wheel with efficiency tan(l) / tan(l + phi), and
// the wheel would drive the worm with tan(l - phi) / tan(l). When l < phi that second
// efficiency is negative: the friction a load torque creates is larger than the torque
// itself, so no load can turn the motor, and a motor lowering a load must still drive it.
#pragma once

namespace tendril::sim {

// Geometry and friction of the worm mesh (the whole gearbox lumped into one worm stage).
struct WormMesh {
  double lead_angle_rad;   // lambda
  double friction;         // kinetic friction coefficient mu in the mesh
  double static_friction;  // breakaway coefficient, >= friction
};

// Efficiency with which the worm (motor) drives the wheel (output): tan(l) / tan(l + phi).
// `at_rest` uses the static coefficient.
double forward_efficiency(const WormMesh& w, bool at_rest);

// Efficiency with which the wheel would drive the worm: tan(l - phi) / tan(l); negative for a
// self-locking mesh (l < phi).
double back_efficiency(const WormMesh& w, bool at_rest);

// Whether no load torque can turn the motor, even once it moves (kinetic friction): l < phi.
bool self_locking(const WormMesh& w);

// Torque (N m at the motor shaft) the mesh takes from the motor while the motor turns in
// direction `dir` (+1 or -1), with `load_out_nm` the load on the output shaft (N m, positive
// when it opposes positive motion) and `ratio` motor turns per output turn:
//   dir * load > 0 (the motor lifts the load):   load / (ratio * eta_forward)
//   dir * load < 0 (the load would drive):       load * eta_back / ratio
// For a self-locking mesh both have the sign of dir: the mesh always resists the motion.
double mesh_torque_nm(const WormMesh& w, double ratio, double load_out_nm, int dir, bool at_rest);

// The four efficiencies of a mesh, computed once for the simulation's inner loop.
struct MeshEfficiencies {
  double forward;
  double back;
  double forward_static;
  double back_static;
};
MeshEfficiencies efficiencies(const WormMesh& w);

// mesh_torque_nm() with the efficiencies precomputed.
double mesh_torque_nm(const MeshEfficiencies& e, double ratio, double load_out_nm, int dir,
                      bool at_rest);

// The brushed DC motor, all at the motor shaft (SI).
struct MotorParams {
  double resistance_ohm;        // armature resistance R
  double inductance_h;          // armature inductance L
  double torque_constant_nm_a;  // K: torque per ampere, equal to the back-EMF constant (V s/rad)
  double rotor_inertia_kgm2;    // rotor and worm J
  double viscous_nm_s_rad;      // b: bearing and brush drag proportional to speed
  double coulomb_nm;            // Tc: brush and bearing friction while turning
  double static_nm;             // breakaway friction at rest, >= coulomb_nm
};

struct Gearmotor {
  MotorParams motor;
  double ratio;  // motor turns per output turn (280)
  WormMesh worm;
};

// What the fit starts from: the paper's figures and this project's assumptions.
struct GearmotorSpec {
  // From the paper (section 2.5).
  double supply_v;                  // 24 V
  double no_load_output_rpm;        // 28 rpm at the gearbox output
  double ratio;                     // 280
  double operating_output_torque_nm;  // 5 N m at the gearbox output
  // Assumptions (docs/simulation.md gives the reasons).
  double operating_speed_fraction;  // output speed at the operating torque / no-load speed
  double no_load_current_a;         // current drawn unloaded at the supply voltage
  double coulomb_share;             // part of the no-load friction that is Coulomb (0..1)
  double static_to_coulomb;         // motor breakaway friction / running Coulomb friction
  double inductance_h;              // armature inductance
  double rotor_inertia_kgm2;        // rotor and worm
  WormMesh worm;
};

// The worm arm's motors: the paper's figures with the assumptions of docs/simulation.md.
GearmotorSpec paper_gearmotor_spec();

// Fits R, K, b, Tc (and copies the rest) so that the motor turns at the no-load speed with
// the no-load current at the supply voltage, and at operating_speed_fraction of it while
// delivering the operating torque through the gearbox's forward efficiency. Throws
// std::invalid_argument naming the field when the spec has no physical solution.
Gearmotor fit_gearmotor(const GearmotorSpec& spec);

// Steady motion of the gearmotor turning forward at terminal voltage `terminal_v` (V) against
// `load_out_nm` at the output (positive opposes the motion).
struct SteadyState {
  double output_speed_rad_s;  // gearbox output shaft
  double current_a;
  double motor_torque_nm;     // K i at the motor shaft
};
SteadyState steady_state(const Gearmotor& g, double terminal_v, double load_out_nm);

}  // namespace tendril::sim
