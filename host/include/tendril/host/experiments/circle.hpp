// Experiment 1: tracking of the stored shapes (the worm-drive paper's section 8.1 circles and
// Tendril's square) at the paper's 2 s a revolution, on the virtual arm, with the paper's PD
// at 100 Hz against Tendril's PID at 1 kHz.
//
// Each run powers up a fresh arm, sends the configuration's setup lines and `run circle xy`
// (or yz, or `run square`), and records every control cycle. The shape phase (state tracking,
// after the approach line) gives the error statistics: the endpoint error from the plant's
// true state (what a camera would see), the same as the controller sees it from its encoders
// (blind to the belts' stretch and backlash), and the distance of the true endpoint from the
// geometric shape (the path error, independent of timing).
//
// The paper's XZ circle is refused by the controller before anything moves (201: theta3 would
// reach -33.7 deg, past -35 deg); the experiment sends it and keeps the refusal. The nearest
// feasible XZ circle keeps the centre and the 2 s a revolution and shrinks the radius until the
// controller's own trajectory check accepts it with the margin the stored XY and YZ circles
// have (moving the centre does not help: the XZ circle's shoulder and forearm axes stay at
// the motors' limit wherever it is put within 100 mm). The controller stores only the paper's
// circles, so the bench streams this one through point mode, one step a control period (the
// host side of section 8.4), along the same S-curve timing the stored shapes use.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/metrics.hpp"
#include "tendril/host/experiments/setup.hpp"

namespace tendril::host::experiments {

// The geometry a run's path error is measured against.
struct ShapeGeometry {
  bool circle = true;
  Vec3d centre_m{};
  Vec3d normal{};  // circle: unit normal
  double radius_m = 0;
  std::vector<Vec3d> vertices_m;  // polyline (the square, closed)

  double distance_m(const Vec3d& p) const;
};

struct ShapeSpec {
  std::string id;         // "circle_xy", "square_yz", "circle_xz_r125"
  std::string title;      // "XY circle (run circle xy)"
  std::string run_line;   // "run circle xy"; empty for a streamed shape
  int plane[2] = {0, 1};  // the two coordinates (0 x, 1 y, 2 z) of its plane, for the figures
  ShapeGeometry geometry;
  bool streamed = false;
  double period_s = 2;  // the paper's 2 s a revolution (the square: its circles' speed)
};

// One shape on one configuration.
struct TrackingRun {
  ShapeSpec shape;
  LoopConfig config;
  std::string reply;  // the reply to the run line ("ok", or the refusal)
  RunEnd end = RunEnd::Timeout;
  std::string alarm;  // the alarm event if the run ended in one
  std::vector<CycleRecord> records;
  std::vector<int> phase;  // per record: 0 approach, 1 shape, 2 after it
  double shape_start_s = 0, shape_end_s = 0;
  ErrorStats true_error, encoder_error, path_error;  // over the shape phase (m)
  Vec3d peak_axis_rate_rad_s{};                      // true axes over the shape phase
  bool completed() const { return end == RunEnd::Complete; }
};

// The nearest feasible XZ circle and how it was chosen.
struct XzChoice {
  double radius_m = 0;          // chosen
  double peak_ratio = 0;        // the controller's check: largest demand / limit
  double first_accepted_m = 0;  // the largest radius (5 mm steps) the check accepts at all
  double first_accepted_ratio = 0;
  double reference_ratio = 0;  // the stored XY and YZ circles' larger peak ratio
  std::string paper_refusal;   // the controller's reply to `run circle xz`
};

struct CircleOptions {
  bool quick = false;  // the XY circle only
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct CircleResult {
  std::vector<LoopConfig> configs;
  std::vector<ShapeSpec> shapes;
  std::vector<TrackingRun> runs;  // shape-major: runs[s * configs.size() + c]
  XzChoice xz;
  std::vector<SetupLine> setup_extra;  // the runs' lines beyond setup_lines()

  const TrackingRun& run(std::size_t shape, std::size_t config) const {
    return runs[shape * configs.size() + config];
  }
};

// The stored shapes (XY and YZ circles, the square) and the chosen XZ circle.
std::vector<ShapeSpec> tracking_shapes(const XzChoice& xz);
// Chooses the XZ circle (the paper's refusal is filled in by run_circle_experiment).
XzChoice choose_xz_circle();

// Runs one shape on one configuration.
TrackingRun run_tracking(const ShapeSpec& shape, const LoopConfig& config,
                         const std::vector<SetupLine>& extra);

CircleResult run_circle_experiment(const CircleOptions& options);

}  // namespace tendril::host::experiments
