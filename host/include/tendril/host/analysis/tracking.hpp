// Tracking studies: the endpoint follows a timed Cartesian path (the paper's circles of section
// 8.1, or a square), and at every sample the study asks the arm for
//
//   joint angles          by inverse kinematics, checked against every joint range
//   joint rates           by J^-1 (eq. 15) from the endpoint velocity, and independently by
//                         central differences of the joint angles: the two must agree
//   drive-axis rates      what the motors turn, against the motors' speed limit
//   joint torques         J^T f (eq. 16) for the force f the arm exerts at the endpoint
//   drive-axis torques    what the motors carry, against their torque limit
//
// and the core's own trajectory check gives its verdict. Nothing is clipped: a sample outside a
// range or over a limit is kept, computed as the geometry gives it, and reported with the joint
// or axis, the value and the limit.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tendril/host/analysis/arm.hpp"

namespace tendril::host::analysis {

enum class Plane { XY, XZ, YZ };

const char* plane_name(Plane p);  // "xy", "xz", "yz"
std::optional<Plane> parse_plane(std::string_view name);

struct StudySpec {
  std::string name;   // file stem: "circle_xy", "square_yz"
  std::string title;  // "circle in the XY plane"
  std::string shape;  // one sentence: size, centre, direction, timing
  StudyPath path;
  motion::Timing timing;
  motion::PathLimits<double> limits;
  std::size_t samples;  // evenly spaced in time over the trajectory
  Point force_n;        // the force the arm exerts at the endpoint
  std::string force_text;
};

// The force of Fig. 17: the arm holds a 1 kg payload (+z) and pushes with 1 kgf along -x.
Point paper_force_n();

// A circle of the paper's section 8.1: 0.15 m radius about the arm's canonical endpoint in the
// given plane, one revolution in 2 s at constant speed, `samples` points.
StudySpec paper_circle(const Arm& arm, Plane plane, std::size_t samples);

// A square of side `side_m` about the canonical endpoint in the given plane, at the circles'
// speed with the arm's path acceleration and jerk, stopping at each corner (S-curve timing).
StudySpec square_study(const Arm& arm, Plane plane, double side_m, std::size_t samples);

struct StudySample {
  double t_s = 0;
  Point p_m{};    // endpoint target
  Point v_m_s{};  // its velocity (derivative of the core's trajectory)
  bool reached = false;
  JointVector q;                      // rad (or m); empty when not reached
  std::vector<LimitBreach> breaches;  // every joint outside its range
  bool singular = false;              // J^-1 does not exist here
  JointVector qd_jinv;                // J^-1 v
  JointVector qd_fd;                  // central differences of q
  std::vector<double> drive_rate;     // from qd_jinv
  JointVector tau;                    // J^T f
  std::vector<double> drive_effort;   // from tau
};

// The largest magnitude of a series and when it occurs.
struct Peak {
  double value = 0;  // signed value at the peak of |value|
  double t_s = 0;
};

// A joint outside its range on some samples.
struct RangeReport {
  std::size_t joint = 0;
  std::size_t samples = 0;  // how many samples
  double first_t_s = 0;
  double worst_value = 0;  // farthest outside
  double worst_t_s = 0;
  double bound = 0;  // the end of the range it passes
};

// A drive axis over its speed or torque limit on some samples.
struct OverLimitReport {
  std::size_t drive = 0;
  std::size_t samples = 0;
  double first_t_s = 0;
  double peak = 0;  // signed value at the largest magnitude
  double peak_t_s = 0;
  double limit = 0;
};

struct StudyResult {
  StudySpec spec;
  double duration_s = 0;
  double step_s = 0;  // time between samples
  double path_length_m = 0;
  double peak_endpoint_speed_m_s = 0;
  std::vector<StudySample> samples;
  std::size_t unreached = 0;  // samples no configuration reaches
  std::size_t singular = 0;   // samples where J^-1 does not exist

  std::vector<Peak> peak_joint_rate;    // per joint, from J^-1
  std::vector<Peak> peak_drive_rate;    // per drive axis
  std::vector<Peak> peak_joint_effort;  // per joint
  std::vector<Peak> peak_drive_effort;  // per drive axis
  double max_rate_difference = 0;       // max |J^-1 rate - differenced rate| (rad/s)

  std::vector<RangeReport> range_reports;
  std::vector<OverLimitReport> speed_reports;
  std::vector<OverLimitReport> effort_reports;
  CoreVerdict core{};

  // No sample outside a range, over a limit, unreached or singular.
  bool within_limits() const {
    return unreached == 0 && singular == 0 && range_reports.empty() && speed_reports.empty() &&
           effort_reports.empty();
  }
};

// Runs the study. Throws std::invalid_argument for fewer than 8 samples or a path the core
// cannot time.
StudyResult run_study(const Arm& arm, const StudySpec& spec);

// Peaks of the joint and drive-axis torques along a study's samples for another endpoint force
// (torques are linear in the force; this asks the arm again at every reached sample).
struct EffortPeaks {
  std::vector<Peak> joint;
  std::vector<Peak> drive;
};
EffortPeaks peak_efforts(const Arm& arm, const StudyResult& r, const Point& f_n);

}  // namespace tendril::host::analysis
