// The simulated worm-drive arm: three L298N channels, three worm gearmotors with Hall
// encoders, three timing belts, the links with their masses, payload, external force,
// obstacles and the RC-servo gripper.
//
// Each drive axis is two bodies joined by the belt:
//
//   bridge --i--> motor shaft (J, friction) --worm 280:1--> gearbox shaft --belt 24:40-->
//        joint pulley + links (M(A), gravity, endpoint forces, bearings, end stops)
//
// The motor side turns the belt only through the worm mesh, whose friction grows with the
// torque it carries (gearmotor.hpp): with the paper's self-locking worm, nothing on the link
// side can turn the motor. The link side is the arm's rigid-body dynamics in drive-axis
// coordinates (arm_dynamics.hpp). The encoders sit on the motor shafts, so they measure the
// gearbox side of the belt: belt stretch and backlash are invisible to them, as on the arm.
//
// step(dt) advances in equal sub-steps of at most params.substep_s (25 us: 1/18 of the
// armature's L/R); inside each, the armature current is integrated exactly between PWM edges
// (l298n.hpp), then the two bodies of each axis by semi-implicit Euler, with exact
// stick-slip for the worm mesh and the joint friction. Nothing is random and nothing is read
// from a clock, so identical inputs give bit-identical states.
//
// Axis indices are 0, 1, 2 for drive axes 1, 2, 3. Every argument is checked; a bad one
// throws std::invalid_argument naming it.
#pragma once

#include <array>
#include <vector>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/control/hbridge.hpp"
#include "tendril/sim/gripper.hpp"
#include "tendril/sim/hall_encoder.hpp"
#include "tendril/sim/l298n.hpp"
#include "tendril/sim/obstacle.hpp"
#include "tendril/sim/plant_params.hpp"

namespace tendril::sim {

struct AxisState {
  double axis_rad;           // joint pulley (drive axis A), zero in the calibration posture
  double axis_rad_s;
  double gearbox_axis_rad;   // gearbox shaft over the belt ratio: what the encoder measures
  double motor_rad;          // motor shaft, zero at power-up
  double motor_rad_s;
  double output_rad_s;       // gearbox output shaft
  // Means are over the last PWM period of the last step() (the whole sub-steps covering it,
  // or the step if shorter): a 25 us sub-step is half a 20 kHz period, so its own mean shows
  // only the on- or the off-time (with fast decay, -(Vs + 1.8 V) across a motor turning
  // forward, then the back-EMF once the current has died).
  double current_a;          // armature current at the end of the step (+ drives forward):
                             // one instant of the ripple, 0 in a discontinuous off-time
  double mean_current_a;     // over the last PWM period
  double terminal_v;         // mean across the motor over the last PWM period (V)
  double back_emf_v;
  double motor_torque_nm;    // K i at the motor shaft, mean over the last PWM period
  double belt_torque_nm;     // the belt's pull on the joint pulley
  double load_torque_nm;     // everything else on the axis: gravity, endpoint forces, stops
  double reflected_inertia_kgm2;  // the links' inertia M_ii seen at the motor shaft
  bool worm_locked;          // the motor shaft held by static friction
  bool end_stop;             // a hard stop is pushing on this axis's joint
  i32 encoder_count;         // decoded quadrature count since power-up (4 per pulse)
  EncoderLevels encoder;     // channel levels at the pins
  u32 encoder_illegal;       // transitions where both channels changed
  double sense_a;            // filtered sense-resistor current
  i16 sense_ma;              // as the ADC reads it
  u32 belt_slips;            // teeth jumped since power-up
};

struct PlantState {
  double time_s;
  std::array<AxisState, 3> axis;
  worm3dof::Joints<double> joints_rad;  // theta1..theta4
  Vec3<double> endpoint_m;
  Vec3<double> endpoint_m_s;
  Vec3<double> contact_force_n;         // sum over obstacles, on the endpoint
  Vec3<double> external_force_n;
  double endpoint_mass_kg;              // gripper + payload + held object
  GripperState gripper;
  bool supply_on;
};

class Plant {
 public:
  explicit Plant(const PlantParams& p = paper_plant_params());

  // Power-up with the arm at rest at joint angles theta1..theta3 (rad): belts stretched under
  // the arm's weight, currents zero, encoder counts zero, faults cleared, time zero.
  // Obstacles, payload, external force and objects are kept.
  void power_up(const Vec3<double>& theta_rad);
  void power_up();  // at the calibration posture (canonical_deg [0, 90, -90])

  // --- Inputs ---
  void set_bridge(usize axis, const control::HBridgeCommand& c);
  void set_bridges(const control::HBridgeCommand (&c)[3]);
  void set_bridge_pins(usize axis, const BridgePins& pins);  // ENABLE duty 0..1, IN1, IN2
  void disable_bridges();                                     // ENABLE low on every channel
  void set_gripper_us(u16 pulse_us);

  // --- Environment ---
  void set_payload_kg(double kg);                       // carried at the endpoint
  void set_external_force_n(const Vec3<double>& f_n);   // on the endpoint, base frame
  usize add_obstacle(const Obstacle& o);
  void clear_obstacles();
  bool place_object(double width_m, double mass_kg);    // between the gripper's jaws
  void remove_object();

  // --- Faults ---
  void set_supply_on(bool on);                          // the 24 V supply
  void set_motor_open(usize axis, bool open);           // a motor lead disconnected
  void set_encoder_fault(usize axis, Channel ch, ChannelFault f);
  void set_jam_nm(usize axis, double extra_friction_nm);  // extra Coulomb friction at the joint
  void set_locked(usize axis, bool locked);             // the joint seized
  void set_backlash_deg(usize axis, double deg);
  void slip_belt(usize axis, int teeth);                // the belt jumps teeth (+ advances the joint)
  void set_belt_slip_torque_nm(usize axis, double nm);  // ratchets above this belt torque

  // --- Time ---
  void step(double dt_s);

  // --- Inspection ---
  const PlantState& state() const { return state_; }
  double time_s() const { return time_s_; }
  i32 encoder_count(usize axis) const;
  EncoderLevels encoder_levels(usize axis) const;
  const PlantParams& params() const { return p_; }
  double max_substep_s() const { return p_.substep_s; }

 private:
  struct Axis {
    double motor_rad = 0, motor_rad_s = 0;  // motor shaft, zero at power-up
    double axis_rad = 0, axis_rad_s = 0;    // joint pulley
    double gearbox_zero_rad = 0;  // gearbox shaft over the belt ratio at power-up (axis frame)
    double slip_rad = 0;          // teeth the belt has jumped, as a joint angle
    int skipping = 0;             // +1/-1 while the belt rides over a tooth, else 0
    double skip_start_rad = 0;    // belt deflection when the skip began
    ArmatureCircuit circuit;
    HallEncoder encoder;
    BridgePins pins{0.0, false, false};
    double sense_a = 0;
    bool wire_open = false, locked = false;
    double jam_nm = 0;
    double backlash_rad = 0, slip_torque_nm = 0;
    u32 slips = 0;
    CircuitStep last{};
    double step_charge = 0, step_volt_s = 0, step_s = 0;  // over the step's last PWM period
    double belt_torque_nm = 0, load_torque_nm = 0;
    bool end_stop = false;
  };

  void check_axis(usize axis, const char* what) const;
  double total_ratio(usize i) const;  // motor turns per joint turn
  double gearbox_axis_rad(usize i) const;
  double belt_torque(usize i);
  Vec3<double> external_loads(bool endpoint);
  void substep(double h, double sense_alpha, bool report);  // report: adds to the means
  void motor_side(usize i, double h, double motor_torque_nm, double belt_torque_nm);
  void link_side(double h, const Vec3<double>& q_gen);
  void refresh_state();
  double endpoint_mass_kg() const;

  PlantParams p_;
  std::array<MeshEfficiencies, 3> mesh_{};  // of p_.motors[i].worm
  std::array<Axis, 3> ax_{};
  ServoGripper gripper_;
  std::vector<Obstacle> obstacles_;
  double payload_kg_ = 0;
  Vec3<double> external_f_{};
  bool supply_on_ = true;
  double time_s_ = 0;
  MassMoments moments_{};   // of p_.masses with moments_kg_ at the endpoint
  double moments_kg_ = -1;  // none computed yet
  AxisDynamics dyn_{};
  Vec3<double> endpoint_m_{}, endpoint_m_s_{}, contact_n_{};
  PlantState state_{};
};

}  // namespace tendril::sim
