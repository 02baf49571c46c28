// The CiA 402 drive state machine as the master sees it: the statusword decoded to a state,
// the controlword commands that move a drive between states, and the modes of operation.
//
//   Not ready to switch on -> Switch on disabled --shutdown--> Ready to switch on
//   --switch on--> Switched on --enable operation--> Operation enabled
//   Operation enabled --quick stop--> Quick stop active (ramps down; with quick stop option
//   code 2, as configured here, it then falls to Switch on disabled, brake closed)
//   any --fault--> Fault reaction active -> Fault --fault reset (rising edge of bit 7)-->
//   Switch on disabled
//   Operation enabled --disable operation--> Switched on; --shutdown--> Ready to switch on;
//   --disable voltage--> Switch on disabled
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {
namespace cia402 {

// Statusword 0x6041 bits.
constexpr u16 k_sw_ready_to_switch_on = 1u << 0;
constexpr u16 k_sw_switched_on = 1u << 1;
constexpr u16 k_sw_operation_enabled = 1u << 2;
constexpr u16 k_sw_fault = 1u << 3;
constexpr u16 k_sw_voltage_enabled = 1u << 4;
constexpr u16 k_sw_quick_stop = 1u << 5;  // 0 = quick stop active
constexpr u16 k_sw_switch_on_disabled = 1u << 6;
constexpr u16 k_sw_warning = 1u << 7;
constexpr u16 k_sw_remote = 1u << 9;
constexpr u16 k_sw_target_reached = 1u << 10;
constexpr u16 k_sw_internal_limit = 1u << 11;
constexpr u16 k_sw_following_error = 1u << 13;  // cyclic synchronous position mode

// Controlword 0x6040 bits.
constexpr u16 k_cw_switch_on = 1u << 0;
constexpr u16 k_cw_enable_voltage = 1u << 1;
constexpr u16 k_cw_quick_stop = 1u << 2;  // 0 = quick stop
constexpr u16 k_cw_enable_operation = 1u << 3;
constexpr u16 k_cw_fault_reset = 1u << 7;
constexpr u16 k_cw_halt = 1u << 8;

// The controlword commands (CiA 402 table 30), with bits 4..6, 8 clear.
enum class Command : u16 {
  Shutdown = 0x0006,         // -> Ready to switch on
  SwitchOn = 0x0007,         // -> Switched on (also "disable operation" from Operation enabled)
  EnableOperation = 0x000F,  // -> Operation enabled (from Switched on or Quick stop active)
  DisableVoltage = 0x0000,   // -> Switch on disabled
  QuickStop = 0x0002,        // -> Quick stop active
  FaultReset = 0x0080,       // Fault -> Switch on disabled, on the rising edge of bit 7
};

// "Disable operation" has the same bits as "switch on".
constexpr Command k_disable_operation = Command::SwitchOn;

// The drive's state.
enum class State : u8 {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,  // a bit pattern no state has
};

// The state a statusword reports (CiA 402 table 31: masks 0x4F and 0x6F).
constexpr State decode_state(u16 sw) {
  return (sw & 0x4F) == 0x00   ? State::NotReadyToSwitchOn
         : (sw & 0x4F) == 0x40 ? State::SwitchOnDisabled
         : (sw & 0x6F) == 0x21 ? State::ReadyToSwitchOn
         : (sw & 0x6F) == 0x23 ? State::SwitchedOn
         : (sw & 0x6F) == 0x27 ? State::OperationEnabled
         : (sw & 0x6F) == 0x07 ? State::QuickStopActive
         : (sw & 0x4F) == 0x0F ? State::FaultReactionActive
         : (sw & 0x4F) == 0x08 ? State::Fault
                               : State::Unknown;
}

// A statusword with the bits of state `s` (and voltage enabled where the state has power):
// what a drive reports; used by simulated drives and tests. Unknown gives 0x006F, a pattern no
// state has.
constexpr u16 statusword_of(State s) {
  return s == State::NotReadyToSwitchOn    ? 0x0000
         : s == State::SwitchOnDisabled    ? 0x0040
         : s == State::ReadyToSwitchOn     ? 0x0031
         : s == State::SwitchedOn          ? 0x0033
         : s == State::OperationEnabled    ? 0x0037
         : s == State::QuickStopActive     ? 0x0017
         : s == State::FaultReactionActive ? 0x001F
         : s == State::Fault               ? 0x0018
                                           : 0x006F;
}

// True when the statusword's fault bit is set (Fault or Fault reaction active).
constexpr bool has_fault(u16 sw) { return (sw & k_sw_fault) != 0; }

// Short lower-case name of a state for messages.
constexpr const char* state_name(State s) {
  return s == State::NotReadyToSwitchOn    ? "not ready to switch on"
         : s == State::SwitchOnDisabled    ? "switch on disabled"
         : s == State::ReadyToSwitchOn     ? "ready to switch on"
         : s == State::SwitchedOn          ? "switched on"
         : s == State::OperationEnabled    ? "operation enabled"
         : s == State::QuickStopActive     ? "quick stop active"
         : s == State::FaultReactionActive ? "fault reaction active"
         : s == State::Fault               ? "fault"
                                           : "unknown";
}

// The controlword value of a command.
constexpr u16 controlword(Command c) { return static_cast<u16>(c); }

// The command that takes a drive in state `s` one step toward Operation enabled (and keeps it
// there). From Fault it is FaultReset: the caller must have sent a controlword with bit 7
// clear before, since the drive acts on the rising edge. From Quick stop active it is
// QuickStop: the drive is ramping down, and "disable voltage" there (transition 12) would cut
// the power stage mid-ramp; with option code 2 the drive falls to Switch on disabled by itself
// when stopped, and the sequence starts again from there. From Fault reaction active and Not
// ready to switch on (the drive moves on by itself) and Unknown it is DisableVoltage.
constexpr Command next_toward_enabled(State s) {
  return s == State::SwitchOnDisabled   ? Command::Shutdown
         : s == State::ReadyToSwitchOn  ? Command::SwitchOn
         : s == State::SwitchedOn       ? Command::EnableOperation
         : s == State::OperationEnabled ? Command::EnableOperation
         : s == State::QuickStopActive  ? Command::QuickStop
         : s == State::Fault            ? Command::FaultReset
                                        : Command::DisableVoltage;
}

// The command that takes a drive in state `s` toward Switched on with its outputs off (the
// HAL's enable(false)): disable operation from Operation enabled, switch on from Ready to
// switch on, shutdown from Switch on disabled; holds Switched on. From Quick stop active it is
// QuickStop, which lets the drive finish its ramp (see next_toward_enabled); from Fault,
// FaultReset is not sent: DisableVoltage, the fault stays until enable(true).
constexpr Command next_toward_switched_on(State s) {
  return s == State::OperationEnabled   ? k_disable_operation
         : s == State::SwitchedOn       ? Command::SwitchOn
         : s == State::ReadyToSwitchOn  ? Command::SwitchOn
         : s == State::SwitchOnDisabled ? Command::Shutdown
         : s == State::QuickStopActive  ? Command::QuickStop
                                        : Command::DisableVoltage;
}

// Modes of operation 0x6060 / 0x6061.
enum class Mode : i8 {
  None = 0,
  ProfilePosition = 1,
  ProfileVelocity = 3,
  ProfileTorque = 4,
  Homing = 6,
  CyclicSyncPosition = 8,
  CyclicSyncVelocity = 9,
  CyclicSyncTorque = 10,
};

// True for the three cyclic synchronous modes the LingXtend bus uses.
constexpr bool is_cyclic_mode(i8 m) { return m == 8 || m == 9 || m == 10; }

// Quick stop option code 0x605A written at bring-up: 2 = slow down on the quick stop ramp, then
// to Switch on disabled (outputs off, brake closed).
constexpr i16 k_quick_stop_option = 2;

// Abort connection option code 0x6007 written at bring-up: what a drive does when it loses the
// master (its consumer heartbeat times out). 1 = the fault signal: its fault reaction (the
// quick stop ramp, then the brake) and Fault, with EMCY 0x8130, until a fault reset.
constexpr i16 k_abort_connection_fault = 1;

}  // namespace cia402
}  // namespace canopen
}  // namespace tendril
