// `tendril ik`: inverse kinematics through the program.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_deg = 180.0 / k_pi;

std::string str(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

TEST(CliIk, CanonicalPosture) {
  const CliRun r = run_tendril({"ik", "475", "0", "600", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.ik/1");
  EXPECT_EQ(j["arm"], "worm3dof");
  ASSERT_EQ(j["solutions"].size(), 1u);
  const nlohmann::json& s = j["solutions"][0];
  const double expected[4] = {0, 90, -90, 0};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s["theta_deg"][i].get<double>(), expected[i], 1e-9);
  EXPECT_EQ(s["reach"], "front");
  EXPECT_EQ(s["elbow"], "down");
  EXPECT_EQ(s["counts"], nlohmann::json::array({0, 0, 0}));
  EXPECT_LT(s["residual_mm"].get<double>(), 1e-9);
  EXPECT_NEAR(s["fk"]["x_mm"].get<double>(), 475.0, 1e-9);

  const CliRun t = run_tendril({"ik", "475", "0", "600"});
  ASSERT_EQ(t.exit_code, 0);
  EXPECT_NE(
      t.out.find("joints theta1..theta4           0.000     90.000    -90.000      0.000  deg"),
      std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("front reach, elbow down"), std::string::npos);
}

TEST(CliIk, NegativeCoordinates) {
  const CliRun r = run_tendril({"ik", "475", "-20", "600", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = r.json()["solutions"][0];
  EXPECT_NEAR(s["theta_deg"][0].get<double>(), std::atan2(-20.0, 475.0) * k_deg, 1e-9);
  EXPECT_NEAR(s["fk"]["y_mm"].get<double>(), -20.0, 1e-9);
  EXPECT_LT(s["residual_mm"].get<double>(), 1e-9);
  EXPECT_EQ(run_tendril({"ik", "-.5", "400", "700"}).exit_code, 2);  // read as a number
  EXPECT_EQ(run_tendril({"ik", "400", "-.5", "500"}).exit_code, 0);
}

// fk then ik returns the angles fk started from.
TEST(CliIk, RoundTripThroughFk) {
  const double postures[][3] = {{-30, 40, -140}, {44, 144, -36}, {12.25, 70, -100}, {-5, 100, -60}};
  for (const auto& p : postures) {
    const nlohmann::json f = run_tendril({"fk", str(p[0]), str(p[1]), str(p[2]), "--json"}).json();
    const CliRun r = run_tendril({"ik", str(f["x_mm"].get<double>()), str(f["y_mm"].get<double>()),
                                  str(f["z_mm"].get<double>()), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json s = r.json()["solutions"][0];
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s["theta_deg"][i].get<double>(), p[i], 1e-6);
    EXPECT_EQ(s["counts"], f["counts"]);
  }
}

TEST(CliIk, OutOfReach) {
  // Wrist at (2000 - 175, -300) mm from the shoulder: 1849.493 mm; the links span 0..600 mm.
  expect_error(run_tendril({"ik", "2000", "0", "0"}), 200, "out_of_reach", 2,
               {"(2000, 0, 0) mm", "1849.493 mm", "0.000 to 600.000 mm"});
  const nlohmann::json e = expect_json_error({"ik", "2000", "0", "0"}, 200, "out_of_reach", 2);
  EXPECT_NEAR(e["details"]["wrist_distance_mm"].get<double>(), std::hypot(1825.0, 300.0), 1e-6);
  EXPECT_DOUBLE_EQ(e["details"]["reach_min_mm"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(e["details"]["reach_max_mm"].get<double>(), 600.0);
}

TEST(CliIk, JointLimit) {
  // Behind the base: the front solution needs theta1 = 180 deg, the back one is out of reach.
  expect_error(run_tendril({"ik", "-475", "0", "600"}), 201, "joint_limit", 2,
               {"joint 1", "theta1", "180 deg", "[-45, 45] deg"});
  const nlohmann::json e = expect_json_error({"ik", "-475", "0", "600"}, 201, "joint_limit", 2);
  EXPECT_EQ(e["details"]["joint"], 1);
  EXPECT_NEAR(e["details"]["value_deg"].get<double>(), 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(e["details"]["min_deg"].get<double>(), -45.0);
  EXPECT_DOUBLE_EQ(e["details"]["max_deg"].get<double>(), 45.0);
  expect_error(run_tendril({"ik", "-475", "0", "600", "--no-back"}), 201, "joint_limit", 2,
               {"joint 1", "--no-back"});
  // Elbow up puts theta3 > 0, outside [-145, -35]; the first joint out is named.
  expect_error(run_tendril({"ik", "475", "0", "600", "--elbow", "up"}), 201, "joint_limit", 2,
               {"joint 2", "elbow up"});
}

TEST(CliIk, AllSolutions) {
  const CliRun r = run_tendril({"ik", "475", "0", "600", "--all", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_TRUE(j["options"]["all"].get<bool>());
  ASSERT_EQ(j["solutions"].size(), 1u);  // this arm's ranges admit one branch only
  EXPECT_EQ(j["solutions"][0]["elbow"], "down");

  // With every joint free to turn, the same target has the elbow-up branch and the back reach.
  std::string yaml = builtin_model_yaml();
  yaml = replaced(yaml, "min_deg: -45", "min_deg: -180");
  yaml = replaced(yaml, "max_deg: 45", "max_deg: 180");
  yaml = replaced(yaml, "min_deg: 35", "min_deg: -180");
  yaml = replaced(yaml, "max_deg: 145", "max_deg: 180");
  yaml = replaced(yaml, "min_deg: -145", "min_deg: -179");
  yaml = replaced(yaml, "max_deg: -35", "max_deg: 179");
  const TempFile free_arm(yaml);
  const CliRun f =
      run_tendril({"ik", "300", "100", "500", "--all", "--json", "--model", free_arm.path()});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const nlohmann::json s = f.json()["solutions"];
  EXPECT_GE(s.size(), 2u);
  for (const nlohmann::json& sol : s) EXPECT_LT(sol["residual_mm"].get<double>(), 1e-9);

  expect_error(run_tendril({"ik", "-475", "0", "600", "--all"}), 201, "joint_limit", 2,
               {"joint 1"});
  expect_error(run_tendril({"ik", "2000", "0", "0", "--all"}), 200, "out_of_reach", 2);
  expect_error(run_tendril({"ik", "475", "0", "600", "--all", "--elbow", "up"}), 100,
               "invalid_argument", 1, {"--elbow", "--all"});
}

TEST(CliIk, BadInput) {
  expect_error(run_tendril({"ik", "475", "0"}), 100, "invalid_argument", 1, {"X Y Z", "got 2"});
  expect_error(run_tendril({"ik", "475", "0", "600", "1"}), 100, "invalid_argument", 1, {"got 4"});
  expect_error(run_tendril({"ik", "475", "abc", "600"}), 100, "invalid_argument", 1,
               {"Y", "'abc'"});
  expect_error(run_tendril({"ik", "475", "0", "1e999"}), 100, "invalid_argument", 1,
               {"Z", "'1e999'"});
  expect_error(run_tendril({"ik", "nan", "0", "600"}), 100, "invalid_argument", 1, {"X", "'nan'"});
  expect_error(run_tendril({"ik", "475", "0", "600", "--elbow", "sideways"}), 100,
               "invalid_argument", 1, {"--elbow", "'sideways'"});
  expect_json_error({"ik", "475", "0", "600", "--elbow", "sideways"}, 100, "invalid_argument", 1);
}

}  // namespace
}  // namespace tendril::cli_test
