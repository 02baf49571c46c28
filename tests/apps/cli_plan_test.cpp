// `tendril plan rotate-about|duck|hold-pose --arm lingxtend`: the summaries' numbers, the CSV's
// shape and contents, and every error path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

// A member of the family of P = (600, 401, 400) mm at 30 deg pitch (docs/kinematics.md), heading
// 104.065 deg.
const std::string k_start = "100,764.807,3.66248,100.403,30,0";

std::vector<std::string> plan(const std::string& motion, std::vector<std::string> args) {
  args.insert(args.begin(), {"plan", motion, "--arm", "lingxtend"});
  return args;
}

nlohmann::json ok_json(std::vector<std::string> args) {
  args.push_back("--json");
  const CliRun r = run_tendril(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  return r.json();
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& column) const {
    const auto it = std::find(header.begin(), header.end(), column);
    EXPECT_NE(it, header.end()) << column;
    return it == header.end() ? NAN : rows[row][static_cast<std::size_t>(it - header.begin())];
  }
};

Csv parse_csv(const std::string& text) {
  Csv c;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) c.header.push_back(f);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream rs(line);
    for (std::string f; std::getline(rs, f, ',');) row.push_back(std::stod(f));
    EXPECT_EQ(row.size(), c.header.size()) << line;
    c.rows.push_back(row);
  }
  return c;
}

const std::string k_header =
    "t_s,s1_mm,s2_mm,theta1_deg,theta2_deg,theta3_deg,theta4_deg,s1_mm_s,s2_mm_s,theta1_deg_s,"
    "theta2_deg_s,theta3_deg_s,theta4_deg_s,tip_x_mm,tip_y_mm,tip_z_mm";

// ---------------------------------------------------------------------------------------------
// rotate-about

TEST(CliPlanRotateAbout, SummaryKeepsTheTipAndSweepsTheHeading) {
  const nlohmann::json j = ok_json(plan("rotate-about", {"--from", k_start, "--sweep", "30"}));
  EXPECT_EQ(j["schema"], "tendril.plan.rotate_about/1");
  EXPECT_EQ(j["arm"], "lingxtend");
  const double h0 = j["heading_deg"][0].get<double>();
  EXPECT_NEAR(h0, 104.06548, 1e-4);
  EXPECT_NEAR(j["heading_deg"][1].get<double>(), h0 + 30, 1e-9);
  EXPECT_NEAR(j["to"]["theta_deg"][0].get<double>() + j["to"]["theta_deg"][1].get<double>(),
              h0 + 30, 1e-6);
  EXPECT_NEAR(j["point_mm"][0].get<double>(), 600.0, 0.01);
  EXPECT_LT(j["max_tip_deviation_mm"].get<double>(), 1e-9);
  EXPECT_NEAR(j["tip_tolerance_mm"].get<double>(), 1e-3, 1e-9);
  EXPECT_GT(j["duration_s"].get<double>(), 0.3);
  EXPECT_EQ(j["check"]["status"], "ok");
  EXPECT_GE(j["check"]["samples"].get<int>(), j["duration_s"].get<double>() / 1e-3);
  for (const auto& f : j["peaks"]["speed_fraction"]) EXPECT_LE(f.get<double>(), 1.0 + 1e-9);
  for (const auto& f : j["peaks"]["accel_fraction"]) EXPECT_LE(f.get<double>(), 1.0 + 1e-9);
  EXPECT_GT(j["peaks"]["slider_speed_mm_s"][0].get<double>(), 100);  // the sliders carry C along
  EXPECT_DOUBLE_EQ(j["peaks"]["limits"]["slider_speed_mm_s"].get<double>(), 1500.0);
  EXPECT_TRUE(j["csv"].is_null());
  // The default limits are the joints' (180 deg/s ...); here an acceleration limit slows it.
  EXPECT_DOUBLE_EQ(j["sweep_limits"]["speed_deg_s"].get<double>(), 180.0);
  EXPECT_LE(j["speed_scale"].get<double>(), 1.0);

  const CliRun t = run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "30"}));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("heading from to                 104.065    134.065  deg"),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("within every limit"), std::string::npos);
}

TEST(CliPlanRotateAbout, CsvAtTheControlRate) {
  const nlohmann::json j =
      ok_json(plan("rotate-about", {"--from", k_start, "--sweep", "-20", "--pitch-sweep", "10"}));
  const double duration = j["duration_s"].get<double>();
  const CliRun r = run_tendril(plan(
      "rotate-about", {"--from", k_start, "--sweep", "-20", "--pitch-sweep", "10", "--csv", "-"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = parse_csv(r.out);
  std::string header;
  for (const std::string& h : c.header) header += (header.empty() ? "" : ",") + h;
  EXPECT_EQ(header, k_header + ",heading_deg");
  // 60 Hz by default, the last row at the end.
  ASSERT_EQ(c.rows.size(), static_cast<std::size_t>(std::ceil(duration * 60 - 1e-9)) + 1);
  EXPECT_NEAR(c.at(1, "t_s"), 1.0 / 60, 1e-6);
  EXPECT_NEAR(c.rows.back()[0], duration, 1e-6);
  const double x0 = c.at(0, "tip_x_mm"), y0 = c.at(0, "tip_y_mm"), z0 = c.at(0, "tip_z_mm");
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    EXPECT_NEAR(c.at(i, "tip_x_mm"), x0, 2e-6);
    EXPECT_NEAR(c.at(i, "tip_y_mm"), y0, 2e-6);
    EXPECT_NEAR(c.at(i, "tip_z_mm"), z0, 2e-6);
    EXPECT_LE(std::fabs(c.at(i, "s1_mm_s")), 1500);
    EXPECT_LE(std::fabs(c.at(i, "theta1_deg_s")), 180);
    EXPECT_GE(c.at(i, "s1_mm"), 0);
  }
  EXPECT_NEAR(c.rows.back()[c.header.size() - 1], c.at(0, "heading_deg") - 20, 1e-6);
  EXPECT_NEAR(c.at(c.rows.size() - 1, "theta3_deg"), 40, 1e-6);

  // Any rate, and to a file.
  const TempFile f("", ".csv");
  const CliRun w =
      run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "-20", "--pitch-sweep", "10",
                                        "--csv", f.path(), "--rate", "1000", "--json"}));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(w.json()["csv"]["rows"].get<std::size_t>(),
            static_cast<std::size_t>(std::ceil(duration * 1000 - 1e-9)) + 1);
  std::ifstream in(f.path());
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(parse_csv(text.str()).rows.size(), w.json()["csv"]["rows"].get<std::size_t>());
}

TEST(CliPlanRotateAbout, ARangeOutsideTheFamilyIsRefused) {
  // The positive branch ends at the rail's end at heading 154.406 deg (docs/kinematics.md).
  expect_error(run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "200"})), 201,
               "joint_limit", 2,
               {"leaves the family at heading 154.406 deg", "25.2% of the way", "end of the rail"});
  const nlohmann::json e = expect_json_error(
      plan("rotate-about", {"--from", k_start, "--sweep", "200"}), 201, "joint_limit", 2);
  EXPECT_NEAR(e["details"]["leave_heading_deg"].get<double>(), 154.406, 1e-3);
  EXPECT_EQ(e["details"]["constraint"], "rail_end");
  EXPECT_EQ(e["details"]["input"], 2);
  expect_error(run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "-60"})), 201,
               "joint_limit", 2, {"leaves the family at heading 80.75", "start of the rail"});
  // Where link d2 comes across the rail the family turns back.
  expect_error(run_tendril(plan("rotate-about", {"--from", "300,600,60,30,0,0", "--sweep", "-40"})),
               200, "out_of_reach", 2, {"heading 66.707 deg", "turns back"});
  expect_error(
      run_tendril(plan("rotate-about", {"--from", "300,600,60,30,0,0", "--pitch-sweep", "-60"})),
      201, "joint_limit", 2, {"minimum gap of 20 mm"});
}

TEST(CliPlanRotateAbout, BadInput) {
  expect_error(run_tendril({"plan", "rotate-about", "--from", k_start, "--sweep", "30"}), 100,
               "invalid_argument", 1, {"plan rotate-about", "--arm lingxtend"});
  expect_error(run_tendril(plan("rotate-about", {"--sweep", "30"})), 100, "invalid_argument", 1,
               {"--from"});
  expect_error(run_tendril(plan("rotate-about", {"--from", k_start})), 100, "invalid_argument", 1,
               {"--sweep"});
  expect_error(run_tendril(plan("rotate-about", {"--from", "1,2,3,4,5", "--sweep", "3"})), 100,
               "invalid_argument", 1, {"--from", "got 5"});
  expect_error(run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "abc"})), 100,
               "invalid_argument", 1, {"--sweep", "'abc'"});
  expect_error(
      run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "3", "--speed", "0"})), 100,
      "invalid_argument", 1, {"--speed", "greater than 0"});
  expect_error(run_tendril(plan("rotate-about", {"--from", "-10,300,0,0,0,0", "--sweep", "3"})),
               201, "joint_limit", 2, {"start configuration", "slider 1 = -10 mm"});
  // Both want stdout: the error goes to stderr and, as --json asks, as JSON to stdout.
  const CliRun both = run_tendril(
      plan("rotate-about", {"--from", k_start, "--sweep", "3", "--csv", "-", "--json"}));
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_EQ(both.json()["error"]["code"], 100);
  EXPECT_NE(both.err.find("--csv - and --json both want stdout"), std::string::npos) << both.err;
  expect_error(
      run_tendril(plan("rotate-about", {"--from", k_start, "--sweep", "3", "--rate", "0"})), 100,
      "invalid_argument", 1, {"--rate"});
  expect_error(run_tendril({"plan"}), 100, "invalid_argument", 1,
               {"rotate-about, duck or hold-pose"});
  expect_json_error(plan("rotate-about", {"--sweep", "30"}), 100, "invalid_argument", 1);
}

// ---------------------------------------------------------------------------------------------
// duck

// A 100 mm wide bar 300 mm above the rail's frame, 20 mm clearance: from the rail's start with the
// tool turned back and up, to beyond the bar.
const std::vector<std::string> k_duck = {"--from", "0,216,90,90,20,0", "--to", "800,1016,0,0,0,0",
                                         "--bar",  "300,550,650"};

TEST(CliPlanDuck, SummaryAndCsv) {
  const nlohmann::json j = ok_json(plan("duck", k_duck));
  EXPECT_EQ(j["schema"], "tendril.plan.duck/1");
  EXPECT_NEAR(j["ceiling_mm"].get<double>(), 280, 1e-9);
  EXPECT_NEAR(j["lowest_top_mm"].get<double>(), 206.213, 1e-3);
  EXPECT_NEAR(j["duck_apex_mm"].get<double>(), 280, 1e-6);
  EXPECT_EQ(j["zone_mm"], nlohmann::json::array({530.0, 670.0}));
  ASSERT_EQ(j["phases"].size(), 3u);
  double total = 0;
  for (const auto& p : j["phases"]) {
    EXPECT_GT(p["duration_s"].get<double>(), 0);
    total += p["duration_s"].get<double>();
  }
  EXPECT_NEAR(total, j["duration_s"].get<double>(), 1e-9);
  EXPECT_EQ(j["phases"][1]["name"], "pass");
  EXPECT_NEAR(j["ducked_from"]["theta_deg"][2].get<double>(), 0, 1e-12);  // the tool levelled
  for (const auto& f : j["peaks"]["speed_fraction"]) EXPECT_LE(f.get<double>(), 1.0 + 1e-9);

  std::vector<std::string> args = plan("duck", k_duck);
  args.insert(args.end(), {"--csv", "-", "--rate", "100"});
  const CliRun r = run_tendril(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = parse_csv(r.out);
  EXPECT_EQ(c.header.size(), 18u);
  EXPECT_EQ(c.header[16], "phase");
  EXPECT_EQ(c.header[17], "top_mm");
  double phase = 0;
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    EXPECT_GE(c.at(i, "phase"), phase);
    phase = c.at(i, "phase");
    // While passing the whole arm is at or under the ceiling.
    if (phase == 1) {
      EXPECT_LE(c.at(i, "top_mm"), 280 + 1e-5);
    }
  }
  EXPECT_EQ(phase, 2);
  EXPECT_NEAR(c.rows.back()[1], 800, 1e-6);
  EXPECT_NEAR(c.rows.back()[2], 1016, 1e-6);
}

TEST(CliPlanDuck, Refusals) {
  std::vector<std::string> low = plan(
      "duck", {"--from", "0,216,90,90,20,0", "--to", "800,1016,0,0,0,0", "--bar", "220,550,650"});
  expect_error(run_tendril(low), 300, "infeasible", 2,
               {"too low", "200.000 mm", "cannot get lower than 206.213 mm"});
  const nlohmann::json e = expect_json_error(low, 300, "infeasible", 2);
  EXPECT_NEAR(e["details"]["lowest_top_mm"].get<double>(), 206.213, 1e-3);
  EXPECT_NEAR(e["details"]["ceiling_mm"].get<double>(), 200, 1e-9);
  // Too close to a wide bar: the split brings the platform over it while still high.
  expect_error(run_tendril(plan("duck", {"--from", "0,216,90,90,20,0", "--to", "750,966,0,0,0,0",
                                         "--bar", "350,450,700"})),
               300, "infeasible", 2,
               {"at t = 0.578 s", "while lowering", "[430, 720] mm", "start farther"});
  expect_error(run_tendril(plan("duck", {"--from", "0,216,90,90,20,0", "--to", "900,1116,0,0,0,0",
                                         "--bar", "300,550,650"})),
               201, "joint_limit", 2, {"goal configuration (--to)", "end of the rail"});
  expect_error(run_tendril(plan("duck", {"--from", "0,216,90,90,20,0", "--to", "800,1016,0,0,0,0",
                                         "--bar", "300,550"})),
               100, "invalid_argument", 1, {"--bar", "got 2"});
  expect_error(run_tendril(plan("duck", {"--from", "0,216,90,90,20,0", "--to", "800,1016,0,0,0,0",
                                         "--bar", "300,650,550"})),
               100, "invalid_argument", 1, {"X_START"});
  expect_error(run_tendril(plan("duck", {"--from", "0,216,90,90,20,0", "--to", "800,1016,0,0,0,0",
                                         "--bar", "300,550,650", "--clearance", "-1"})),
               100, "invalid_argument", 1, {"--clearance"});
  expect_error(run_tendril(plan("duck", {"--from", "0,216,90,90,20,0", "--bar", "300,550,650"})),
               100, "invalid_argument", 1, {"--to"});
  expect_error(run_tendril({"plan", "duck", "--from", "0,216,90,90,20,0", "--to",
                            "800,1016,0,0,0,0", "--bar", "300,550,650"}),
               100, "invalid_argument", 1, {"--arm lingxtend"});
}

// ---------------------------------------------------------------------------------------------
// hold-pose

const std::string k_hold_from = "300,700,30,-50,10,20";

TEST(CliPlanHoldPose, ConstantSpeedUntilTheRailStart) {
  // Slider 1 at 300 mm, the base forward at 100 mm/s: held for 3 s.
  const nlohmann::json j =
      ok_json(plan("hold-pose", {"--from", k_hold_from, "--base-speed", "100"}));
  EXPECT_EQ(j["schema"], "tendril.plan.hold_pose/1");
  EXPECT_NEAR(j["held_s"].get<double>(), 3.0, 1e-9);
  EXPECT_FALSE(j["held_whole_motion"].get<bool>());
  EXPECT_TRUE(j["until_limit"].get<bool>());
  EXPECT_EQ(j["ending"]["constraint"], "rail_start");
  EXPECT_EQ(j["ending"]["input"], 1);
  EXPECT_EQ(j["ending"]["reason"], "slider 1 reaches the start of the rail");
  EXPECT_NEAR(j["slider_speed"]["peak_mm_s"].get<double>(), 100, 1e-9);
  EXPECT_DOUBLE_EQ(j["slider_speed"]["limit_mm_s"].get<double>(), 1500);
  EXPECT_NEAR(j["to"]["s_mm"][0].get<double>(), 0, 1e-9);
  EXPECT_NEAR(j["to"]["s_mm"][1].get<double>(), 400, 1e-9);
  EXPECT_EQ(j["to"]["theta_deg"], j["from"]["theta_deg"]);
  EXPECT_LT(j["max_tip_deviation_mm"].get<double>(), 1e-9);

  // Asked for 10 s: refused, naming the time and the limit; --until-limit plans it anyway.
  expect_error(
      run_tendril(plan("hold-pose", {"--from", k_hold_from, "--base-speed", "100", "--for", "10"})),
      201, "joint_limit", 2,
      {"held for 3.000 s of the base's 10.000 s", "slider 1 reaches the start"});
  const nlohmann::json u = ok_json(plan(
      "hold-pose", {"--from", k_hold_from, "--base-speed", "100", "--for", "10", "--until-limit"}));
  EXPECT_NEAR(u["held_s"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(u["base"]["for_s"].get<double>(), 10, 1e-12);
  // Backwards: slider 2 runs to the rail's end, (1016 - 700) / 200 s.
  const nlohmann::json b =
      ok_json(plan("hold-pose", {"--from", k_hold_from, "--base-speed", "-200"}));
  EXPECT_NEAR(b["held_s"].get<double>(), 316.0 / 200, 1e-9);
  EXPECT_EQ(b["ending"]["constraint"], "rail_end");
}

TEST(CliPlanHoldPose, SCurveMoveAndCsv) {
  const std::vector<std::string> args =
      plan("hold-pose",
           {"--from", k_hold_from, "--base-move", "250", "--base-limits", "500,1000,10000"});
  const nlohmann::json j = ok_json(args);
  EXPECT_TRUE(j["held_whole_motion"].get<bool>());
  EXPECT_TRUE(j["ending"].is_null());
  EXPECT_NEAR(j["held_s"].get<double>(), j["base"]["duration_s"].get<double>(), 1e-12);
  EXPECT_NEAR(j["to"]["s_mm"][0].get<double>(), 50, 1e-9);
  EXPECT_NEAR(j["to"]["s_mm"][1].get<double>(), 450, 1e-9);
  EXPECT_LE(j["slider_speed"]["peak_mm_s"].get<double>(), 500 + 1e-9);
  std::vector<std::string> c_args = args;
  c_args.insert(c_args.end(), {"--csv", "-"});
  const CliRun r = run_tendril(c_args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv c = parse_csv(r.out);
  EXPECT_EQ(c.header.back(), "base_mm");
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    // The sliders answer the base exactly; the tip moves against it in the rail's frame.
    EXPECT_NEAR(c.at(i, "s1_mm") + c.at(i, "base_mm"), 300, 2e-6);
    EXPECT_NEAR(c.at(i, "tip_x_mm") + c.at(i, "base_mm"), c.at(0, "tip_x_mm"), 2e-6);
    EXPECT_NEAR(c.at(i, "s1_mm_s"), c.at(i, "s2_mm_s"), 1e-9);
  }
  EXPECT_NEAR(c.rows.back()[c.header.size() - 1], 250, 1e-6);
}

TEST(CliPlanHoldPose, Refusals) {
  expect_error(
      run_tendril(plan("hold-pose", {"--from", k_hold_from, "--base-speed", "2000", "--for", "1"})),
      300, "infeasible", 2,
      {"cannot be held at all", "faster than slider 1 (s1) can follow", "1500 mm/s"});
  expect_error(run_tendril(plan("hold-pose", {"--from", k_hold_from})), 100, "invalid_argument", 1,
               {"neither"});
  expect_error(run_tendril(plan("hold-pose",
                                {"--from", k_hold_from, "--base-speed", "1", "--base-move", "1"})),
               100, "invalid_argument", 1, {"both"});
  expect_error(
      run_tendril(plan("hold-pose", {"--from", k_hold_from, "--base-move", "10", "--for", "1"})),
      100, "invalid_argument", 1, {"--for"});
  expect_error(run_tendril(plan("hold-pose", {"--from", k_hold_from, "--base-speed", "0"})), 100,
               "invalid_argument", 1, {"--for"});
  expect_error(run_tendril(plan("hold-pose", {"--from", k_hold_from, "--base-move", "10",
                                              "--base-limits", "1,0,1"})),
               100, "invalid_argument", 1, {"--base-limits", "A"});
  expect_error(run_tendril(plan("hold-pose", {"--from", "300,310,0,0,0,0", "--base-speed", "1"})),
               201, "joint_limit", 2, {"start configuration", "minimum gap"});
  expect_error(run_tendril({"plan", "hold-pose", "--arm", "worm3dof", "--from", k_hold_from,
                            "--base-speed", "1"}),
               100, "invalid_argument", 1, {"--arm lingxtend", "worm3dof"});
}

}  // namespace
}  // namespace tendril::cli_test
