// The LingXtend experiments (host/experiments/lingxtend.hpp): the numbers come from the run —
// recomputed here from the recorded samples and the written tables — and have the right
// orders of magnitude.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tendril/host/experiments/lingxtend.hpp"

namespace tendril::host::experiments::lx::test {
namespace {

TEST(LxExperiments, DistanceToASegment) {
  const Vec3d a{0, 0, 0}, b{1, 0, 0};
  EXPECT_DOUBLE_EQ(distance_to_segment({0.5, 0.3, 0.4}, a, b), 0.5);
  EXPECT_DOUBLE_EQ(distance_to_segment({-1, 0, 0}, a, b), 1.0);  // beyond A: to A
  EXPECT_DOUBLE_EQ(distance_to_segment({2, 1, 0}, a, b), std::sqrt(2.0));
}

TEST(LxExperiments, TrackingRmseIsThePathDeviationOfTheRecordedTip) {
  const TrackingResult r = run_tracking();
  for (const TrackingRun* run : {&r.linear10, &r.scurve, &r.paper60}) {
    ASSERT_EQ(run->alarm, "") << run->name;
    ASSERT_GT(static_cast<double>(run->records.size()), run->loop_hz)
        << run->name;  // over a second
    double se = 0;
    std::size_t n = 0;
    for (const Sample& s : run->records) {
      if (s.state != 2) continue;  // the path: while Moving
      const double d = distance_to_segment(s.tip_true, r.a, r.b);
      se += d * d;
      ++n;
    }
    ASSERT_GT(static_cast<double>(n), run->loop_hz);
    const double rmse = std::sqrt(se / static_cast<double>(n));
    EXPECT_NEAR(run->path.rmse, rmse, 1e-12) << run->name;
    EXPECT_EQ(run->path.samples + run->arrival.samples, run->records.size());
    // The tip ends at B.
    const Vec3d& end = run->records.back().tip_true;
    EXPECT_LT(distance(end, r.b), 0.001) << run->name;
    // Sub-millimetre, above the encoders' resolution.
    EXPECT_GT(run->path.rmse, 1e-6) << run->name;
    EXPECT_LT(run->path.rmse, 2e-3) << run->name;
    std::printf("tracking %s: path RMSE %.4f mm, max %.4f mm, %.2f s\n", run->name.c_str(),
                run->path.rmse * 1e3, run->path.max * 1e3, run->duration_s);
  }
}

TEST(LxExperiments, SliderStepAndJointSpeedMeasuredFromTheRecord) {
  const SliderResult s = run_slider();
  ASSERT_EQ(s.alarm, "");
  double peak = 0;
  for (const Sample& x : s.records) peak = std::fmax(peak, std::fabs(x.qd_true[0]));
  EXPECT_DOUBLE_EQ(s.s1.peak_speed_m_s, peak);
  EXPECT_GT(s.s1.peak_speed_m_s, 0.3);  // a 300 mm step at full speed
  EXPECT_LT(s.s1.peak_speed_m_s, 1.6);  // the drive's limit is 1.5 m/s
  EXPECT_LT(std::fabs(s.s1.final_error_m), 3e-4);
  EXPECT_LT(std::fabs(s.s2.final_error_m), 3e-4);
  EXPECT_GT(s.s1.reach_s, 0.1);

  const JointSpeedResult j = run_joint_speed();
  ASSERT_EQ(j.alarm, "");
  EXPECT_GT(j.peak_set_rad_s, 0.2);
  EXPECT_NEAR(j.peak_speed_rad_s, j.peak_set_rad_s, 0.2 * j.peak_set_rad_s);
  EXPECT_LT(std::fabs(j.final_error_rad), 0.002);
}

TEST(LxExperiments, RepeatabilityIsTheSpreadOfTheReachedPositions) {
  const RepeatabilityResult r = run_repeatability(5, true);
  for (const RepeatSeries* s : {&r.slider1, &r.slider2, &r.end}) {
    ASSERT_EQ(s->alarm, "") << s->name;
    ASSERT_EQ(s->positions.size(), 5u) << s->name;
    // The ISO figure from the positions themselves.
    const Repeatability again = repeatability(s->positions);
    EXPECT_DOUBLE_EQ(s->iso.rp, again.rp);
    // Micrometres: more than nothing (the axes' noise and play), far less than a millimetre.
    EXPECT_GT(s->iso.rp, 1e-7) << s->name;
    EXPECT_LT(s->iso.rp, 5e-4) << s->name;
    std::printf("repeatability %s: RP %.1f um, sd %.1f um, range %.1f um\n", s->name.c_str(),
                s->iso.rp * 1e6, s->sd_m * 1e6, s->range_m * 1e6);
  }
}

TEST(LxExperiments, WritesTablesWhoseDeviationColumnGivesTheReportedRmse) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("lx_experiments_" + std::to_string(::getpid()));
  RunOptions o;
  o.quick = true;
  o.figures = false;
  o.command = "test";
  const Results r = run_experiments({Kind::Tracking}, dir, o);
  ASSERT_TRUE(r.tracking);
  std::ifstream in(dir / "lx_tracking_scurve.csv");
  std::string header;
  std::getline(in, header);
  std::vector<std::string> cols;
  {
    std::stringstream ss(header);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  }
  const auto at = std::find(cols.begin(), cols.end(), "deviation_mm");
  ASSERT_NE(at, cols.end());
  const std::size_t k = static_cast<std::size_t>(at - cols.begin());
  const auto st = std::find(cols.begin(), cols.end(), "state");
  ASSERT_NE(st, cols.end());
  const std::size_t ks = static_cast<std::size_t>(st - cols.begin());
  double se = 0;
  std::size_t n = 0, rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    std::stringstream ss(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    ASSERT_GT(cells.size(), std::max(k, ks));
    if (std::stod(cells[ks]) != 2) continue;  // Moving only
    const double d = std::stod(cells[k]);
    se += d * d;
    ++n;
  }
  EXPECT_EQ(rows, r.tracking->scurve.records.size());
  EXPECT_EQ(n, r.tracking->scurve.path.samples);
  EXPECT_NEAR(std::sqrt(se / n), r.tracking->scurve.path.rmse * 1e3, 1e-6);
  std::ifstream rep(dir / "report.md");
  std::stringstream text;
  text << rep.rdbuf();
  EXPECT_NE(text.str().find("0.38 mm"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tendril::host::experiments::lx::test
