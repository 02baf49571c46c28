// `tendril info`: everything it prints is computed from the model in use.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_runner.hpp"

namespace tendril::cli_test {
namespace {

constexpr double k_pi = 3.14159265358979323846;

TEST(CliInfo, BuiltInModel) {
  const CliRun r = run_tendril({"info", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["schema"], "tendril.info/1");
  EXPECT_EQ(j["arm"], "worm3dof");
  EXPECT_EQ(j["links_mm"], nlohmann::json::array({300.0, 300.0, 300.0, 175.0}));
  EXPECT_DOUBLE_EQ(j["theta_end_deg"].get<double>(), 0.0);
  const double ranges[4][2] = {{-45, 45}, {35, 145}, {-145, -35}, {-110, 110}};
  ASSERT_EQ(j["joints"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(j["joints"][i]["joint"], i + 1);
    EXPECT_EQ(j["joints"][i]["actuated"].get<bool>(), i < 3);
    EXPECT_NEAR(j["joints"][i]["min_deg"].get<double>(), ranges[i][0], 1e-9);
    EXPECT_NEAR(j["joints"][i]["max_deg"].get<double>(), ranges[i][1], 1e-9);
  }
  const nlohmann::json& c = j["canonical"];
  EXPECT_EQ(c["theta_deg"], nlohmann::json::array({0.0, 90.0, -90.0, 0.0}));
  EXPECT_NEAR(c["x_mm"].get<double>(), 475.0, 1e-9);
  EXPECT_NEAR(c["z_mm"].get<double>(), 600.0, 1e-9);

  // Section 2.5: 11 pulses x 280 x 4 edges; belts 40/24; eqs. 1 and 2.
  const nlohmann::json& d = j["drive"];
  EXPECT_NEAR(d["belt_ratio"].get<double>(), 40.0 / 24.0, 1e-9);
  EXPECT_NEAR(d["counts_per_gearmotor_rev"].get<double>(), 12320.0, 1e-9);
  EXPECT_NEAR(d["counts_per_axis_rev"].get<double>(), 12320.0 * 40.0 / 24.0, 1e-6);
  EXPECT_NEAR(d["deg_per_count"].get<double>(), 360.0 / (12320.0 * 40.0 / 24.0), 1e-12);
  EXPECT_NEAR(d["max_axis_speed_rad_s"].get<double>(), 28.0 * 24.0 / 40.0 * 2 * k_pi / 60, 1e-9);
  EXPECT_NEAR(d["max_axis_speed_deg_s"].get<double>(), 28.0 * 24.0 / 40.0 * 6.0, 1e-9);
  EXPECT_NEAR(d["max_axis_torque_nm"].get<double>(), 5.0 * 40.0 / 24.0, 1e-9);
  EXPECT_NEAR(d["gearmotor_no_load_rpm"].get<double>(), 28.0, 1e-9);
}

TEST(CliInfo, TextNamesItsUnits) {
  const CliRun r = run_tendril({"info"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s :
       {"links L1 L2 L3 L4               300.000    300.000    300.000    175.000  mm",
        "theta4 (passive end link)", "-110.000", "rad/s", "deg/s", "N m", "20533.333", "12320.000",
        "1.666667", "8.3333"})
    EXPECT_NE(r.out.find(s), std::string::npos) << "'" << s << "' not in:\n" << r.out;
}

TEST(CliInfo, FollowsTheModelFile) {
  std::string yaml =
      replaced(builtin_model_yaml(), "joint_pulley_teeth: 40", "joint_pulley_teeth: 48");
  yaml = replaced(yaml, "encoder_edges_per_pulse: 4", "encoder_edges_per_pulse: 1");
  const TempFile f(yaml);
  const CliRun r = run_tendril({"info", "--model", f.path(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json d = r.json()["drive"];
  EXPECT_NEAR(d["belt_ratio"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(d["counts_per_gearmotor_rev"].get<double>(), 3080.0, 1e-9);
  EXPECT_NEAR(d["counts_per_axis_rev"].get<double>(), 6160.0, 1e-9);
  EXPECT_NEAR(d["max_axis_torque_nm"].get<double>(), 10.0, 1e-12);
}

}  // namespace
}  // namespace tendril::cli_test
