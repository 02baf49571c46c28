// `tendril analyze`: each analysis end to end in a temporary directory (files, report, figures,
// JSON), and the one-line errors for bad requests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the temporary directory, removed with the object.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("tendril-analyze-" + std::to_string(getpid()) + "-" + std::to_string(counter_++));
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }
  fs::path operator/(const std::string& f) const { return path_ / f; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool gnuplot_installed() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string dir; std::getline(ss, dir, ':');)
    if (!dir.empty() && access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
  return false;
}

void expect_png(const fs::path& p) {
  const std::string s = read(p);
  ASSERT_GE(s.size(), 8u) << p;
  EXPECT_EQ(s.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
}

void expect_svg(const fs::path& p) {
  EXPECT_NE(read(p).find("<svg"), std::string::npos) << p;
}

TEST(CliAnalyze, WorkspaceWritesTablesFiguresAndReport) {
  const TempDir dir;
  const bool figures = gnuplot_installed();
  std::vector<std::string> args = {"analyze", "workspace", "--samples", "5000",
                                   "--out",   dir.str(),   "--json"};
  if (!figures) args.push_back("--no-figures");
  const CliRun r = run_tendril(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["schema"], "tendril.analyze.workspace/1");
  EXPECT_EQ(j["samples"], 5000);
  EXPECT_GT(j["volume_m3"]["estimate"].get<double>(), 0.17);
  EXPECT_LT(j["volume_m3"]["estimate"].get<double>(), 0.19);
  EXPECT_LT(j["envelope_mm"]["x"][1].get<double>(), 720.8);
  EXPECT_GT(j["envelope_mm"]["z"][1].get<double>(), 850.0);
  // A turning arm's reach is its radius about the base axis; no hit or miss without its test.
  EXPECT_EQ(j["horizontal_reach_from"], "base_axis");
  EXPECT_EQ(j["max_horizontal_reach_mm"], j["max_horizontal_radius_mm"]);
  EXPECT_TRUE(j["volume_hit_or_miss_m3"].is_null());
  EXPECT_TRUE(j["section_area_hit_or_miss_m2"].is_null());
  EXPECT_TRUE(j["membership_check"].is_null());
  EXPECT_NE(j["section_plane"].get<std::string>().find("the arm's vertical plane"),
            std::string::npos);
  for (const auto& f : j["files"]) EXPECT_TRUE(fs::exists(dir / f.get<std::string>())) << f;
  const std::string report = read(dir / "report.md");
  EXPECT_NE(report.find("## Paper vs. Tendril"), std::string::npos);
  EXPECT_NE(report.find("| figure / number | paper | Tendril |"), std::string::npos);
  EXPECT_NE(report.find("Fig. 10"), std::string::npos);
  const std::string points = read(dir / "workspace_points.csv");
  EXPECT_EQ(
      points.substr(0, points.find('\n')),
      "x_mm,y_mm,z_mm,section_R_mm,section_z_mm,abs_det_j_m3,theta1_deg,theta2_deg,theta3_deg");
  if (!figures) GTEST_SKIP() << "gnuplot is not installed: figures not checked";
  expect_png(dir / "workspace.png");
  expect_png(dir / "workspace_section.png");
  expect_svg(dir / "workspace.svg");
}

TEST(CliAnalyze, LingxtendWorkspaceComparesWithTableTwo) {
  const TempDir dir;
  const CliRun r = run_tendril({"analyze", "workspace", "--arm", "lingxtend", "--samples", "20000",
                                "--out", dir.str(), "--no-figures", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["samples"], 20000);
  EXPECT_TRUE(j["volume_m3"].is_null());  // redundant map: no change of variables
  // Hit or miss: as many points as samples, tested by the IK; 0.478 m^3 and 0.673 m^2 to
  // within 3 sigma (docs/analysis.md).
  const auto& v = j["volume_hit_or_miss_m3"];
  EXPECT_EQ(v["points"], 20000);
  EXPECT_NEAR(v["estimate"].get<double>(), 0.478, 3 * v["sigma"].get<double>() + 0.001);
  EXPECT_LT(v["sigma"].get<double>(), 0.003);
  EXPECT_NEAR(v["box_m3"].get<double>(), 1.646 * 0.846 * 0.505, 0.002);
  const auto& a = j["section_area_hit_or_miss_m2"];
  EXPECT_EQ(a["points"], 20000);
  EXPECT_NEAR(a["estimate"].get<double>(), 0.673, 3 * a["sigma"].get<double>() + 0.001);
  EXPECT_NE(j["section_plane"].get<std::string>().find("y = e4 = 151.0 mm"), std::string::npos);
  EXPECT_FALSE(j["section_area_pixels_m2"].is_null());
  EXPECT_EQ(j["membership_check"]["misses"], 0);
  // The reach is measured from the rail's line (largest |y|, at most 574 mm); the radius about
  // A's vertical axis is kept under its own name.
  EXPECT_EQ(j["horizontal_reach_from"], "rail_line");
  EXPECT_GT(j["max_horizontal_reach_mm"].get<double>(), 565.0);
  EXPECT_LE(j["max_horizontal_reach_mm"].get<double>(), 574.0 + 1e-6);
  EXPECT_EQ(j["max_horizontal_reach_mm"], j["envelope_mm"]["y"][1]);
  EXPECT_GT(j["max_horizontal_radius_mm"].get<double>(), 1300.0);
  // Across the rail within the serial reach (423 mm) of C's line y = 151 mm; at most 574 mm.
  EXPECT_GE(j["envelope_mm"]["y"][0].get<double>(), 151.0 - 423.0 - 1e-6);
  EXPECT_LE(j["envelope_mm"]["y"][1].get<double>(), 574.0 + 1e-6);
  // Height within C's range [206.2, 475.2] mm plus or minus d4 = 118 mm.
  EXPECT_GE(j["envelope_mm"]["z"][0].get<double>(), 88.2);
  EXPECT_LE(j["envelope_mm"]["z"][1].get<double>(), 593.3);
  const std::string report = read(dir / "report.md");
  for (const char* row :
       {"## Paper vs. Tendril", "| workspace volume (Table II) | 1.4e+09 mm³ |", "vs. UR3",
        "vs. IRB 360-1/800", "envelope x (Fig. 9)", "envelope y (Fig. 9)", "envelope z (Fig. 9)",
        "| maximum vertical working cross-section (Tables II, III) |",
        "| reach from the rail line |"})
    EXPECT_NE(report.find(row), std::string::npos) << row;
  const std::string points = read(dir / "workspace_points.csv");
  EXPECT_EQ(points.substr(0, points.find('\n')),
            "x_mm,y_mm,z_mm,section_x_mm,section_z_mm,slider1_mm,span_mm,theta1_deg,theta2_deg,"
            "theta3_deg,theta4_deg");
  // The summary at the paper's default count names both radii and the estimators.
  const TempDir dir2;
  const CliRun t = run_tendril(
      {"analyze", "workspace", "--arm", "lingxtend", "--out", dir2.str(), "--no-figures"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  for (const char* line :
       {"samples                     1000 (seed 1", "reach from the rail line",
        "mm (largest |y|: across the rail", "radius about frame A",
        "m^3 (hit or miss: 1000 points tested by IK, 1 sigma)",
        "m^2 (hit or miss: 1000 points tested by IK, 1 sigma)", "too coarse to quote",
        "section plane               the vertical plane through C's line, y = e4 = 151.0 mm"})
    EXPECT_NE(t.out.find(line), std::string::npos) << line << "\n" << t.out;
  EXPECT_EQ(t.out.find("max horizontal radius"), std::string::npos) << t.out;
  expect_error(run_tendril({"analyze", "circle", "--arm", "lingxtend", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"works only for --arm worm3dof"});
}

TEST(CliAnalyze, CircleReportsTheXzCircleLeavingItsRanges) {
  const TempDir dir;
  const bool figures = gnuplot_installed();
  std::vector<std::string> args = {"analyze", "circle", "--out", dir.str()};
  if (!figures) args.push_back("--no-figures");
  const CliRun r = run_tendril(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("circle in the XZ plane"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("EXCEEDED"), std::string::npos);
  // One warning line, naming the joint, the value and the range.
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("tendril: warning: circle in the XZ plane: theta3 (J3, elbow) reaches "
                       "-33.69 deg, outside its range [-145, -35] deg"),
            std::string::npos)
      << r.err;
  const std::string report = read(dir / "report.md");
  for (const char* s : {"## Paper vs. Tendril", "1.64 rad/s", "8.56 N m", "1.7593 rad/s",
                        "0.47 m/s", "8.3333 N m", "Readings of the load"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
  for (const char* f : {"circle_xy.csv", "circle_xz.csv", "circle_yz.csv", "circle_xz_poses.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const std::string csv = read(dir / "circle_xz.csv");
  EXPECT_NE(csv.find("theta3 -33."), std::string::npos);  // the outside_range column
  if (!figures) GTEST_SKIP() << "gnuplot is not installed: figures not checked";
  for (const char* f : {"circle_poses.png", "circle_xy_velocity.png", "circle_yz_torque.png"})
    expect_png(dir / f);
  expect_svg(dir / "circle_xz_velocity.svg");
}

TEST(CliAnalyze, SquareAndOnePlaneInJson) {
  const TempDir dir;
  const CliRun r = run_tendril({"analyze", "square", "--side", "150", "--samples", "200", "--out",
                                dir.str(), "--no-figures", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["schema"], "tendril.analyze.square/1");
  ASSERT_EQ(j["studies"].size(), 1u);
  const auto& s = j["studies"][0];
  EXPECT_EQ(s["name"], "square_yz");
  EXPECT_EQ(s["samples"], 200);
  EXPECT_NEAR(s["path_length_mm"].get<double>(), 600.0, 1e-6);
  EXPECT_TRUE(s["within_limits"].get<bool>());
  EXPECT_TRUE(s["core_check"]["accepted"].get<bool>());
  EXPECT_FALSE(fs::exists(dir / "square_poses.png"));
  const CliRun c = run_tendril({"analyze", "circle", "--plane", "xz", "--samples", "100", "--out",
                                dir.str(), "--no-figures", "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto k = c.json();
  ASSERT_EQ(k["studies"].size(), 1u);
  EXPECT_FALSE(k["studies"][0]["within_limits"].get<bool>());
  EXPECT_EQ(k["studies"][0]["outside_range"][0]["name"], "theta3");
  EXPECT_EQ(k["warnings"].size(), 1u);
}

TEST(CliAnalyze, BadRequestsAreOneLineErrors) {
  const TempDir dir;
  expect_error(run_tendril({"analyze", "volume", "--out", dir.str()}), 100, "invalid_argument", 1,
               {"unknown analysis 'volume'", "workspace, circle, square"});
  expect_error(run_tendril({"analyze", "circle", "--plane", "xw", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"unknown plane 'xw'", "xy, xz, yz, all"});
  expect_error(run_tendril({"analyze", "workspace", "--samples", "12.5", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"--samples", "'12.5'", "whole number"});
  expect_error(run_tendril({"analyze", "workspace", "--samples", "0", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"--samples", "from 1000"});
  expect_error(run_tendril({"analyze", "workspace", "--seed", "-3", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"--seed"});
  expect_error(run_tendril({"analyze", "circle", "--seed", "3", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"--seed applies to workspace"});
  expect_error(run_tendril({"analyze", "workspace", "--plane", "xy", "--out", dir.str()}), 100,
               "invalid_argument", 1, {"--plane applies to circle and square"});
  expect_error(run_tendril({"analyze", "circle"}), 100, "invalid_argument", 1, {"--out"});
  // A file where the directory should be, and a directory that cannot be made.
  const TempFile file("x", ".txt");
  expect_error(run_tendril({"analyze", "circle", "--out", file.path()}), 100, "invalid_argument", 1,
               {file.path(), "is a file"});
  expect_error(run_tendril({"analyze", "circle", "--out", file.path() + "/sub"}), 100,
               "invalid_argument", 1, {"cannot create the output directory"});
  const auto e = expect_json_error({"analyze", "square", "--side", "-5", "--out", dir.str()}, 100,
                                   "invalid_argument", 1);
  EXPECT_NE(e["message"].get<std::string>().find("--side"), std::string::npos);
}

TEST(CliAnalyze, MissingGnuplotNamesThePackage) {
  const TempDir dir;
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", "/nonexistent-tendril-test", 1);
  const CliRun r = run_tendril({"analyze", "square", "--samples", "50", "--out", dir.str()});
  setenv("PATH", saved.c_str(), 1);
  expect_error(r, 910, "tool_error", 3, {"gnuplot", "gnuplot-nox", "--no-figures"});
}

}  // namespace
}  // namespace tendril::cli_test
