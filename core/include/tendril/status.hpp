// Result codes shared by every layer: the core returns them, the firmware and the simulator
// send them over the line protocol, the CLI prints them. The numbers are stable: never reuse
// or renumber one (the table in docs/protocol.md is the reference for users).
#pragma once

#include "tendril/port/types.hpp"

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

// Short snake_case name of a code, for logs and machine-readable output.
constexpr const char* status_name(Status s) {
  return s == Status::Ok                   ? "ok"
         : s == Status::InvalidArgument    ? "invalid_argument"
         : s == Status::ConstraintViolated ? "constraint_violated"
         : s == Status::OutOfReach         ? "out_of_reach"
         : s == Status::JointLimit         ? "joint_limit"
         : s == Status::Singular           ? "singular"
         : s == Status::Infeasible         ? "infeasible"
         : s == Status::UnknownCommand     ? "unknown_command"
         : s == Status::BadChecksum        ? "bad_checksum"
         : s == Status::LineTooLong        ? "line_too_long"
         : s == Status::QueueFull          ? "queue_full"
         : s == Status::NotAllowed         ? "not_allowed"
         : s == Status::NotCalibrated      ? "not_calibrated"
         : s == Status::UnknownParameter   ? "unknown_parameter"
         : s == Status::AlarmLatched       ? "alarm_latched"
         : s == Status::EmergencyStop      ? "emergency_stop"
         : s == Status::SoftLimit          ? "soft_limit"
         : s == Status::SpeedLimit         ? "speed_limit"
         : s == Status::FollowingError     ? "following_error"
         : s == Status::Stall              ? "stall"
         : s == Status::Collision          ? "collision"
         : s == Status::LinkTimeout        ? "link_timeout"
         : s == Status::ParamsCorrupt      ? "params_corrupt"
         : s == Status::ParamsVersion      ? "params_version"
         : s == Status::EncoderImplausible ? "encoder_implausible"
         : s == Status::LoopOverrun        ? "loop_overrun"
         : s == Status::WatchdogReset      ? "watchdog_reset"
         : s == Status::ServoTimeout       ? "servo_timeout"
         : s == Status::ServoFault         ? "servo_fault"
         : s == Status::BusOverload        ? "bus_overload"
         : s == Status::MalformedFrame     ? "malformed_frame"
                                           : "unknown";
}

constexpr u16 status_code(Status s) { return static_cast<u16>(s); }

}  // namespace tendril
