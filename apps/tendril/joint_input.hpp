// Joint angles on the command line (fk, jacobian): "T1 T2 T3 [T4]" in degrees, the
// parallelogram constraint on T4, and the joint ranges. Also the sentences that name a joint
// and its range, shared by every command.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "output.hpp"
#include "tendril/arms/worm3dof.hpp"

namespace tendril::cli {

// Largest T4 - (theta_end - T2 - T3) accepted when four angles are given (deg).
inline constexpr double k_theta4_tolerance_deg = 1e-6;

// Largest angle magnitude accepted with --no-limits (deg): beyond one turn an angle is a typo.
inline constexpr double k_max_angle_deg = 360.0;

// "joint 2 (theta2, shoulder)"; `joint` is 1-based, 1..4.
std::string joint_name(int joint);

// "joint 2 (theta2, shoulder) = 150 deg is outside its range [35, 145] deg"; `link` replaces
// " is outside" (", outside" fits after "needs").
std::string limit_message(const worm3dof::LimitViolation<double>& v,
                          std::string_view link = " is outside");

// {"joint": 2, "value_deg": 150, "min_deg": 35, "max_deg": 145}.
Json limit_details(const worm3dof::LimitViolation<double>& v);

// Every joint of q outside its range (theta4's derived one included), with the core's
// tolerance (worm3dof::limit_tolerance).
std::vector<worm3dof::LimitViolation<double>> limit_violations(const worm3dof::Model<double>& m,
                                                               const worm3dof::Joints<double>& q);

struct JointInput {
  std::vector<std::string> angles;  // as typed, 3 or 4 of them
  bool no_limits = false;
};

// Adds the positionals T1 T2 T3 [T4] and --no-limits to a command.
void add_joint_input(CLI::App& cmd, JointInput& in);

// The joint vector (rad) the angles describe. Throws CliError:
//   100 invalid_argument   not 3 or 4 values, a value that is not a finite number;
//   101 constraint_violated T4 differs from theta_end - T2 - T3 by more than 1e-6 deg;
//   201 joint_limit        a joint outside its range (unless --no-limits, which appends one
//                          warning to `warnings` instead).
worm3dof::Joints<double> read_joints(const worm3dof::Model<double>& m, const JointInput& in,
                                     std::string_view command, std::vector<std::string>& warnings);

}  // namespace tendril::cli
