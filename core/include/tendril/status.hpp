// Result codes shared by every layer: the core returns them, the firmware and the simulator
// send them over the line protocol, the CLI prints them. The numbers are stable: never reuse
// or renumber one (the table in docs/protocol.md is the reference for users).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/flash.hpp"

namespace tendril {

enum class Status : u16 {
  Ok = 0,

  // 1xx: the request itself is malformed.
  InvalidArgument = 100,  // a value is NaN or infinite, or a parameter is outside its domain
  ConstraintViolated = 101,  // values contradict a mechanical constraint (e.g. theta_end)

  // 2xx: kinematics.
  OutOfReach = 200,  // no configuration of the links reaches the target
  JointLimit = 201,  // reachable, but only with a joint outside its range
  Singular = 202,    // the Jacobian is singular at this configuration

  // 3xx: motion planning.
  Infeasible = 300,  // valid input, but no profile or trajectory meets every limit

  // 4xx: the line protocol (the request never reached the controller, or was refused by it).
  UnknownCommand = 400,    // the first word is not a command
  BadChecksum = 401,       // the line's *HH checksum does not match its text
  LineTooLong = 402,       // the line passed the receive buffer; it was discarded whole
  QueueFull = 403,         // the motion queue has no free slot: retry after a motion completes
  NotAllowed = 404,        // the command is refused in the controller's current state
  NotCalibrated = 405,     // motion needs the encoders reset at the calibration posture first
  UnknownParameter = 406,  // get/set of a name that is not a parameter

  // 5xx: controller faults. Each one latches the alarm state: motors off until `clear`.
  AlarmLatched = 500,       // refused: an alarm is latched (the reply names it)
  EmergencyStop = 501,      // the emergency stop was pressed or sent
  SoftLimit = 510,          // a joint passed its range while moving
  SpeedLimit = 511,         // the endpoint or a drive axis passed its speed limit
  FollowingError = 512,     // a drive axis lags its setpoint by more than allowed
  Stall = 513,              // a motor is driven hard but its encoder does not move
  Collision = 514,          // the drive effort departs from what the motion predicts
  LinkTimeout = 515,        // the host fell silent while the arm moved under its control
  ParamsCorrupt = 516,      // stored parameters failed their checksum: defaults loaded
  ParamsVersion = 517,      // stored parameters are from another version: defaults loaded
  EncoderImplausible = 518, // an encoder jumped farther than the motor can turn in a cycle
  LoopOverrun = 519,        // the control cycle missed its deadline
  WatchdogReset = 520,      // the hardware watchdog restarted a hung controller

  // 6xx: the servo bus (CAN drives).
  ServoTimeout = 600,    // a servo stopped answering
  ServoFault = 601,      // a servo reports an error flag
  BusOverload = 602,     // more frames than the bus can carry (a frame storm)
  MalformedFrame = 603,  // a frame that does not parse
};

constexpr u16 status_code(Status s) {
  return static_cast<u16>(s);
}

// The names, each once, as the characters of one table in program memory on the AVR. Every
// field is exactly its name and NUL (the compiler refuses a shorter field; a longer one would
// only waste flash, which tests/protocol/status_name_test.cpp catches), so the table costs no
// more flash than the literals it replaces.
struct StatusNames {
  char ok[3];
  char invalid_argument[17];
  char constraint_violated[20];
  char out_of_reach[13];
  char joint_limit[12];
  char singular[9];
  char infeasible[11];
  char unknown_command[16];
  char bad_checksum[13];
  char line_too_long[14];
  char queue_full[11];
  char not_allowed[12];
  char not_calibrated[15];
  char unknown_parameter[18];
  char alarm_latched[14];
  char emergency_stop[15];
  char soft_limit[11];
  char speed_limit[12];
  char following_error[16];
  char stall[6];
  char collision[10];
  char link_timeout[13];
  char params_corrupt[15];
  char params_version[15];
  char encoder_implausible[20];
  char loop_overrun[13];
  char watchdog_reset[15];
  char servo_timeout[14];
  char servo_fault[12];
  char bus_overload[13];
  char malformed_frame[16];
  char unknown[8];
};

// A code and its name (a pointer into StatusNames).
struct StatusEntry {
  u16 code;
  const char* name;
};

constexpr usize k_status_count = 31;

// The codes in the order of the enum, with their names. On the AVR both tables are in program
// memory: read an entry through protocol::flash_copy(), a name through protocol::flash_char().
inline const StatusEntry& status_entry(usize i) {
  static const StatusNames t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_status_names")))
#endif
      = {
          "ok",
          "invalid_argument",
          "constraint_violated",
          "out_of_reach",
          "joint_limit",
          "singular",
          "infeasible",
          "unknown_command",
          "bad_checksum",
          "line_too_long",
          "queue_full",
          "not_allowed",
          "not_calibrated",
          "unknown_parameter",
          "alarm_latched",
          "emergency_stop",
          "soft_limit",
          "speed_limit",
          "following_error",
          "stall",
          "collision",
          "link_timeout",
          "params_corrupt",
          "params_version",
          "encoder_implausible",
          "loop_overrun",
          "watchdog_reset",
          "servo_timeout",
          "servo_fault",
          "bus_overload",
          "malformed_frame",
          "unknown",
      };
  static const StatusEntry table[k_status_count + 1]
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_status_table")))
#endif
      = {
          {status_code(Status::Ok), t.ok},
          {status_code(Status::InvalidArgument), t.invalid_argument},
          {status_code(Status::ConstraintViolated), t.constraint_violated},
          {status_code(Status::OutOfReach), t.out_of_reach},
          {status_code(Status::JointLimit), t.joint_limit},
          {status_code(Status::Singular), t.singular},
          {status_code(Status::Infeasible), t.infeasible},
          {status_code(Status::UnknownCommand), t.unknown_command},
          {status_code(Status::BadChecksum), t.bad_checksum},
          {status_code(Status::LineTooLong), t.line_too_long},
          {status_code(Status::QueueFull), t.queue_full},
          {status_code(Status::NotAllowed), t.not_allowed},
          {status_code(Status::NotCalibrated), t.not_calibrated},
          {status_code(Status::UnknownParameter), t.unknown_parameter},
          {status_code(Status::AlarmLatched), t.alarm_latched},
          {status_code(Status::EmergencyStop), t.emergency_stop},
          {status_code(Status::SoftLimit), t.soft_limit},
          {status_code(Status::SpeedLimit), t.speed_limit},
          {status_code(Status::FollowingError), t.following_error},
          {status_code(Status::Stall), t.stall},
          {status_code(Status::Collision), t.collision},
          {status_code(Status::LinkTimeout), t.link_timeout},
          {status_code(Status::ParamsCorrupt), t.params_corrupt},
          {status_code(Status::ParamsVersion), t.params_version},
          {status_code(Status::EncoderImplausible), t.encoder_implausible},
          {status_code(Status::LoopOverrun), t.loop_overrun},
          {status_code(Status::WatchdogReset), t.watchdog_reset},
          {status_code(Status::ServoTimeout), t.servo_timeout},
          {status_code(Status::ServoFault), t.servo_fault},
          {status_code(Status::BusOverload), t.bus_overload},
          {status_code(Status::MalformedFrame), t.malformed_frame},
          {0xffff, t.unknown},  // any other value
      };
  return table[i < k_status_count ? i : k_status_count];
}

// Short snake_case name of a code, for logs and machine-readable output; "unknown" for a value
// that is not a code.
//
// The result points into the table above, which is in program memory on the AVR (its 8 KiB of
// RAM would otherwise hold a copy of every name): there, read it only through
// protocol::flash_char() — the core's printers take protocol::status_text() (error_text.hpp),
// the same pointer typed as FlashText, which LineBuffer::put() reads from program memory. On the
// host the table is an ordinary constant and the result an ordinary string, as the host's many
// callers (CLI, logs, tests) use it; that is why this stays a `const char*` rather than a
// FlashText, which would make every one of them unwrap it.
inline const char* status_name(Status s) {
  const u16 code = status_code(s);
  usize i = 0;
  for (; i < k_status_count; ++i) {
    if (protocol::flash_copy(status_entry(i)).code == code) break;
  }
  return protocol::flash_copy(status_entry(i)).name;
}

}  // namespace tendril
