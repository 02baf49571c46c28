// `tendril fk`: forward kinematics through the program, against the core.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_runner.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"

namespace tendril::cli_test {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_rad = k_pi / 180.0;

TEST(CliFk, CanonicalPostureText) {
  const CliRun r = run_tendril({"fk", "0", "90", "-90"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // x = 475.000 mm, y = 0, z = 600.000 mm, on the labelled endpoint line.
  EXPECT_NE(r.out.find("endpoint x y z                  475.000      0.000    600.000  mm"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("deg"), std::string::npos);
  EXPECT_EQ(r.out.find("-0.000"), std::string::npos) << "negative zero printed:\n" << r.out;
}

TEST(CliFk, CanonicalPostureJson) {
  const CliRun r = run_tendril({"fk", "0", "90", "-90", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.fk/1");
  EXPECT_EQ(j["arm"], "worm3dof");
  EXPECT_EQ(j["model"], "built-in");
  EXPECT_NEAR(j["x_mm"].get<double>(), 475.0, 1e-9);
  EXPECT_NEAR(j["y_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["z_mm"].get<double>(), 600.0, 1e-9);
  EXPECT_NEAR(j["theta_end_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["planar_radius_mm"].get<double>(), 475.0, 1e-9);
  EXPECT_EQ(j["theta_deg"].size(), 4u);
  EXPECT_NEAR(j["theta_deg"][3].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["counts"], nlohmann::json::array({0, 0, 0}));
  EXPECT_TRUE(j["within_limits"].get<bool>());
  EXPECT_TRUE(j["warnings"].empty());
}

// The program prints what the core computes, in mm and degrees.
TEST(CliFk, MatchesTheCore) {
  const auto m = worm3dof::default_model<double>();
  const double postures[][3] = {{0, 90, -90}, {-30, 40, -140}, {44.5, 144, -36}, {12.25, 70, -100}};
  for (const auto& p : postures) {
    const CliRun r = run_tendril(
        {"fk", std::to_string(p[0]), std::to_string(p[1]), std::to_string(p[2]), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = r.json();
    const auto q = worm3dof::complete(m, p[0] * k_rad, p[1] * k_rad, p[2] * k_rad);
    const auto e = worm3dof::forward(m, q);
    const auto h = worm3dof::pose(m, q);
    EXPECT_NEAR(j["x_mm"].get<double>(), e.p_m[0] * 1e3, 1e-8);
    EXPECT_NEAR(j["y_mm"].get<double>(), e.p_m[1] * 1e3, 1e-8);
    EXPECT_NEAR(j["z_mm"].get<double>(), e.p_m[2] * 1e3, 1e-8);
    EXPECT_NEAR(j["theta_deg"][3].get<double>(), q[3] / k_rad, 1e-9);
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) {
        const double scale = col == 3 && row < 3 ? 1e3 : 1.0;
        EXPECT_NEAR(j["pose_mm"][row][col].get<double>(), h.m[row][col] * scale, 1e-8);
      }
    const auto phi = worm3dof::control_angles(q);
    const auto axis = worm3dof::axis_from_control(phi);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(j["control_deg"][i].get<double>(), phi[i] / k_rad, 1e-9);
      EXPECT_NEAR(j["axis_deg"][i].get<double>(), axis[i] / k_rad, 1e-9);
      EXPECT_EQ(j["counts"][i].get<long long>(),
                std::llround(worm3dof::counts_from_axis_angle(m, axis[i])));
    }
  }
}

TEST(CliFk, EncoderCountsRoundToNearest) {
  // 10 deg on axis 1: 10/360 * 20533.33 = 570.37 counts.
  const CliRun r = run_tendril({"fk", "10", "90", "-90", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["counts"], nlohmann::json::array({570, 0, 0}));
}

// Negative numbers are values, not options, wherever they stand.
TEST(CliFk, NegativePositionals) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"fk", "0", "90", "-90"},
           {"fk", "-10", "90", "-90"},
           {"fk", "-.5", "90", "-90"},
           {"fk", "-0", "90", "-90"},
           {"fk", "-1e1", "90", "-90"},
           {"fk", "--json", "-10", "90", "-90"},
           {"fk", "-10", "90", "-90", "--json"},
           {"fk", "-10", "120", "-60", "-60"},
       }) {
    const CliRun r = run_tendril(args);
    EXPECT_EQ(r.exit_code, 0) << args[1] << ": " << r.err;
    EXPECT_EQ(r.err, "");
  }
  const nlohmann::json j = run_tendril({"fk", "-.5", "90", "-90", "--json"}).json();
  EXPECT_NEAR(j["theta_deg"][0].get<double>(), -0.5, 1e-12);
  EXPECT_NEAR(j["y_mm"].get<double>(), 475.0 * std::sin(-0.5 * k_rad), 1e-9);
}

TEST(CliFk, FourthAngleMustMatchTheParallelogram) {
  // theta4 = theta_end - theta2 - theta3 = 0 - 120 + 60 = -60.
  EXPECT_EQ(run_tendril({"fk", "0", "120", "-60", "-60"}).exit_code, 0);
  EXPECT_EQ(run_tendril({"fk", "0", "120", "-60", "-60.0000005"}).exit_code, 0);
  const CliRun r = run_tendril({"fk", "0", "120", "-60", "-50"});
  expect_error(r, 101, "constraint_violated", 1, {"theta4 = -50 deg", "= -60 deg", "1e-06 deg"});
  const nlohmann::json e =
      expect_json_error({"fk", "0", "120", "-60", "-50"}, 101, "constraint_violated", 1);
  EXPECT_EQ(e["details"]["joint"], 4);
  EXPECT_DOUBLE_EQ(e["details"]["value_deg"].get<double>(), -50.0);
  EXPECT_DOUBLE_EQ(e["details"]["expected_deg"].get<double>(), -60.0);
  expect_error(run_tendril({"fk", "0", "120", "-60", "-60.00001"}), 101, "constraint_violated", 1);
}

TEST(CliFk, JointOutsideItsRange) {
  expect_error(run_tendril({"fk", "0", "150", "-90"}), 201, "joint_limit", 2,
               {"joint 2", "theta2", "150 deg", "[35, 145] deg"});
  expect_error(run_tendril({"fk", "50", "90", "-90"}), 201, "joint_limit", 2,
               {"joint 1", "theta1", "50 deg", "[-45, 45] deg"});
  expect_error(run_tendril({"fk", "0", "90", "-30"}), 201, "joint_limit", 2,
               {"joint 3", "theta3", "-30 deg", "[-145, -35] deg"});
  const nlohmann::json e = expect_json_error({"fk", "0", "150", "-90"}, 201, "joint_limit", 2);
  EXPECT_EQ(e["details"]["joint"], 2);
  EXPECT_DOUBLE_EQ(e["details"]["value_deg"].get<double>(), 150.0);
  EXPECT_DOUBLE_EQ(e["details"]["min_deg"].get<double>(), 35.0);
  EXPECT_DOUBLE_EQ(e["details"]["max_deg"].get<double>(), 145.0);
  // On the limit is inside.
  EXPECT_EQ(run_tendril({"fk", "45", "145", "-35"}).exit_code, 0);
  EXPECT_EQ(run_tendril({"fk", "-45", "35", "-145"}).exit_code, 0);
}

TEST(CliFk, NoLimitsComputesWithOneWarning) {
  const CliRun r = run_tendril({"fk", "0", "150", "-90", "--no-limits"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("tendril: warning: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("joint 2 (theta2, shoulder) = 150 deg"), std::string::npos);
  const CliRun rj = run_tendril({"fk", "0", "150", "-90", "--no-limits", "--json"});
  ASSERT_EQ(rj.exit_code, 0);
  const nlohmann::json j = rj.json();
  EXPECT_FALSE(j["within_limits"].get<bool>());
  ASSERT_EQ(j["warnings"].size(), 1u);
  // x = L2 cos 150 + L3 cos 60 + L4 = -259.81 + 150 + 175.
  EXPECT_NEAR(j["x_mm"].get<double>(), 300 * std::cos(150 * k_rad) + 150 + 175, 1e-9);
  // Beyond a turn is a typo even with --no-limits.
  expect_error(run_tendril({"fk", "0", "1000", "-90", "--no-limits"}), 100, "invalid_argument", 1,
               {"theta2", "1000"});
}

TEST(CliFk, WrongNumberOfAngles) {
  expect_error(run_tendril({"fk"}), 100, "invalid_argument", 1, {"3 joint angles", "got 0"});
  expect_error(run_tendril({"fk", "0", "90"}), 100, "invalid_argument", 1, {"got 2"});
  expect_error(run_tendril({"fk", "0", "90", "-90", "0", "1"}), 100, "invalid_argument", 1,
               {"got 5"});
  expect_json_error({"fk", "0", "90"}, 100, "invalid_argument", 1);
}

TEST(CliFk, ValuesThatAreNotNumbers) {
  expect_error(run_tendril({"fk", "abc", "90", "-90"}), 100, "invalid_argument", 1,
               {"theta1", "'abc'", "not a number"});
  expect_error(run_tendril({"fk", "0", "1e999", "-90"}), 100, "invalid_argument", 1,
               {"theta2", "'1e999'"});
  expect_error(run_tendril({"fk", "0", "90", "nan"}), 100, "invalid_argument", 1,
               {"theta3", "'nan'", "not a finite number"});
  expect_error(run_tendril({"fk", "0", "90", "-nan"}), 100, "invalid_argument", 1, {"'-nan'"});
  expect_error(run_tendril({"fk", "inf", "90", "-90"}), 100, "invalid_argument", 1, {"'inf'"});
  expect_error(run_tendril({"fk", "-inf", "90", "-90"}), 100, "invalid_argument", 1, {"'-inf'"});
  expect_error(run_tendril({"fk", "12deg", "90", "-90"}), 100, "invalid_argument", 1, {"'12deg'"});
  expect_error(run_tendril({"fk", "", "90", "-90"}), 100, "invalid_argument", 1, {"theta1"});
  expect_error(run_tendril({"fk", "0", "90", "-90", "x"}), 100, "invalid_argument", 1,
               {"theta4", "'x'"});
  expect_json_error({"fk", "abc", "90", "-90"}, 100, "invalid_argument", 1);
}

TEST(CliFk, ModelFileChangesTheResult) {
  const TempFile longer(replaced(builtin_model_yaml(), "l4_mm: 175", "l4_mm: 200"));
  const CliRun r = run_tendril({"fk", "0", "90", "-90", "--model", longer.path(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_NEAR(j["x_mm"].get<double>(), 500.0, 1e-9);
  EXPECT_NEAR(j["z_mm"].get<double>(), 600.0, 1e-9);
  EXPECT_EQ(j["model"], longer.path());
}

}  // namespace
}  // namespace tendril::cli_test
