// One LingXtend servo axis as physics: the drive's cascaded loops, its PMSM and current loop on
// a 48 V bus, the transmission (belt or harmonic gear, with stiffness and play), the load with
// its friction and gravity, the holding brake and the 17-bit motor encoder.
//
//   setpoint (SYNC) ─► interpolator ─► position P ─► velocity PI ─► current limit / voltage
//     CSP: p + v_ff     CSV: v          Kp = 2 pi f_p   Kv = J 2 pi f_v    limit ─► current loop
//     CST: effort ──────────────────────────────────────────────────────►  (first order)
//                                                                              │ Kt
//   encoder counts ◄── floor(theta_m 131072 / 2 pi) ◄── motor J_m ◄── k, c, play ──► load M
//                                                                     (belt/gear)   friction,
//                                                                                   gravity
// The loops run at servo_rate_hz on the quantised encoder, as a drive's firmware does; the
// physics integrates in fixed substeps of k_substep_us (semi-implicit Euler, a stick-slip
// friction law on the load and the brake). Nothing reads a clock: run_us() advances the axis.
// Position noise and repeatability come from their causes: encoder quantisation, current-sense
// noise (torque ripple), the play, and a breakaway friction level drawn anew at each breakaway
// from a seeded generator, which the transmission's stiffness turns into a scattered stop.
#pragma once

#include <cstdint>
#include <random>

#include "tendril/sim/lingxtend/servo_params.hpp"

namespace tendril::sim::lingxtend {

// Physics substep (us): 40 kHz, 250 steps per period of the stiffest mode (theta4, 160 Hz).
inline constexpr std::uint64_t k_substep_us = 25;

// How the axis follows its setpoint: CiA 402 modes 8, 9, 10.
enum class DriveMode : std::int8_t { Position = 8, Velocity = 9, Torque = 10 };

// What the power stage is doing.
enum class Phase : std::uint8_t {
  Off,       // power stage off, brake engaged
  Running,   // loops follow the setpoint
  Stopping,  // decelerating on the quick-stop ramp (quick stop or fault reaction)
  Halted,    // stopped after a ramp: brake engaged, power stage off
};

// Drive-detected fault codes (CiA 301/402 EMCY codes).
inline constexpr std::uint16_t k_fault_following_error = 0x8611;
inline constexpr std::uint16_t k_fault_overcurrent = 0x2310;
inline constexpr std::uint16_t k_fault_position_limit = 0xFF01;  // manufacturer range

// One cycle's targets, load units (m, m/s, N at a slider; rad, rad/s, N m at a joint).
struct Setpoint {
  double position = 0;
  double velocity = 0;  // CSV target; velocity feed-forward in CSP
  double effort = 0;    // CST target (and torque feed-forward in CSP/CSV)
};

// Everything the axis knows, true and measured.
struct AxisState {
  std::uint64_t time_us = 0;
  Phase phase = Phase::Off;
  DriveMode mode = DriveMode::Position;
  // The truth.
  double motor_angle_rad = 0, motor_speed_rad_s = 0;
  double load_position = 0, load_velocity = 0;  // carriage or joint output
  double transmission_effort = 0;               // N or N m the belt/gear puts on the load
  double current_a = 0;                         // actual q current
  double supply_current_a = 0;                  // drawn from the 48 V bus (power balance)
  // What the drive measures and reports.
  std::int32_t position_counts = 0;
  double measured_position = 0;  // counts / counts_per_unit
  double measured_velocity = 0;  // filtered encoder difference
  double measured_current_a = 0;
  double reference_position = 0;  // the interpolated position reference
  double following_error = 0;     // reference - measured (CSP), 0 otherwise
  bool brake_engaged = true;
  bool internal_limit = false;  // a target was clamped to the software limits or max speed
  std::uint16_t fault = 0;      // first fault since clear_fault(), 0 when none
};

class ServoAxis {
 public:
  // The axis at rest at p.initial_position, power stage off, brake engaged.
  explicit ServoAxis(ServoParams p);

  // Power stage on: the brake releases and the loops take the present position as reference.
  // Off: current to zero at once, brake engaged. Ignored while a fault is latched (on).
  void enable(bool on);
  // Starts the quick-stop ramp from the present velocity; at standstill the brake engages and
  // the power stage turns off (phase Halted). Does nothing unless Running.
  void quick_stop();
  // Mode of operation for the following cycles.
  void set_mode(DriveMode m);
  // This cycle's targets, applied now (at SYNC). In CSP the reference moves linearly from where
  // it is to s.position over interpolation_s (0: at once), the drive's interpolation of cyclic
  // targets; s.velocity is the feed-forward.
  void set_setpoint(const Setpoint& s, double interpolation_s);
  // Latches a fault as the drive itself would (an injected error flag, say): the fault reaction
  // ramps the axis down and halts it. The first fault code is kept.
  void raise_fault(std::uint16_t code);
  // Clears a latched fault (fault reset); the axis stays off until enabled.
  void clear_fault();
  // An external force (N) or torque (N m) on the load, positive along +position.
  void set_external_effort(double e) { external_ = e; }

  // Advances the axis by `us` microseconds (whole substeps; the remainder carries over).
  void run_us(std::uint64_t us);

  const AxisState& state() const { return s_; }
  const ServoParams& params() const { return p_; }
  // Position loop gain (1/s) and velocity loop gain (N m per motor rad/s) the loops use.
  double position_gain() const { return kp_; }
  double velocity_gain() const { return kv_; }

 private:
  void servo_tick();
  void substep(double h);
  double limit_current(double i_cmd) const;
  void measure();
  // One body's velocity after a substep under `net` (N or N m, friction excluded) with
  // breakaway `stat`, sliding `kinetic` and `viscous` friction: sticks when the motion would
  // reverse and the force is below breakaway.
  double friction_step(double v, double net, double mass, double stat, double kinetic,
                       double viscous, double h, bool& stuck, bool is_load);
  void draw_coulomb();
  void draw_static();

  ServoParams p_;
  AxisState s_;
  double kp_ = 0, kv_ = 0, ki_ = 0;
  double servo_dt_ = 0, damping_ = 0;
  std::uint64_t substeps_per_tick_ = 1, substep_count_ = 0, leftover_us_ = 0;
  // Reference generation.
  Setpoint target_;
  double interp_from_ = 0, interp_to_ = 0, interp_s_ = 0, interp_t_ = 0;
  double ramp_velocity_ = 0, ramp_position_ = 0, standstill_s_ = 0, overrun_s_ = 0;
  // Loop state.
  double integral_ = 0;          // velocity loop integral (motor rad)
  double current_cmd_a_ = 0;     // to the current loop
  double noise_a_ = 0;           // current-sense noise this tick
  double following_s_ = 0;       // time the following error has exceeded its window
  double filtered_w_ = 0;        // filtered encoder speed (motor rad/s)
  bool target_limited_ = false;  // the last CSP target was clamped to the software limits
  std::int32_t last_counts_ = 0;
  // Friction.
  bool load_stuck_ = true, motor_stuck_ = true;
  double coulomb_now_ = 0, static_now_ = 0;
  double external_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace tendril::sim::lingxtend
