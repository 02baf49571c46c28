// The hardware the worm-arm controller drives, as a compile-time interface.
//
// The controller is a template on its HAL type, so a call into the hardware is a direct (and on
// the AVR usually inlined) call: no virtual dispatch in the control loop. One HAL per target:
// firmware/avr (timers, ISRs, EEPROM), sim/ (the simulated drive train) and the tests' fakes.
// A HAL type provides exactly these members; `NullHal` below spells them out and is what the
// compile checks instantiate.
//
//   void read_encoders(i32 (&counts)[3]);
//       Quadrature counts of the three motor-shaft Hall encoders since power-up (4 edges per
//       pulse, 11 pulses per motor turn), signed so that positive follows a positive drive.
//   void read_currents(i16 (&milliamps)[3]);
//       Motor current magnitudes (mA) from the L298N sense resistors; 0 where not fitted.
//   void write_bridges(const control::HBridgeCommand (&cmd)[3]);
//       PWM duty and direction of the three L298N channels, applied at once.
//   void outputs_off();
//       Every bridge disabled (ENABLE low) immediately; must be safe to call at any time,
//       including from a fault path, and idempotent.
//   void write_gripper_us(u16 pulse_us);
//       RC-servo pulse width (us), 0 = no pulses (servo limp).
//   bool load_params(u8* dst, usize n);
//       Reads n bytes of stored parameters; false if the storage cannot be read at all.
//   bool store_params(const u8* src, usize n);
//       Writes n bytes of parameters; false on a write failure.
//   void run_due_cycles();
//       Called between the steps of a long command (a motion's check takes over a second on
//       the Mega): where the control cycles run in the same thread as the commands, run the
//       cycles that have fallen due, so that a motion under way goes on. The controller is then
//       re-entered by step() in the middle of the command, which re-checks what it assumed
//       afterwards (queue_motion). Where cycles run on their own (the PC, the tests), nothing.
//
// Time is not read from the HAL: the caller passes the time into every controller call.
#pragma once

#include "tendril/control/hbridge.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace controller {

// A HAL that does nothing: the interface in code, for compile checks and dry runs.
struct NullHal {
  void read_encoders(i32 (&counts)[3]) { counts[0] = counts[1] = counts[2] = 0; }
  void read_currents(i16 (&milliamps)[3]) { milliamps[0] = milliamps[1] = milliamps[2] = 0; }
  void write_bridges(const control::HBridgeCommand (&)[3]) {}
  void outputs_off() {}
  void write_gripper_us(u16) {}
  bool load_params(u8*, usize) { return false; }
  bool store_params(const u8*, usize) { return true; }
  void run_due_cycles() {}
};

}  // namespace controller
}  // namespace tendril
