// Each experiment in its short (--quick) form on the virtual arm: sane numbers, and the files
// the run writes (tables and report; figures when gnuplot is installed). One test per
// experiment, each a few seconds of simulated time.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tendril/host/analysis/gnuplot.hpp"
#include "tendril/host/experiments/experiment.hpp"

namespace tendril::host::experiments {
namespace {

namespace fs = std::filesystem;

// Bounds the quick runs must meet (docs/experiments.md has the measured values).
constexpr double k_max_circle_rmse_m = 0.001;  // Tendril's PID at 1 kHz, XY circle (0.19 mm)
constexpr double k_min_rmse_ratio = 3;         // the paper's PD at 100 Hz over it (54x)
constexpr double k_max_hold_drift_m = 1e-6;    // the worm gears hold: under 1 um in 1 s
constexpr double k_max_detection_s = 0.020;    // contact to outputs off at 1 kHz (17.8 ms)
constexpr double k_max_rp_m = 0.001;           // repeatability with 0.1 deg backlash

class TempDir {
 public:
  explicit TempDir(const std::string& what) {
    path_ = fs::temp_directory_path() / ("tendril-exp-" + what + "-" + std::to_string(getpid()));
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunOptions quick(bool figures) {
  RunOptions o;
  o.quick = true;
  o.figures = figures && analysis::gnuplot_on_path();
  o.command = "experiment_runs_test";
  return o;
}

void expect_files(const fs::path& dir, const Results& r) {
  ASSERT_FALSE(r.files.empty());
  EXPECT_EQ(r.files.front(), "report.md");
  for (const std::string& f : r.files) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  }
}

TEST(ExperimentRuns, CircleQuick) {
  TempDir d("circle");
  const Results r = run_experiments({Kind::Circle}, d.path(), quick(false));
  expect_files(d.path(), r);
  ASSERT_TRUE(r.circle);
  const CircleResult& c = *r.circle;
  // The paper's XZ circle is refused for theta3, and the feasible one is smaller.
  EXPECT_EQ(c.xz.paper_refusal.rfind("error 201 joint_limit", 0), 0u) << c.xz.paper_refusal;
  EXPECT_NE(c.xz.paper_refusal.find("J3"), std::string::npos);
  EXPECT_GT(c.xz.radius_m, 0.05);
  EXPECT_LT(c.xz.radius_m, 0.150);
  EXPECT_LE(c.xz.peak_ratio, c.xz.reference_ratio);
  ASSERT_EQ(c.shapes.size(), 1u);
  ASSERT_EQ(c.configs.size(), 2u);
  const TrackingRun& ours = c.run(0, 1);
  EXPECT_EQ(ours.config.id, "pid1k");
  ASSERT_TRUE(ours.completed()) << ours.alarm;
  // The shape phase is the planned 2.34 s at 1 kHz.
  EXPECT_NEAR(ours.shape_end_s - ours.shape_start_s, 2.34, 0.02);
  EXPECT_NEAR(static_cast<double>(ours.true_error.samples), 2340, 25);
  EXPECT_TRUE(std::isfinite(ours.true_error.rmse));
  EXPECT_GT(ours.true_error.rmse, 0);
  EXPECT_LT(ours.true_error.rmse, k_max_circle_rmse_m);
  EXPECT_LE(ours.true_error.rmse, ours.true_error.max);
  EXPECT_LE(ours.path_error.rmse, ours.true_error.rmse + 1e-9);
  const TrackingRun& pd = c.run(0, 0);
  EXPECT_EQ(pd.config.id, "pd100");
  ASSERT_TRUE(pd.completed()) << pd.alarm;
  EXPECT_GT(pd.true_error.rmse, k_min_rmse_ratio * ours.true_error.rmse);
  // The PD lags along the path more than it leaves it.
  EXPECT_LT(pd.path_error.rmse, pd.true_error.rmse);
  // The XY circle drives axes 1 and 2 near their peaks of the analysis (1.450, 1.577 rad/s).
  EXPECT_GT(ours.peak_axis_rate_rad_s[0], 1.2);
  EXPECT_GT(ours.peak_axis_rate_rad_s[1], 1.2);
  const std::string report = read(d.path() / "report.md");
  EXPECT_NE(report.find("Paper vs Tendril"), std::string::npos);
  EXPECT_NE(report.find("run circle xz"), std::string::npos);
  EXPECT_NE(read(d.path() / "circle_summary.csv").find("rmse_true_mm"), std::string::npos);
}

TEST(ExperimentRuns, HoldQuick) {
  TempDir d("hold");
  const Results r = run_experiments({Kind::Hold}, d.path(), quick(true));
  expect_files(d.path(), r);
  ASSERT_TRUE(r.hold);
  const HoldResult& h = *r.hold;
  EXPECT_TRUE(h.came_to_rest);
  EXPECT_GT(h.rest_s, h.cut_s);
  EXPECT_NEAR(h.window_s, 1.0, 1e-12);
  EXPECT_LT(h.drift_m, k_max_hold_drift_m);
  EXPECT_LT(h.encoder_drift_m, k_max_hold_drift_m);
  // The payload stretches the belts, which only the true endpoint shows.
  EXPECT_GT(h.encoder_gap_m, 1e-5);
  // The controller notices that the motors no longer follow.
  EXPECT_TRUE(h.alarmed);
  EXPECT_FALSE(h.alarm.empty());
  EXPECT_NE(h.status_line.find("state=alarm"), std::string::npos) << h.status_line;
  if (analysis::gnuplot_on_path()) {
    EXPECT_TRUE(fs::exists(d.path() / "hold.png"));
    EXPECT_TRUE(fs::exists(d.path() / "hold.svg"));
  }
}

TEST(ExperimentRuns, CollisionQuick) {
  TempDir d("collision");
  const Results r = run_experiments({Kind::Collision}, d.path(), quick(false));
  expect_files(d.path(), r);
  ASSERT_TRUE(r.collision);
  ASSERT_EQ(r.collision->scenarios.size(), 1u);
  for (const CollisionRun& c : r.collision->runs) {
    SCOPED_TRACE(c.config.id);
    ASSERT_TRUE(c.contact);
    EXPECT_TRUE(c.detected) << c.alarm;
    EXPECT_GE(c.outputs_off_s, c.contact_s);
    EXPECT_GE(c.first_force_s, c.contact_s);
    EXPECT_LE(c.first_force_s - c.contact_s, 1.0 / c.config.loop_hz + 1e-9);
    EXPECT_GT(c.peak_force_n, 0);
    EXPECT_GE(c.currents_off_s, c.outputs_off_s);
    if (c.config.loop_hz == 1000) {
      EXPECT_LT(c.detection_s(), k_max_detection_s);
    }
  }
}

TEST(ExperimentRuns, RepeatabilityQuick) {
  TempDir d("repeatability");
  const Results r = run_experiments({Kind::Repeatability}, d.path(), quick(false));
  expect_files(d.path(), r);
  ASSERT_TRUE(r.repeatability);
  const RepeatabilitySeries& s = r.repeatability->main;
  EXPECT_EQ(s.trials.size(), 5u);
  EXPECT_EQ(s.completed, 5u) << s.alarm;
  EXPECT_NEAR(s.backlash_deg, 0.1, 1e-12);
  EXPECT_TRUE(std::isfinite(s.true_rp.rp));
  EXPECT_GT(s.true_rp.rp, 0);
  EXPECT_LT(s.true_rp.rp, k_max_rp_m);
  EXPECT_TRUE(r.repeatability->reference.empty());
}

TEST(ExperimentRuns, KindsByName) {
  EXPECT_EQ(parse_kinds("all")->size(), 4u);
  EXPECT_EQ(parse_kinds("hold")->front(), Kind::Hold);
  EXPECT_FALSE(parse_kinds("circles").has_value());
}

}  // namespace
}  // namespace tendril::host::experiments
