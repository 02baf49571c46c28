// One channel of an L298N dual H-bridge and the motor armature it drives.
//
// The channel is driven as on the worm arm: ENABLE carries the PWM, IN1/IN2 the direction.
// Within each PWM period the bridge is in one of these states:
//
//   ENABLE high, IN1 != IN2   drive: source and sink transistors connect the motor to the
//                             supply; their saturation drops (V0 + r |i|, from the datasheet)
//                             and the sense resistor lie in series
//   ENABLE high, IN1 == IN2   brake: both sink (IN = L) or both source (IN = H) transistors
//                             on; the current circulates through one transistor and one
//                             flyback diode
//   ENABLE low                off: every transistor off; a flowing current returns to the
//                             supply through two flyback diodes (fast decay, -(Vs + 2 Vd)),
//                             reaches zero and stops: the terminals then float at the back-EMF
//
// ArmatureCircuit integrates L di/dt = v_bridge(i) - R i - E exactly over each piece of time
// in which the bridge state is constant (the back-EMF E held over a sub-step), splitting
// pieces where the current reaches zero and the diodes block. That resolves every PWM edge,
// so the 490 Hz Arduino PWM, whose period (2 ms) is longer than the armature's L/R (0.45 ms),
// is as faithful as 20 kHz. PwmModel::Averaged replaces each PWM period by its mean voltage
// (the ideal model the controller's hbridge.hpp assumes), for comparison.
//
// The sense pin carries the current of the sink transistors: the drive current and the
// low-side brake current, not the diode current. It reaches the ADC through an RC filter.
#pragma once

#include "tendril/control/hbridge.hpp"
#include "tendril/port/types.hpp"

namespace tendril::sim {

enum class PwmModel : u8 {
  Switching = 0,  // every PWM edge resolved (default)
  Averaged = 1,   // each period replaced by its mean voltage, current in both directions
};

struct L298nParams {
  double supply_v;               // motor supply Vs (V)
  double source_drop_v;          // high-side V_CEsat extrapolated to 0 A (V)
  double source_resistance_ohm;  // high-side V_CEsat slope (V/A)
  double sink_drop_v;            // low-side V_CEsat extrapolated to 0 A (V)
  double sink_resistance_ohm;    // low-side V_CEsat slope (V/A)
  double diode_drop_v;           // external flyback diodes (V)
  double sense_resistor_ohm;     // between SENSE and ground; 0 = pin grounded, no sensing
  double pwm_frequency_hz;       // ENABLE PWM frequency (Hz)
  u16 pwm_top;                   // duty for 100 % (counts)
  PwmModel pwm_model;
  double sense_filter_s;         // RC time constant between the sense pin and the ADC (s)
  u8 adc_bits;                   // ADC resolution (bits)
  double adc_reference_v;        // ADC full scale (V)
};

// The worm arm's L298N at the datasheet's typical saturation voltages, 1N4007-class diodes,
// a 0.5 ohm sense resistor, 20 kHz fast PWM (top 799) and the Mega's 10-bit, 5 V ADC.
L298nParams l298n_params();

// The same at the Arduino core's default 490 Hz phase-correct PWM (top 255), as in the paper.
L298nParams l298n_params_490hz();

// Total drop of the source and sink transistors and the sense resistor at `current_a` (V).
double drive_drop_v(const L298nParams& p, double current_a);

// The raw pin form of a channel: ENABLE's duty fraction (0..1) and the two input levels.
struct BridgePins {
  double enable_duty;  // fraction of each PWM period ENABLE is high, 0..1
  bool in1;
  bool in2;
};

// The pins a command sets: forward IN1 = H, IN2 = L; reverse the opposite; brake IN1 = IN2 = L;
// the duty as a fraction of `pwm_top` (above top counts as 100 %).
BridgePins pins_from_command(const control::HBridgeCommand& c, u16 pwm_top);

// What happened in the circuit over one sub-step.
struct CircuitStep {
  double mean_current_a;  // + drives the motor forward
  double mean_terminal_v;  // across the motor, + forward; the back-EMF where no current flows
  double mean_sense_a;    // through the sense resistor
  double end_current_a;
};

// Conditions of the channel that are not pin levels.
struct CircuitConditions {
  bool supply_on;   // false: the bridge sources nothing (every state is "off"); the rail's
                    // capacitors keep it charged, so the diodes still return a current
  bool wire_open;   // a motor lead disconnected: no current at all
  bool reversed;    // the motor's leads swapped: IN1 high turns it backwards
};

class ArmatureCircuit {
 public:
  // Advances from t0_s by h_s with the pins held and back-EMF `emf_v` (V, + opposes forward
  // current). t0_s places the sub-step within the PWM periods (which start at t = 0).
  CircuitStep advance(const L298nParams& p, double resistance_ohm, double inductance_h,
                      double t0_s, double h_s, const BridgePins& pins, double emf_v,
                      const CircuitConditions& cond);

  double current_a() const { return current_a_; }
  void reset() { current_a_ = 0; }

 private:
  double current_a_ = 0;
};

// ADC reading of the filtered sense voltage, as the firmware would convert it (mA, >= 0).
i16 sense_milliamps(const L298nParams& p, double filtered_sense_a);

}  // namespace tendril::sim
