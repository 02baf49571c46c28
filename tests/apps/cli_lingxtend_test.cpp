// `tendril info|fk|ik|jacobian --arm lingxtend`: the LingXtend arm through the program, its
// numbers against the model's geometry (docs/kinematics.md), and every error path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

constexpr double k_pi = 3.14159265358979323846;

std::vector<std::string> with_arm(std::vector<std::string> args) {
  args.insert(args.begin() + 1, {"--arm", "lingxtend"});
  return args;
}

nlohmann::json ok_json(std::vector<std::string> args) {
  args.push_back("--json");
  const CliRun r = run_tendril(with_arm(args));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  return r.json();
}

// The linkage at the minimum gap: each link runs w = (216 - 60) / 2 = 78 mm along the rail and
// rises H = sqrt(393^2 - 78^2) mm; C is h + e1 = 90 mm above that.
const double k_w = 78.0, k_h = std::sqrt(393.0 * 393.0 - 78.0 * 78.0), k_zc = 90.0 + k_h;

TEST(CliLingxtend, InfoPrintsTheModelAndWhatFollows) {
  const nlohmann::json j = ok_json({"info"});
  EXPECT_EQ(j["schema"], "tendril.info.lingxtend/1");
  EXPECT_EQ(j["arm"], "lingxtend");
  EXPECT_DOUBLE_EQ(j["rail"]["length_mm"].get<double>(), 1212.0);
  EXPECT_DOUBLE_EQ(j["serial_mm"][2].get<double>(), 118.0);
  EXPECT_DOUBLE_EQ(j["derived"]["slider1_travel_mm"][1].get<double>(), 800.0);
  EXPECT_NEAR(j["derived"]["apex_height_mm"][1].get<double>(), k_zc, 1e-9);
  EXPECT_NEAR(j["derived"]["vertical_range_mm"].get<double>(), 269.0, 0.05);
  EXPECT_DOUBLE_EQ(j["derived"]["max_horizontal_radius_mm"].get<double>(), 574.0);
  EXPECT_DOUBLE_EQ(j["motion"]["slider_speed_mm_s"].get<double>(), 1500.0);
  EXPECT_EQ(j["joints"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["joints"][1]["max_deg"].get<double>(), 150.0);
  const CliRun t = run_tendril({"info", "--arm", "lingxtend"});
  EXPECT_NE(t.out.find("slider 1 travel                 0.000    800.000  mm"), std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("1500 mm/s"), std::string::npos);
}

TEST(CliLingxtend, FkAtTheHighestApex) {
  const nlohmann::json j = ok_json({"fk", "200", "416", "0", "0", "0", "0"});
  EXPECT_EQ(j["schema"], "tendril.fk.lingxtend/1");
  EXPECT_TRUE(j["within_limits"].get<bool>());
  // C = (s1 + e3/2 + w, e4, h + e1 + H); the tool along the rail, d2 + d3 + d4 = 423 mm ahead.
  EXPECT_NEAR(j["apex_mm"][0].get<double>(), 200 + 98 + k_w, 1e-9);
  EXPECT_NEAR(j["apex_mm"][1].get<double>(), 151, 1e-9);
  EXPECT_NEAR(j["apex_mm"][2].get<double>(), k_zc, 1e-9);
  EXPECT_NEAR(j["tip_mm"][0].get<double>(), 200 + 98 + k_w + 423, 1e-9);
  EXPECT_NEAR(j["tip_mm"][2].get<double>(), k_zc, 1e-9);
  EXPECT_NEAR(j["linkage"]["gap_mm"].get<double>(), 20, 1e-9);
  EXPECT_NEAR(j["linkage"]["elevation_deg"].get<double>(), std::atan2(k_h, k_w) * 180 / k_pi, 1e-9);
  EXPECT_EQ(j["pose_mm"].size(), 4u);
  EXPECT_NEAR(j["pose_mm"][0][3].get<double>(), 799.0, 1e-9);
  EXPECT_EQ(j["inputs"]["s_mm"], nlohmann::json::array({200.0, 416.0}));

  const CliRun t = run_tendril({"fk", "--arm", "lingxtend", "200", "416", "0", "0", "0", "0"});
  ASSERT_EQ(t.exit_code, 0);
  EXPECT_NE(t.out.find("tool tip x y z                  799.000    151.000    475.182  mm"),
            std::string::npos)
      << t.out;
  // Pitch and roll: the tip rises d4 sin(theta3), the heading is theta1 + theta2.
  const nlohmann::json p = ok_json({"fk", "200", "416", "30", "-10", "30", "45"});
  EXPECT_NEAR(p["tip_mm"][2].get<double>(), k_zc + 118 * 0.5, 1e-9);
  EXPECT_NEAR(p["heading_deg"].get<double>(), 20, 1e-9);
  EXPECT_NEAR(p["roll_deg"].get<double>(), 45, 1e-9);
}

TEST(CliLingxtend, FkErrors) {
  expect_error(run_tendril(with_arm({"fk", "200", "416", "0", "0", "0"})), 100, "invalid_argument",
               1, {"6 inputs", "got 5"});
  expect_error(run_tendril(with_arm({"fk", "200", "abc", "0", "0", "0", "0"})), 100,
               "invalid_argument", 1, {"s2", "'abc'"});
  expect_error(run_tendril(with_arm({"fk", "-10", "300", "0", "0", "0", "0"})), 201, "joint_limit",
               2, {"slider 1 = -10 mm", "start of the rail", "[0, 800] mm"});
  const nlohmann::json e =
      expect_json_error(with_arm({"fk", "-10", "300", "0", "0", "0", "0"}), 201, "joint_limit", 2);
  EXPECT_EQ(e["details"]["constraint"], "rail_start");
  EXPECT_EQ(e["details"]["input"], 1);
  EXPECT_DOUBLE_EQ(e["details"]["value_mm"].get<double>(), -10.0);
  EXPECT_DOUBLE_EQ(e["details"]["max_mm"].get<double>(), 800.0);
  expect_error(run_tendril(with_arm({"fk", "200", "416", "175", "0", "0", "0"})), 201,
               "joint_limit", 2, {"theta1", "175 deg", "[-170, 170] deg"});
  expect_error(run_tendril(with_arm({"fk", "200", "410", "0", "0", "0", "0"})), 201, "joint_limit",
               2, {"closer than their minimum gap", "14 mm"});
  expect_error(run_tendril(with_arm({"fk", "0", "1000", "0", "0", "0", "0"})), 200, "out_of_reach",
               2, {"too far apart", "d1 = 393 mm"});
  // --no-limits computes anyway, with one warning.
  const CliRun w = run_tendril(with_arm({"fk", "-10", "300", "0", "0", "0", "0", "--no-limits"}));
  EXPECT_EQ(w.exit_code, 0);
  ASSERT_EQ(w.err_lines().size(), 1u);
  EXPECT_NE(w.err.find("tendril: warning: slider 1 = -10 mm"), std::string::npos) << w.err;
}

// The example of docs/kinematics.md: P = (600, 401, 400) mm at 30 deg pitch. C at 341 mm; slider 1
// anywhere in [0, 351.2] mm on the positive branch and [0, 248.9] mm on the negative one; the
// paper's sweep finds the same 352 + 249 grid points.
TEST(CliLingxtend, IkListsTheFamilyAndChooses) {
  const nlohmann::json j = ok_json({"ik", "600", "401", "400", "--pitch", "30", "--reference"});
  EXPECT_EQ(j["schema"], "tendril.ik.lingxtend/1");
  EXPECT_NEAR(j["family"]["apex_z_mm"].get<double>(), 341.0, 1e-9);
  EXPECT_NEAR(j["family"]["gap_mm"].get<double>(), 468.807, 1e-3);
  const nlohmann::json& iv = j["family"]["intervals"];
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_EQ(iv[0]["elbow"], "positive");
  EXPECT_NEAR(iv[0]["s1_min_mm"].get<double>(), 0, 1e-9);
  EXPECT_NEAR(iv[0]["s1_max_mm"].get<double>(), 351.193, 1e-3);
  EXPECT_NEAR(iv[0]["at_max"]["s_mm"][1].get<double>(), 1016, 1e-6);  // at the rail's end
  EXPECT_NEAR(iv[1]["s1_max_mm"].get<double>(), 248.891, 1e-3);
  EXPECT_NEAR(iv[1]["at_max"]["theta_deg"][0].get<double>(), 170, 1e-6);  // at theta1's limit
  EXPECT_NEAR(iv[0]["at_min"]["heading_deg"].get<double>(), 80.756, 1e-3);
  EXPECT_EQ(j["options"]["policy"], "most_clearance");
  EXPECT_LT(j["chosen"]["residual_mm"].get<double>(), 1e-9);
  EXPECT_EQ(j["reference"]["found"], 352 + 249);
  EXPECT_EQ(j["reference"]["grid_points"], 801);
  EXPECT_TRUE(j["reference"]["all_inside"].get<bool>());

  // Preferred: s1 nearest 100 mm (both branches have it; the tie goes to the positive one).
  const nlohmann::json p =
      ok_json({"ik", "600", "401", "400", "--pitch", "30", "--prefer-s1", "100"});
  EXPECT_EQ(p["options"]["policy"], "preferred");
  EXPECT_NEAR(p["chosen"]["s_mm"][0].get<double>(), 100, 1e-9);
  // Nearest from a member returns that member; least slider travel moves both sliders equally.
  const nlohmann::json n = ok_json({"ik", "600", "401", "400", "--pitch", "30", "--from",
                                    "150,814.807,20,100,30,0", "--policy", "least-slider-travel"});
  EXPECT_NEAR(n["chosen"]["s_mm"][0].get<double>(), 150, 1e-3);
  const nlohmann::json a =
      ok_json({"ik", "600", "401", "400", "--pitch", "30", "--from", "300,400,0,0,30,0"});
  EXPECT_EQ(a["options"]["policy"], "nearest");
  EXPECT_LT(a["chosen"]["residual_mm"].get<double>(), 1e-9);

  const CliRun t =
      run_tendril(with_arm({"ik", "600", "401", "400", "--pitch", "30", "--reference"}));
  EXPECT_NE(t.out.find("s1 in [0.000, 351.193] mm, elbow positive"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("601 solutions on the paper's 801 points"), std::string::npos);
  EXPECT_NE(t.out.find("all inside the intervals"), std::string::npos);
}

TEST(CliLingxtend, IkWithAHeadingIsAFullPose) {
  const nlohmann::json j =
      ok_json({"ik", "600", "401", "400", "--pitch", "30", "--heading", "120"});
  EXPECT_NEAR(j["heading_deg"].get<double>(), 120, 1e-12);
  ASSERT_EQ(j["members"].size(), 1u);
  EXPECT_NEAR(j["members"][0]["heading_deg"].get<double>(), 120, 1e-9);
  EXPECT_NEAR(j["chosen"]["heading_deg"].get<double>(), 120, 1e-9);
  EXPECT_LT(j["chosen"]["residual_mm"].get<double>(), 1e-9);
  // A heading no member has: the elbow would be beyond link d2's reach from C's line.
  expect_error(
      run_tendril(with_arm({"ik", "600", "401", "400", "--pitch", "30", "--heading", "10"})), 200,
      "out_of_reach", 2, {"heading 10 deg", "link d2 (160 mm)"});
}

TEST(CliLingxtend, IkErrorsNameTheConstraint) {
  expect_error(run_tendril(with_arm({"ik", "600", "401", "900"})), 200, "out_of_reach", 2,
               {"C would have to be 900.000 mm high", "between 90.000 and 483.000 mm"});
  expect_error(run_tendril(with_arm({"ik", "600", "1401", "400"})), 200, "out_of_reach", 2,
               {"1250.000 mm across the rail", "423.000 mm"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "100"})), 201, "joint_limit", 2,
               {"flatter than their margin of 17.2 deg", "206.213 mm"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "480"})), 201, "joint_limit", 2,
               {"closer than their minimum gap of 20 mm", "475.182 mm"});
  expect_error(run_tendril(with_arm({"ik", "-300", "401", "400"})), 201, "joint_limit", 2,
               {"slider 1 at -298.338 mm", "before the start of the rail"});
  expect_error(run_tendril(with_arm({"ik", "1600", "401", "400"})), 201, "joint_limit", 2,
               {"slider 2 at 1462.338 mm", "past the end of the rail"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--pitch", "100"})), 201,
               "joint_limit", 2, {"pitch 100 deg", "theta3", "[-90, 90] deg"});
  const nlohmann::json e =
      expect_json_error(with_arm({"ik", "-300", "401", "400"}), 201, "joint_limit", 2);
  EXPECT_EQ(e["details"]["constraint"], "rail_start");
  EXPECT_NEAR(e["details"]["value_mm"].get<double>(), -298.338, 1e-3);
  EXPECT_EQ(e["details"]["target_mm"], nlohmann::json::array({-300.0, 401.0, 400.0}));

  expect_error(run_tendril(with_arm({"ik", "600", "401"})), 100, "invalid_argument", 1,
               {"X Y Z", "got 2"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--policy", "nearest"})), 100,
               "invalid_argument", 1, {"--from"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--policy", "preferred"})), 100,
               "invalid_argument", 1, {"--prefer-s1"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--policy", "fastest"})), 100,
               "invalid_argument", 1, {"'fastest'"});
  expect_error(run_tendril(with_arm(
                   {"ik", "600", "401", "400", "--policy", "most-clearance", "--prefer-s1", "5"})),
               100, "invalid_argument", 1, {"--prefer-s1", "most_clearance"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--from", "1,2,3"})), 100,
               "invalid_argument", 1, {"--from", "6 comma-separated", "got 3"});
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--pitch", "x"})), 100,
               "invalid_argument", 1, {"--pitch", "'x'"});
  // Options of the other arm.
  expect_error(run_tendril(with_arm({"ik", "600", "401", "400", "--elbow", "up"})), 100,
               "invalid_argument", 1, {"--elbow", "worm3dof"});
  expect_error(run_tendril({"ik", "475", "0", "600", "--pitch", "3"}), 100, "invalid_argument", 1,
               {"--pitch", "lingxtend"});
  expect_error(run_tendril({"ik", "475", "0", "600", "--reference"}), 100, "invalid_argument", 1,
               {"--reference", "lingxtend"});
}

TEST(CliLingxtend, JacobianDeterminantAndSingularities) {
  const nlohmann::json j = ok_json({"jacobian", "200", "416", "0", "0", "0", "0"});
  EXPECT_EQ(j["schema"], "tendril.jacobian.lingxtend/1");
  ASSERT_EQ(j["jacobian"].size(), 6u);
  ASSERT_EQ(j["jacobian"][0].size(), 6u);
  // The sliders move C by (1/2, 0, +-w/(2H)) per unit, with no rotation.
  EXPECT_NEAR(j["jacobian"][0][0].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["jacobian"][2][0].get<double>(), k_w / (2 * k_h), 1e-12);
  EXPECT_NEAR(j["jacobian"][2][1].get<double>(), -k_w / (2 * k_h), 1e-12);
  EXPECT_NEAR(j["jacobian"][5][2].get<double>(), 1, 1e-12);
  // det J = d2 w cos(theta1) cos(theta3) / (2 H).
  EXPECT_NEAR(j["determinant_mm"].get<double>(), 160 * k_w / (2 * k_h), 1e-9);
  EXPECT_FALSE(j["singularity"]["singular"].get<bool>());
  const nlohmann::json s = ok_json({"jacobian", "200", "416", "90", "0", "0", "0"});
  EXPECT_TRUE(s["singularity"]["theta1_across_rail"].get<bool>());
  EXPECT_NEAR(s["determinant_mm"].get<double>(), 0, 1e-9);
  const nlohmann::json v = ok_json({"jacobian", "100", "764.807", "3.66248", "100.403", "30", "0",
                                    "--velocity", "100", "0", "0", "--force", "0", "0", "-10"});
  // Along the rail with no turn: both sliders at 100 mm/s, the joints still.
  EXPECT_NEAR(v["velocity"]["slider_mm_s"][0].get<double>(), 100, 1e-9);
  EXPECT_NEAR(v["velocity"]["slider_mm_s"][1].get<double>(), 100, 1e-9);
  EXPECT_NEAR(v["velocity"]["joint_deg_s"][0].get<double>(), 0, 1e-9);
  EXPECT_NEAR(v["velocity"]["speed_fraction"][0].get<double>(), 100.0 / 1500, 1e-12);
  EXPECT_TRUE(v["velocity"]["within_limits"].get<bool>());
  // 10 N down: the sliders push apart and together by 10 * w / (2H), by virtual work.
  EXPECT_NEAR(v["force"]["slider_force_n"][0].get<double>(),
              -v["force"]["slider_force_n"][1].get<double>(), 1e-12);
  const nlohmann::json fast = ok_json({"jacobian", "100", "764.807", "3.66248", "100.403", "30",
                                       "0", "--velocity", "2000", "0", "0"});
  EXPECT_FALSE(fast["velocity"]["within_limits"].get<bool>());
  EXPECT_TRUE(fast["velocity"]["over_limit"][0].get<bool>());

  expect_error(run_tendril(with_arm(
                   {"jacobian", "200", "416", "90", "0", "0", "0", "--velocity", "1", "0", "0"})),
               202, "singular", 2, {"link d2 is across the rail"});
  expect_error(run_tendril(with_arm({"jacobian", "200", "416", "0", "0", "0", "0", "--velocity",
                                     "1", "0", "0", "--end-rate", "1"})),
               100, "invalid_argument", 1, {"--end-rate", "--angular"});
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "--velocity", "1", "0", "0", "--angular",
                            "0", "0", "1"}),
               100, "invalid_argument", 1, {"--angular", "lingxtend"});
  expect_error(run_tendril(with_arm({"jacobian", "200", "416", "0"})), 100, "invalid_argument", 1,
               {"6 inputs"});
}

TEST(CliLingxtend, ModelFileAndHelp) {
  std::ifstream in(std::string(TENDRIL_MODELS_DIR) + "/lingxtend.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  const TempFile longer(replaced(text.str(), "d4_mm: 118", "d4_mm: 200"));
  const CliRun r = run_tendril({"fk", "--arm", "lingxtend", "--model", longer.path(), "200", "416",
                                "0", "0", "0", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["tip_mm"][0].get<double>(), 200 + 98 + k_w + 160 + 145 + 200, 1e-9);
  EXPECT_EQ(r.json()["model"], longer.path());
  const TempFile bad(replaced(text.str(), "slider_speed_mm_s: 1500", "slider_speed_mm_s: -1"));
  expect_error(run_tendril({"info", "--arm", "lingxtend", "--model", bad.path()}), 900,
               "model_error", 3, {"motion.slider_speed_mm_s"});
  const CliRun h = run_tendril({"ik", "--help"});
  EXPECT_NE(h.out.find("--prefer-s1"), std::string::npos);
}

}  // namespace
}  // namespace tendril::cli_test
