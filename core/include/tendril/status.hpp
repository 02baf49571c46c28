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
                                           : "unknown";
}

constexpr u16 status_code(Status s) { return static_cast<u16>(s); }

}  // namespace tendril
