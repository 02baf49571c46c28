// info, fk, ik and jacobian for the LingXtend arm (--arm lingxtend): each cmd_*.cpp hands its
// parsed options to the function here when the selected arm is a lingxtend one.
#pragma once

#include <string>
#include <vector>

#include "command.hpp"
#include "joint_input.hpp"
#include "tendril/arms/lingxtend.hpp"

namespace tendril::cli {

// The LingXtend options of `ik`; empty strings mean "not given".
struct LingxtendIkOptions {
  std::string pitch = "0";  // deg
  std::string roll = "0";   // deg
  std::string heading;      // deg: a full pose (members_at_heading)
  std::string policy;       // nearest | least-slider-travel | most-clearance | preferred
  std::string from;         // S1,S2,T1,T2,T3,T4: the current configuration
  std::string prefer_s1;    // mm
  bool reference = false;   // also run the paper's 1 mm sweep
};

// The LingXtend options of `jacobian`.
struct LingxtendJacobianOptions {
  std::vector<std::string> velocity;  // VX VY VZ, mm/s
  std::vector<std::string> angular;   // WX WY WZ, deg/s
  std::vector<std::string> force;     // FX FY FZ, N
};

Output run_lingxtend_info(const Arm& arm);
Output run_lingxtend_fk(const JointInput& in, const Arm& arm);
Output run_lingxtend_ik(const std::vector<std::string>& target, const LingxtendIkOptions& opt,
                        const Arm& arm);
Output run_lingxtend_jacobian(const JointInput& in, const LingxtendJacobianOptions& opt,
                              const Arm& arm);

// The configuration of `in` (6 values), checked against the limits: throws CliError 201
// (joint_limit) naming the first limit, unless --no-limits (a warning then); 200
// (out_of_reach) when the links cannot close at all.
lingxtend::Inputs<double> read_lingxtend_inputs(const lingxtend::Model<double>& m,
                                                const JointInput& in, const std::string& command,
                                                std::vector<std::string>& warnings);

// The pose matrix rows for JSON, translation in mm.
Json pose_rows_json(const Mat4<double>& h);
// The pose matrix as four text rows.
void pose_rows_text(Text& t, const Mat4<double>& h);

}  // namespace tendril::cli
