// `tendril experiment --arm lingxtend`: the LingXtend paper's experiments (section IV) on the
// virtual LingXtend arm (sim/lingxtend_arm: the controller, its CANopen master and the six
// simulated servo axes, in simulated time), with CSV tables, gnuplot figures and a report
// (docs/experiments.md, "The LingXtend arm").
//
//   repeatability  IV.B: 20 returns at 150 mm/s to one point of slider 1, slider 2 and the
//                  arm's end, the true positions' spread (the dial indicator's view)
//   tracking       IV.C: A (300, 200, 400) -> B (580, 200, 400) mm, the paper's 10 linear
//                  interpolation points (at 1 kHz, and at the paper's 60 Hz) and our
//                  continuous S-curve, path deviation RMSE
//   slider         Fig. 18(a): both sliders' step response under the segmented PID
//   joint-speed    Fig. 18(b): theta1's speed against its angle on a 90 deg S-curve
//
// True values are the simulated axes' load positions (the carriage or the joint output, beyond
// the belts' and gears' stretch and play); the controller's view is its motor encoders'.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tendril/host/experiments/metrics.hpp"

namespace tendril::host::experiments::lx {

enum class Kind { Repeatability, Tracking, Slider, JointSpeed };

const char* kind_name(Kind k);  // "repeatability", "tracking", "slider", "joint-speed"
// One of those or "all"; nullopt otherwise.
std::optional<std::vector<Kind>> parse_kinds(std::string_view name);

// One control cycle as recorded (SI: m, rad, s).
struct Sample {
  double t_s = 0;
  std::array<double, 6> q_true{}, qd_true{};  // the axes' load positions and rates
  std::array<double, 6> q_meas{};             // the controller's measured inputs
  std::array<double, 6> q_set{}, qd_set{};    // its setpoints and their rates
  Vec3d tip_true{}, tip_set{};                // forward kinematics of q_true and q_set
  int state = 0;                              // protocol::State
};

// One repeatability series: the reached positions and their spread.
struct RepeatSeries {
  std::string name;              // "slider 1", "slider 2", "end"
  std::vector<Vec3d> positions;  // true positions reached (m; a slider: x only)
  Repeatability iso;             // ISO 9283 RP = l-bar + 3 S_l
  double sd_m = 0;               // sample standard deviation of the distances' axis (1-D)
  double range_m = 0;            // largest minus smallest (1-D, or largest distance x 2)
  std::string alarm;             // why the series stopped early, "" when complete
};

struct RepeatabilityResult {
  int trials = 0;
  double speed_mm_s = 150;
  RepeatSeries slider1, slider2, end;
};

struct TrackingRun {
  std::string mode;                 // "linear10" (the paper's) or "scurve" (ours)
  std::string name;                 // its table's name: "linear10", "scurve", "linear10_60hz"
  double loop_hz = 1000;            // the controller's loop rate
  std::vector<Sample> records;      // the motion, from the command to its end
  std::vector<double> deviation_m;  // each record's true tip distance to the segment A-B
  ErrorStats path;     // RMSE and max of deviation_m while the motion runs (state Moving)
  ErrorStats lateral;  // while it runs, the distance to the line through A and B (running
                       // past B along the line not counted)
  ErrorStats arrival;  // ... over the 0.5 s after it ends (the sliders' loop settling)
  double duration_s = 0;
  std::string alarm;
};

struct TrackingResult {
  Vec3d a{{0.300, 0.200, 0.400}}, b{{0.580, 0.200, 0.400}};
  TrackingRun linear10, scurve;  // at 1 kHz, 5 ms SYNC
  TrackingRun paper60;           // linear10 at 60 Hz with a 1/60 s SYNC: the paper's loop too
  // The paper's method's path RMSE over ours: on the same 1 kHz loop, and at its own 60 Hz.
  double ratio() const { return scurve.path.rmse > 0 ? linear10.path.rmse / scurve.path.rmse : 0; }
  double paper_ratio() const {
    return scurve.path.rmse > 0 ? paper60.path.rmse / scurve.path.rmse : 0;
  }
  // The paper's reported RMSE for its method on its arm (section IV.C, Fig. 18c; m), and ours
  // against it: the target is the paper's method at most that, ours at least 3 times lower.
  static constexpr double k_paper_rmse_m = 0.38e-3;
  double reported_ratio() const {
    return scurve.path.rmse > 0 ? k_paper_rmse_m / scurve.path.rmse : 0;
  }
};

struct SliderStep {
  double start_m = 0, target_m = 0;
  double peak_speed_m_s = 0;
  double reach_s = 0;        // first time within 1 mm of the target, from the command
  double overshoot_m = 0;    // furthest past the target
  double settle_s = 0;       // from the command until it stays within 0.1 mm
  double final_error_m = 0;  // at the end of the record
};

struct SliderResult {
  std::vector<Sample> records;
  SliderStep s1, s2;
  std::string alarm;
};

struct JointSpeedResult {
  std::vector<Sample> records;
  double start_rad = 0, target_rad = 0;
  double peak_speed_rad_s = 0, peak_set_rad_s = 0;
  double rms_speed_error_rad_s = 0;  // measured vs commanded rate over the motion
  double final_error_rad = 0;
  std::string alarm;
};

struct RunOptions {
  bool quick = false;   // 5 trials, shorter settles
  bool figures = true;  // false: tables and report only
  std::string command;
};

struct Results {
  bool quick = false;
  std::optional<RepeatabilityResult> repeatability;
  std::optional<TrackingResult> tracking;
  std::optional<SliderResult> slider;
  std::optional<JointSpeedResult> joint_speed;
  std::vector<std::string> files;
  double elapsed_s = 0;
};

// The experiments one by one (no files).
RepeatabilityResult run_repeatability(int trials, bool quick);
TrackingResult run_tracking();
SliderResult run_slider();
JointSpeedResult run_joint_speed();

// The distance of p to the segment a-b (m).
double distance_to_segment(const Vec3d& p, const Vec3d& a, const Vec3d& b);

// Runs `kinds` and writes their tables (CSV), figures and report.md into `dir`. Throws
// analysis::OutputError, analysis::ToolError (gnuplot) and ExperimentError (a refused line).
Results run_experiments(const std::vector<Kind>& kinds, const std::filesystem::path& dir,
                        const RunOptions& options);

}  // namespace tendril::host::experiments::lx
