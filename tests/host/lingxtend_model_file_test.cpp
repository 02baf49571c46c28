// models/lingxtend.yaml is the single source of the LingXtend arm's numbers: the core's
// constants must equal it, every key must reach the model, and the loader must name what is
// wrong with a bad file.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <set>
#include <string>

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "model_file_testing.hpp"
#include "tendril/host/model_file.hpp"

namespace tendril::host {
namespace {

const std::string k_file = std::string(TENDRIL_MODELS_DIR) + "/lingxtend.yaml";

void expect_equal(const lingxtend::Model<double>& a, const lingxtend::Model<double>& b) {
  const double tol = 1e-12;
  EXPECT_NEAR(a.rail_length_m, b.rail_length_m, tol);
  EXPECT_NEAR(a.slider_length_m, b.slider_length_m, tol);
  EXPECT_NEAR(a.min_gap_m, b.min_gap_m, tol);
  EXPECT_NEAR(a.link_m, b.link_m, tol);
  EXPECT_NEAR(a.gear_distance_m, b.gear_distance_m, tol);
  EXPECT_NEAR(a.pivot_height_m, b.pivot_height_m, tol);
  EXPECT_NEAR(a.apex_height_m, b.apex_height_m, tol);
  EXPECT_NEAR(a.apex_lateral_m, b.apex_lateral_m, tol);
  EXPECT_NEAR(a.min_link_elevation_rad, b.min_link_elevation_rad, tol);
  EXPECT_NEAR(a.d2_m, b.d2_m, tol);
  EXPECT_NEAR(a.d3_m, b.d3_m, tol);
  EXPECT_NEAR(a.d4_m, b.d4_m, tol);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(a.joint_rad[i].min, b.joint_rad[i].min, tol) << "theta" << i + 1;
    EXPECT_NEAR(a.joint_rad[i].max, b.joint_rad[i].max, tol) << "theta" << i + 1;
  }
  EXPECT_NEAR(a.motion.slider_speed_m_s, b.motion.slider_speed_m_s, tol);
  EXPECT_NEAR(a.motion.slider_accel_m_s2, b.motion.slider_accel_m_s2, tol);
  EXPECT_NEAR(a.motion.slider_jerk_m_s3, b.motion.slider_jerk_m_s3, tol);
  EXPECT_NEAR(a.motion.joint_speed_rad_s, b.motion.joint_speed_rad_s, tol);
  EXPECT_NEAR(a.motion.joint_accel_rad_s2, b.motion.joint_accel_rad_s2, tol);
  EXPECT_NEAR(a.motion.joint_jerk_rad_s3, b.motion.joint_jerk_rad_s3, tol);
}

TEST(LingxtendModelFile, CoreConstantsEqualTheYamlFile) {
  expect_equal(load_lingxtend_file(k_file), lingxtend::default_model<double>());
}

TEST(LingxtendModelFile, BuiltInModelIsTheFileInTheSourceTree) {
  std::ifstream in(k_file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(std::string(builtin_model_text("lingxtend")), text);
  expect_equal(builtin_lingxtend(), lingxtend::default_model<double>());
  const auto names = builtin_arm_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "lingxtend"), names.end());
}

// The paper's one speed figure (Table III, 1.5 m/s) is the sliders' limit, in the file and in
// the core.
TEST(LingxtendModelFile, SliderSpeedIsThePapersSpeed) {
  EXPECT_NEAR(load_lingxtend_file(k_file).motion.slider_speed_m_s, 1.5, 1e-12);
  EXPECT_EQ(lingxtend::default_model<double>().motion.slider_speed_m_s, 1.5);
}

TEST(LingxtendModelFile, FloatConstantsEqualTheDoubleOnes) {
  const auto d = lingxtend::default_model<double>();
  const auto f = lingxtend::default_model<float>();
  EXPECT_FLOAT_EQ(f.rail_length_m, static_cast<float>(d.rail_length_m));
  EXPECT_FLOAT_EQ(f.apex_lateral_m, static_cast<float>(d.apex_lateral_m));
  EXPECT_FLOAT_EQ(f.min_link_elevation_rad, static_cast<float>(d.min_link_elevation_rad));
  EXPECT_FLOAT_EQ(f.joint_rad[1].max, static_cast<float>(d.joint_rad[1].max));
}

// Every number in the file reaches the model: a key added to the YAML without a matching
// constant in the core fails here.
TEST(LingxtendModelFile, EveryKeyInTheFileIsKnown) {
  const std::set<std::string> known = {"name",
                                       "description",
                                       "rail",
                                       "rail.length_mm",
                                       "rail.slider_length_mm",
                                       "rail.min_gap_mm",
                                       "linkage",
                                       "linkage.link_mm",
                                       "linkage.gear_distance_mm",
                                       "linkage.pivot_height_mm",
                                       "linkage.apex_height_mm",
                                       "linkage.apex_lateral_mm",
                                       "linkage.min_link_elevation_deg",
                                       "serial",
                                       "serial.d2_mm",
                                       "serial.d3_mm",
                                       "serial.d4_mm",
                                       "joints",
                                       "joints[].name",
                                       "joints[].min_deg",
                                       "joints[].max_deg",
                                       "motion",
                                       "motion.slider_speed_mm_s",
                                       "motion.slider_accel_mm_s2",
                                       "motion.slider_jerk_mm_s3",
                                       "motion.joint_speed_deg_s",
                                       "motion.joint_accel_deg_s2",
                                       "motion.joint_jerk_deg_s3"};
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

// The figures the offsets were chosen for (docs/kinematics.md), from the file's numbers.
TEST(LingxtendModelFile, TheFileMeetsThePapersGeometry) {
  const auto m = builtin_lingxtend();
  EXPECT_NEAR(lingxtend::slider1_travel(m, lingxtend::min_span(m)).max, 0.800, 1e-12);
  EXPECT_NEAR(lingxtend::max_horizontal_radius(m), 0.574, 1e-12);
  const auto z = lingxtend::apex_height_range(m);
  EXPECT_NEAR(z.max - z.min, 0.269, 0.5e-3);
  EXPECT_NEAR(m.d2_m + m.d3_m, 0.305, 1e-12);
}

std::string edited(const std::string& from, const std::string& to) {
  return test::edited_model("lingxtend", from, to);
}

void expect_error(const std::string& text, const std::string& needle) {
  test::expect_model_error([](const std::string& t, const std::string& o) { return parse_lingxtend(t, o); },
                           text, needle);
}

TEST(LingxtendModelFile, BadFilesNameTheKey) {
  expect_error(edited("link_mm: 393", "link_mm: -393"), "linkage.link_mm");
  expect_error(edited("d3_mm: 145", "d3_mm: long"), "serial.d3_mm");
  expect_error(edited("  d4_mm: 118", "  d5_mm: 118"), "serial.d4_mm");
  expect_error(edited("min_gap_mm: 20", "min_gap_mm: -5"), "rail.min_gap_mm");
  expect_error(edited("min_link_elevation_deg: 17.2", "min_link_elevation_deg: 95"),
               "linkage.min_link_elevation_deg");
  expect_error(edited("max_deg: 150", "max_deg: -160"), "joints[1]");
  expect_error(edited("min_deg: -150", "min_deg: -200"), "joints[1]");
  expect_error(edited("- name: theta3", "- name: pitch"), "joints[2].name");
  expect_error(edited("name: lingxtend", "name: worm3dof"), "name");
  expect_error(edited("gear_distance_mm: 60", "gear_distance_mm: 300"), "rail.min_gap_mm");
  expect_error(edited("length_mm: 1212", "length_mm: 400"), "rail.length_mm");
  expect_error(edited("slider_speed_mm_s: 1500", "slider_speed_mm_s: 0"),
               "motion.slider_speed_mm_s");
  expect_error(edited("joint_jerk_deg_s3: 7200", "joint_jerk: 7200"), "motion.joint_jerk_deg_s3");
  expect_error("rail: [unclosed", "not valid YAML");
}

TEST(LingxtendModelFile, MissingFileIsAnError) {
  EXPECT_THROW(load_lingxtend_file("/nonexistent/arm.yaml"), ModelError);
  EXPECT_THROW(parse_lingxtend(std::string(builtin_model_text("worm3dof")), "worm"), ModelError);
}

}  // namespace
}  // namespace tendril::host
