// models/worm3dof.yaml is the single source of the arm's numbers: the core's constants must
// equal it, and the loader must name what is wrong with a bad file.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <string>

#include "tendril/arms/worm3dof_model.hpp"
#include "model_file_testing.hpp"
#include "tendril/host/model_file.hpp"

namespace tendril::host {
namespace {

const std::string k_file = std::string(TENDRIL_MODELS_DIR) + "/worm3dof.yaml";

void expect_equal(const worm3dof::Model<double>& a, const worm3dof::Model<double>& b) {
  const double tol = 1e-12;
  EXPECT_NEAR(a.l1_m, b.l1_m, tol);
  EXPECT_NEAR(a.l2_m, b.l2_m, tol);
  EXPECT_NEAR(a.l3_m, b.l3_m, tol);
  EXPECT_NEAR(a.l4_m, b.l4_m, tol);
  EXPECT_NEAR(a.theta_end_rad, b.theta_end_rad, tol);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.joint_rad[i].min, b.joint_rad[i].min, tol) << "joint " << i + 1;
    EXPECT_NEAR(a.joint_rad[i].max, b.joint_rad[i].max, tol) << "joint " << i + 1;
    EXPECT_NEAR(a.canonical_rad[i], b.canonical_rad[i], tol);
  }
  EXPECT_NEAR(a.drive.supply_v, b.drive.supply_v, tol);
  EXPECT_NEAR(a.drive.max_current_a, b.drive.max_current_a, tol);
  EXPECT_NEAR(a.drive.gearmotor_no_load_speed_rad_s, b.drive.gearmotor_no_load_speed_rad_s, tol);
  EXPECT_NEAR(a.drive.gearmotor_rated_torque_nm, b.drive.gearmotor_rated_torque_nm, tol);
  EXPECT_NEAR(a.drive.worm_ratio, b.drive.worm_ratio, tol);
  EXPECT_NEAR(a.drive.motor_pulley_teeth, b.drive.motor_pulley_teeth, tol);
  EXPECT_NEAR(a.drive.joint_pulley_teeth, b.drive.joint_pulley_teeth, tol);
  EXPECT_NEAR(a.drive.encoder_pulses_per_motor_rev, b.drive.encoder_pulses_per_motor_rev, tol);
  EXPECT_NEAR(a.drive.encoder_edges_per_pulse, b.drive.encoder_edges_per_pulse, tol);
  EXPECT_NEAR(a.motion.axis_accel_rad_s2, b.motion.axis_accel_rad_s2, tol);
  EXPECT_NEAR(a.motion.axis_jerk_rad_s3, b.motion.axis_jerk_rad_s3, tol);
  EXPECT_NEAR(a.motion.path_accel_m_s2, b.motion.path_accel_m_s2, tol);
  EXPECT_NEAR(a.motion.path_jerk_m_s3, b.motion.path_jerk_m_s3, tol);
  EXPECT_NEAR(a.motion.reduced_speed_m_s, b.motion.reduced_speed_m_s, tol);
}

TEST(ModelFile, CoreConstantsEqualTheYamlFile) {
  expect_equal(load_worm3dof_file(k_file), worm3dof::default_model<double>());
}

TEST(ModelFile, BuiltInModelIsTheFileInTheSourceTree) {
  std::ifstream in(k_file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(std::string(builtin_model_text("worm3dof")), text);
  expect_equal(builtin_worm3dof(), worm3dof::default_model<double>());
}

TEST(ModelFile, FloatConstantsEqualTheDoubleOnes) {
  const auto d = worm3dof::default_model<double>();
  const auto f = worm3dof::default_model<float>();
  EXPECT_FLOAT_EQ(f.l4_m, static_cast<float>(d.l4_m));
  EXPECT_FLOAT_EQ(f.joint_rad[1].max, static_cast<float>(d.joint_rad[1].max));
  EXPECT_FLOAT_EQ(f.drive.gearmotor_no_load_speed_rad_s,
                  static_cast<float>(d.drive.gearmotor_no_load_speed_rad_s));
}

// Every number in the file reaches the model: a key added to the YAML without a matching
// constant in the core fails here.
TEST(ModelFile, EveryKeyInTheFileIsKnown) {
  const std::set<std::string> known = {
      "name", "description", "links", "links.l1_mm", "links.l2_mm", "links.l3_mm",
      "links.l4_mm", "end_angle_deg", "joints", "joints[].name", "joints[].min_deg",
      "joints[].max_deg", "canonical_deg", "drive", "drive.supply_v", "drive.max_current_a",
      "drive.gearmotor_no_load_rpm", "drive.gearmotor_rated_torque_nm", "drive.worm_ratio",
      "drive.motor_pulley_teeth", "drive.joint_pulley_teeth",
      "drive.encoder_pulses_per_motor_rev", "drive.encoder_edges_per_pulse", "motion",
      "motion.axis_accel_deg_s2", "motion.axis_jerk_deg_s3", "motion.path_accel_mm_s2",
      "motion.path_jerk_mm_s3", "motion.reduced_speed_mm_s"};
  std::set<std::string> seen;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                       const std::string& path) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string key = (path.empty() ? "" : path + ".") + kv.first.as<std::string>();
        seen.insert(key);
        walk(kv.second, key);
      }
    } else if (n.IsSequence()) {
      for (const auto& e : n)
        if (e.IsMap()) walk(e, path + "[]");
    }
  };
  walk(YAML::LoadFile(k_file), "");
  for (const auto& k : seen) EXPECT_TRUE(known.count(k)) << "unknown key in the model: " << k;
  for (const auto& k : known) EXPECT_TRUE(seen.count(k)) << "missing key in the model: " << k;
}

TEST(ModelFile, Theta4RangeIsTable1sDerivedRow) {
  const auto r = worm3dof::theta4_range(builtin_worm3dof());
  EXPECT_NEAR(r.min * 180 / std::numbers::pi, -110.0, 1e-9);
  EXPECT_NEAR(r.max * 180 / std::numbers::pi, 110.0, 1e-9);
}

std::string edited(const std::string& from, const std::string& to) {
  return test::edited_model("worm3dof", from, to);
}

void expect_error(const std::string& text, const std::string& needle) {
  test::expect_model_error([](const std::string& t, const std::string& o) { return parse_worm3dof(t, o); },
                           text, needle);
}

TEST(ModelFile, BadFilesNameTheKey) {
  expect_error(edited("l2_mm: 300", "l2_mm: -300"), "links.l2_mm");
  expect_error(edited("l3_mm: 300", "l3_mm: long"), "links.l3_mm");
  expect_error(edited("  l4_mm: 175", "  l5_mm: 175"), "links.l4_mm");
  expect_error(edited("max_deg: 145", "max_deg: 20"), "joints[1]");
  expect_error(edited("encoder_edges_per_pulse: 4", "encoder_edges_per_pulse: 3"),
               "drive.encoder_edges_per_pulse");
  expect_error(edited("name: worm3dof", "name: lingxtend"), "name");
  expect_error(edited("canonical_deg: [0, 90, -90]", "canonical_deg: [0, 90]"), "canonical_deg");
  expect_error("links: [unclosed", "not valid YAML");
}

TEST(ModelFile, UnknownArmAndMissingFile) {
  EXPECT_THROW(builtin_model_text("scara"), ModelError);
  EXPECT_THROW(load_worm3dof_file("/nonexistent/arm.yaml"), ModelError);
  EXPECT_THROW(load_worm3dof_file(TENDRIL_MODELS_DIR), ModelError);  // a directory
  const auto names = builtin_arm_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "worm3dof"), names.end());
}

}  // namespace
}  // namespace tendril::host
