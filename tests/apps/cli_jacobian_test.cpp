// `tendril jacobian`: the Jacobian, its determinant, singularities, rates and torques.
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

std::string str(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

// Determinant of a 4x4 matrix given as JSON rows, by cofactor expansion.
double det3(const double a[3][3]) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

double det4(const nlohmann::json& m) {
  double d = 0;
  for (int c = 0; c < 4; ++c) {
    double minor[3][3];
    for (int r = 1; r < 4; ++r)
      for (int k = 0, mc = 0; k < 4; ++k)
        if (k != c) minor[r - 1][mc++] = m[r][k].get<double>();
    d += (c % 2 ? -1.0 : 1.0) * m[0][c].get<double>() * det3(minor);
  }
  return d;
}

TEST(CliJacobian, CanonicalPosture) {
  const CliRun r = run_tendril({"jacobian", "0", "90", "-90", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.jacobian/1");
  EXPECT_EQ(j["jacobian_row_units"],
            nlohmann::json::array({"mm/rad", "mm/rad", "mm/rad", "rad/rad"}));
  // Eq. 12 at (0, 90, -90, 0) with L = 300, 300, 300, 175 mm.
  const double expected[4][4] = {{0, -300, 0, 0}, {475, 0, 0, 0}, {0, 475, 475, 175}, {0, 1, 1, 1}};
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col)
      EXPECT_NEAR(j["jacobian"][row][col].get<double>(), expected[row][col], 1e-9)
          << row << "," << col;
  // det J = -L2 L3 sin(theta3) R = 300 * 300 * 475 mm^3.
  EXPECT_NEAR(j["determinant_mm3"].get<double>(), 300.0 * 300.0 * 475.0, 1e-3);
  EXPECT_NEAR(j["determinant_m3"].get<double>(), 0.3 * 0.3 * 0.475, 1e-12);
  EXPECT_FALSE(j["singularity"]["singular"].get<bool>());
  EXPECT_NEAR(j["singularity"]["sin_theta3"].get<double>(), -1.0, 1e-12);
  EXPECT_NEAR(j["singularity"]["axis_distance_mm"].get<double>(), 475.0, 1e-9);
  EXPECT_FALSE(j.contains("velocity"));
  EXPECT_FALSE(j.contains("force"));

  const CliRun t = run_tendril({"jacobian", "0", "90", "-90"});
  EXPECT_NE(t.out.find("mm/rad"), std::string::npos);
  EXPECT_NE(t.out.find("mm^3"), std::string::npos);
  EXPECT_NE(t.out.find("m^3"), std::string::npos);
}

// The closed-form determinant agrees with the matrix printed, anywhere in the ranges.
TEST(CliJacobian, DeterminantMatchesTheMatrix) {
  const double postures[][3] = {{-30, 40, -140}, {44, 144, -36}, {12.25, 70, -100}};
  for (const auto& p : postures) {
    const nlohmann::json j =
        run_tendril({"jacobian", str(p[0]), str(p[1]), str(p[2]), "--json"}).json();
    const double d = det4(j["jacobian"]);
    EXPECT_NEAR(j["determinant_mm3"].get<double>(), d, 1e-6 * std::fabs(d));
    EXPECT_NEAR(j["determinant_m3"].get<double>() * 1e9, d, 1e-6 * std::fabs(d));
  }
}

TEST(CliJacobian, VelocityGivesJointAndAxisRates) {
  const CliRun r =
      run_tendril({"jacobian", "12.25", "70", "-100", "--velocity", "10", "-20", "5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  const nlohmann::json& v = j["velocity"];
  const double want[4] = {10, -20, 5, 0};
  // J (mm/rad) * qd (rad/s) reproduces the endpoint velocity (mm/s) and a zero end-link rate.
  for (int row = 0; row < 4; ++row) {
    double s = 0;
    for (int c = 0; c < 4; ++c)
      s += j["jacobian"][row][c].get<double>() * v["joint_rad_s"][c].get<double>();
    EXPECT_NEAR(s, want[row], 1e-8) << row;
  }
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(v["joint_deg_s"][i].get<double>(), v["joint_rad_s"][i].get<double>() / k_rad, 1e-9);
  const double qd1 = v["joint_rad_s"][0], qd2 = v["joint_rad_s"][1], qd3 = v["joint_rad_s"][2];
  EXPECT_NEAR(v["axis_rad_s"][0].get<double>(), qd1, 1e-12);
  EXPECT_NEAR(v["axis_rad_s"][1].get<double>(), qd2, 1e-12);
  EXPECT_NEAR(v["axis_rad_s"][2].get<double>(), qd2 + qd3, 1e-12);
  const auto m = worm3dof::default_model<double>();
  EXPECT_NEAR(v["max_axis_speed_rad_s"].get<double>(), worm3dof::max_axis_speed_rad_s(m), 1e-9);
  EXPECT_EQ(v["over_limit"], nlohmann::json::array({false, false, false}));
  EXPECT_TRUE(v["within_limits"].get<bool>());
}

TEST(CliJacobian, AxisOverItsSpeedLimitIsMarked) {
  // 1 m/s forward at the canonical posture needs axis 2 at 3.33 rad/s, above 1.76 rad/s.
  const CliRun r =
      run_tendril({"jacobian", "0", "90", "-90", "--velocity", "1000", "0", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json v = r.json()["velocity"];
  EXPECT_EQ(v["over_limit"], nlohmann::json::array({false, true, false}));
  EXPECT_FALSE(v["within_limits"].get<bool>());
  EXPECT_NEAR(v["axis_rad_s"][1].get<double>(), -1000.0 / 300.0, 1e-9);
  const CliRun t = run_tendril({"jacobian", "0", "90", "-90", "--velocity", "1000", "0", "0"});
  EXPECT_NE(t.out.find("OVER THE LIMIT: A2"), std::string::npos) << t.out;
}

TEST(CliJacobian, NegativeVelocityValues) {
  const CliRun r = run_tendril({"jacobian", "0", "90", "-90", "--velocity", "-10", "-.5", "-1e1",
                                "--end-rate", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["velocity"]["endpoint_mm_s"], nlohmann::json::array({-10.0, -0.5, -10.0}));
}

TEST(CliJacobian, EndRateWarns) {
  const CliRun r = run_tendril(
      {"jacobian", "0", "90", "-90", "--velocity", "0", "0", "0", "--end-rate", "-5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u);
  EXPECT_EQ(r.err.rfind("tendril: warning: --end-rate -5 deg/s", 0), 0u) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["warnings"].size(), 1u);
  double sum = 0;
  for (int i = 1; i < 4; ++i) sum += j["velocity"]["joint_deg_s"][i].get<double>();
  EXPECT_NEAR(sum, -5.0, 1e-9);  // the theta_end row of J
}

TEST(CliJacobian, ForceGivesJointAndAxisTorques) {
  const CliRun r =
      run_tendril({"jacobian", "-30", "40", "-140", "--force", "3", "-4", "10", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  const nlohmann::json& f = j["force"];
  const double force[3] = {3, -4, 10};
  double tau[4];
  for (int c = 0; c < 4; ++c) {
    tau[c] = 0;
    for (int row = 0; row < 3; ++row)  // J^T f with J's rows in metres per radian
      tau[c] += j["jacobian"][row][c].get<double>() * 1e-3 * force[row];
    EXPECT_NEAR(f["joint_torque_nm"][c].get<double>(), tau[c], 1e-9) << c;
  }
  EXPECT_NEAR(f["axis_torque_nm"][0].get<double>(), tau[0], 1e-9);
  EXPECT_NEAR(f["axis_torque_nm"][1].get<double>(), tau[1] - tau[2], 1e-9);
  EXPECT_NEAR(f["axis_torque_nm"][2].get<double>(), tau[2] - tau[3], 1e-9);
  EXPECT_NEAR(f["max_axis_torque_nm"].get<double>(), 5.0 * 40.0 / 24.0, 1e-9);

  // 30 N down at the canonical posture: axis 3 needs 9 N m, above 8.33 N m.
  const nlohmann::json o =
      run_tendril({"jacobian", "0", "90", "-90", "--force", "0", "0", "-30", "--json"})
          .json()["force"];
  EXPECT_EQ(o["over_limit"], nlohmann::json::array({false, false, true}));
  EXPECT_NEAR(o["axis_torque_nm"][2].get<double>(), -9.0, 1e-9);
}

TEST(CliJacobian, SingularElbowWithVelocityFails) {
  // theta3 = 0 (only with --no-limits): the elbow is straight.
  const CliRun ok = run_tendril({"jacobian", "0", "90", "0", "--no-limits", "--json"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const nlohmann::json s = ok.json()["singularity"];
  EXPECT_TRUE(s["singular"].get<bool>());
  EXPECT_TRUE(s["elbow_straight"].get<bool>());
  const std::vector<std::string> args = {"jacobian",   "0", "90", "0", "--no-limits",
                                         "--velocity", "1", "0",  "0"};
  // A failure prints its error line only, without the --no-limits warning.
  expect_error(run_tendril(args), 202, "singular", 2, {"sin theta3 = 0", "(0, 90, 0, -90) deg"});
  expect_json_error(args, 202, "singular", 2);
}

TEST(CliJacobian, SingularOnTheBaseAxis) {
  // Within the ranges the endpoint can sit over the base axis: R = 0 at theta2 = 135 deg.
  const double t2 = 135.0;
  const double t23 = std::acos((-175.0 - 300.0 * std::cos(t2 * k_rad)) / 300.0) / k_rad;
  const std::vector<std::string> angles = {"0", str(t2), str(t23 - t2)};
  std::vector<std::string> args = {"jacobian"};
  args.insert(args.end(), angles.begin(), angles.end());
  const CliRun ok = run_tendril({"jacobian", angles[0], angles[1], angles[2], "--json"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const nlohmann::json s = ok.json()["singularity"];
  EXPECT_TRUE(s["on_base_axis"].get<bool>());
  EXPECT_FALSE(s["elbow_straight"].get<bool>());
  EXPECT_LT(s["axis_distance_mm"].get<double>(), 1e-6);
  args.insert(args.end(), {"--velocity", "0", "0", "1"});
  expect_error(run_tendril(args), 202, "singular", 2, {"base axis", "theta = (0, 135"});
  const nlohmann::json e = expect_json_error(args, 202, "singular", 2);
  EXPECT_TRUE(e["details"]["on_base_axis"].get<bool>());
  // Torques need no inverse: --force still works there.
  EXPECT_EQ(run_tendril({"jacobian", angles[0], angles[1], angles[2], "--force", "0", "0", "1"})
                .exit_code,
            0);
}

TEST(CliJacobian, BadInput) {
  expect_error(run_tendril({"jacobian", "0", "90"}), 100, "invalid_argument", 1,
               {"jacobian takes 3 joint angles"});
  expect_error(run_tendril({"jacobian", "0", "150", "-90"}), 201, "joint_limit", 2,
               {"joint 2", "150 deg", "[35, 145] deg"});
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "7"}), 101, "constraint_violated", 1,
               {"theta4 = 7 deg"});
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "--velocity", "1", "0"}), 100,
               "invalid_argument", 1, {"--velocity"});
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "--velocity", "1", "abc", "0"}), 100,
               "invalid_argument", 1, {"--velocity VY", "'abc'"});
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "--force", "1", "0", "-inf"}), 100,
               "invalid_argument", 1, {"--force FZ", "'-inf'"});
  expect_error(run_tendril({"jacobian", "0", "90", "-90", "--end-rate", "5"}), 100,
               "invalid_argument", 1, {"--end-rate", "--velocity"});
  expect_error(
      run_tendril({"jacobian", "0", "90", "-90", "--velocity", "1", "0", "0", "--end-rate", "x"}),
      100, "invalid_argument", 1, {"--end-rate", "'x'"});
}

}  // namespace
}  // namespace tendril::cli_test
