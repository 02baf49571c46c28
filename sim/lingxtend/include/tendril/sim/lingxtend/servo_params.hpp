// The parameters of one simulated LingXtend servo axis: the drive's motor and loops, the
// transmission (timing belt or 50:1 harmonic gear) and the load it moves.
//
// The paper gives 48 V, 1.5 m/s, a 3 kg payload and the repeatabilities (Table III); the bus
// contract (core/.../canopen/lingxtend_bus.hpp) gives the encoder, the pulley, the gear ratio and
// the rated force, torque and current. Everything else is an assumption, chosen and justified in
// docs/simulation.md ("The LingXtend servo drives"). Units are SI: "load units" are metres for a
// slider (axes 0, 1) and radians for a joint (axes 2..5), at the carriage or the joint output.
#pragma once

#include <cstdint>
#include <string>

namespace tendril::sim::lingxtend {

// The drive's motor: a permanent-magnet synchronous motor under field-oriented control, seen
// as its torque-producing (q-axis) current.
struct MotorParams {
  double torque_constant_nm_a;  // Kt, N m per A (rms)
  double back_emf_v_s_rad;      // line-to-line peak back-EMF per rad/s (0.8165 Kt for a PMSM)
  double resistance_ohm;        // line-to-line resistance seen by the q current
  double rotor_inertia_kgm2;    // rotor, encoder and pulley or wave generator
  double coulomb_nm;            // bearing and seal friction while turning
  double viscous_nm_s_rad;      // drag proportional to speed
  double peak_current_a;        // the drive's current limit (torque limit = Kt * peak)
  double overcurrent_trip_a;    // measured current above this trips the drive (0x2310)
  double current_noise_a;       // rms noise of the current sensing, seen as torque noise
  double brake_holding_nm;      // holding brake on the motor shaft
};

// The transmission between the motor shaft and the load.
struct TransmissionParams {
  double load_per_motor_rad;  // m or rad of load motion per motor radian
  double stiffness;           // N/m (belt) or N m/rad (gear), at the load
  double damping_ratio;       // of the transmission's own mode, against the load inertia
  double backlash;            // total play at the load (m or rad)
  double efficiency;          // not modelled as loss: friction below carries it
};

// The load as the transmission sees it: constant inertia, friction, gravity.
struct LoadParams {
  double inertia;           // kg (slider) or kg m^2 (joint), constant over the workspace
  double coulomb;           // N or N m, sliding friction of the rail or the gear
  double static_friction;   // breakaway, >= coulomb
  double viscous;           // N s/m or N m s/rad
  double friction_scatter;  // relative rms of the Coulomb/breakaway level, drawn anew at
                            // each breakaway (lubricant film, belt tooth engagement)
  double gravity_at_level;  // N m pulling the load down at q = 0, times cos(q) (theta3), or 0
};

// The drive's cascaded loops and its limits, all in load units.
struct LoopParams {
  double servo_rate_hz;              // position and velocity loops run at this rate
  double current_loop_hz;            // bandwidth of the current loop (first-order)
  double velocity_loop_hz;           // crossover of the velocity loop (PI)
  double velocity_integral_hz;       // corner of the velocity loop's integral action
  double position_loop_hz;           // bandwidth of the position loop (P): Kp = 2 pi f
  double velocity_filter_hz;         // low-pass on the encoder-differenced velocity
  double max_speed;                  // m/s or rad/s: the drive clamps its velocity command
  double quick_stop_decel;           // m/s^2 or rad/s^2: the quick-stop ramp (0x6085)
  double following_error_window;     // m or rad (0x6065)
  double following_error_timeout_s;  // (0x6066)
  double min_position;               // software position limits (0x607D)
  double max_position;
  double standstill_speed;  // below this the ramp counts as stopped (brake engages)
};

struct ServoParams {
  std::string name;           // "slider1", ..., "theta4", for messages
  bool linear;                // slider (m) or joint (rad)
  double supply_v;            // DC bus
  double pwm_voltage_factor;  // line-to-line fundamental the inverter reaches / bus voltage
  double counts_per_unit;     // encoder counts per m or rad (lingxtend_bus.hpp)
  MotorParams motor;
  TransmissionParams transmission;
  LoadParams load;
  LoopParams loops;
  double rated_effort;      // N or N m behind the per-mille torque objects
  double rated_current_a;   // A behind the per-mille current object
  double initial_position;  // load position at power-up (m or rad)
  std::uint64_t seed;       // friction scatter and current noise draws
};

// The six axes of the paper's arm (axis 0 slider 1, 1 slider 2, 2..5 theta1..theta4) with the
// assumptions of docs/simulation.md. Throws std::out_of_range for axis > 5.
ServoParams paper_servo_params(int axis);

// Motor-side inertia the velocity loop is tuned for: rotor plus the reflected load (kg m^2).
double reflected_inertia_kgm2(const ServoParams& p);

}  // namespace tendril::sim::lingxtend
