// `tendril plan rotate-about|duck|hold-pose`: the LingXtend arm's signature motions
// (core/include/tendril/arms/lingxtend_{rotate_about,duck,hold_pose}.hpp) planned, checked and
// summarised, and optionally written as a sampled CSV trajectory. Options as given (strings),
// read by each run_plan_*() so that every error names the option.
#pragma once

#include <string>

#include "command.hpp"

namespace tendril::cli {

// What every plan takes besides --arm, --model and --json.
struct PlanCommon {
  CommonOptions common;
  std::string csv;        // path, '-' for stdout, empty: no CSV
  double rate_hz = 60.0;  // the paper's control rate
};

struct RotatePlanOptions {
  PlanCommon plan;
  std::string from;                // S1,S2,T1,T2,T3,T4
  std::string sweep;               // deg, signed heading change
  std::string pitch_sweep;         // deg, signed pitch change (default 0)
  std::string speed, accel, jerk;  // the swept angles' limits (deg/s, /s^2, /s^3)
};

struct DuckPlanOptions {
  PlanCommon plan;
  std::string from;              // start configuration
  std::string to;                // goal configuration
  std::string bar;               // UNDERSIDE,X_START,X_END in mm
  std::string clearance = "20";  // mm
};

struct HoldPlanOptions {
  PlanCommon plan;
  std::string from;         // the configuration when the base starts
  std::string base_speed;   // mm/s: constant velocity
  std::string for_s;        // s: how long (constant velocity)
  std::string base_move;    // mm: a rest-to-rest S-curve move
  std::string base_limits;  // V,A,J in mm/s, mm/s^2, mm/s^3 (the move's)
  bool until_limit = false;
};

// The check's sampling step, for every plan (s).
inline constexpr double k_plan_check_step_s = 1e-3;

Output run_plan_rotate_about(const RotatePlanOptions& opt, const Arm& arm);
Output run_plan_duck(const DuckPlanOptions& opt, const Arm& arm);
Output run_plan_hold_pose(const HoldPlanOptions& opt, const Arm& arm);

}  // namespace tendril::cli
