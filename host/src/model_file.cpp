#include "tendril/host/model_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "embedded_models.hpp"

namespace tendril::host {

namespace {

constexpr double k_deg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw ModelError(origin + ": " + key + ": " + what);
}

YAML::Node child(const YAML::Node& parent, const std::string& origin, const std::string& path,
                 const std::string& key) {
  const std::string full = path.empty() ? key : path + "." + key;
  if (!parent.IsMap()) fail(origin, path.empty() ? "(top level)" : path, "expected a mapping");
  YAML::Node n = parent[key];
  if (!n) fail(origin, full, "missing");
  return n;
}

double number(const YAML::Node& parent, const std::string& origin, const std::string& path,
              const std::string& key) {
  const std::string full = path.empty() ? key : path + "." + key;
  YAML::Node n = child(parent, origin, path, key);
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(origin, full, "expected a number");
  }
  if (!std::isfinite(v)) fail(origin, full, "must be finite");
  return v;
}

double positive(const YAML::Node& parent, const std::string& origin, const std::string& path,
                const std::string& key) {
  const double v = number(parent, origin, path, key);
  const std::string full = path.empty() ? key : path + "." + key;
  if (!(v > 0)) fail(origin, full, "must be greater than 0 (is " + std::to_string(v) + ")");
  return v;
}

// Parses the text and checks that it is a mapping naming the expected arm.
YAML::Node load_root(std::string_view yaml_text, const std::string& origin, const char* arm) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ModelError(origin + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ModelError(origin + ": expected a mapping at the top level");
  const YAML::Node name = child(root, origin, "", "name");
  if (name.as<std::string>("") != arm)
    fail(origin, "name",
         std::string("expected '") + arm + "', found '" + name.as<std::string>("") + "'");
  return root;
}

}  // namespace

std::string read_model_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ModelError(path + ": cannot open: no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw ModelError(path + ": not a regular file");
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> builtin_arm_names() {
  std::vector<std::string> names;
  for (unsigned i = 0; i < detail::k_embedded_model_count; ++i)
    names.emplace_back(detail::k_embedded_models[i].name);
  return names;
}

std::string_view builtin_model_text(std::string_view arm) {
  for (unsigned i = 0; i < detail::k_embedded_model_count; ++i)
    if (detail::k_embedded_models[i].name == arm) return detail::k_embedded_models[i].yaml;
  throw ModelError("unknown arm '" + std::string(arm) + "'");
}

worm3dof::Model<double> parse_worm3dof(std::string_view yaml_text, const std::string& origin) {
  const YAML::Node root = load_root(yaml_text, origin, "worm3dof");

  worm3dof::Model<double> m{};
  const YAML::Node links = child(root, origin, "", "links");
  m.l1_m = positive(links, origin, "links", "l1_mm") * 1e-3;
  m.l2_m = positive(links, origin, "links", "l2_mm") * 1e-3;
  m.l3_m = positive(links, origin, "links", "l3_mm") * 1e-3;
  m.l4_m = positive(links, origin, "links", "l4_mm") * 1e-3;
  m.theta_end_rad = number(root, origin, "", "end_angle_deg") * k_deg;

  const YAML::Node joints = child(root, origin, "", "joints");
  if (!joints.IsSequence() || joints.size() != 3)
    fail(origin, "joints", "expected a list of 3 joints (J1..J3)");
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string path = "joints[" + std::to_string(i) + "]";
    const double lo = number(joints[i], origin, path, "min_deg");
    const double hi = number(joints[i], origin, path, "max_deg");
    if (!(lo < hi))
      fail(origin, path, "min_deg (" + std::to_string(lo) + ") must be below max_deg (" +
                             std::to_string(hi) + ")");
    m.joint_rad[i] = {lo * k_deg, hi * k_deg};
  }

  const YAML::Node canonical = child(root, origin, "", "canonical_deg");
  if (!canonical.IsSequence() || canonical.size() != 3)
    fail(origin, "canonical_deg", "expected 3 angles (theta1..theta3)");
  for (std::size_t i = 0; i < 3; ++i) {
    double v = 0;
    try {
      v = canonical[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(origin, "canonical_deg[" + std::to_string(i) + "]", "expected a number");
    }
    m.canonical_rad[i] = v * k_deg;
    if (!(m.canonical_rad[i] >= m.joint_rad[i].min && m.canonical_rad[i] <= m.joint_rad[i].max))
      fail(origin, "canonical_deg[" + std::to_string(i) + "]", "outside the joint's range");
  }

  const YAML::Node d = child(root, origin, "", "drive");
  m.drive.supply_v = positive(d, origin, "drive", "supply_v");
  m.drive.max_current_a = positive(d, origin, "drive", "max_current_a");
  m.drive.gearmotor_no_load_speed_rad_s =
      positive(d, origin, "drive", "gearmotor_no_load_rpm") * 2.0 * std::numbers::pi / 60.0;
  m.drive.gearmotor_rated_torque_nm = positive(d, origin, "drive", "gearmotor_rated_torque_nm");
  m.drive.worm_ratio = positive(d, origin, "drive", "worm_ratio");
  m.drive.motor_pulley_teeth = positive(d, origin, "drive", "motor_pulley_teeth");
  m.drive.joint_pulley_teeth = positive(d, origin, "drive", "joint_pulley_teeth");
  m.drive.encoder_pulses_per_motor_rev =
      positive(d, origin, "drive", "encoder_pulses_per_motor_rev");
  m.drive.encoder_edges_per_pulse = positive(d, origin, "drive", "encoder_edges_per_pulse");
  const double edges = m.drive.encoder_edges_per_pulse;
  if (edges != 1 && edges != 2 && edges != 4)
    fail(origin, "drive.encoder_edges_per_pulse", "must be 1, 2 or 4");

  const YAML::Node mo = child(root, origin, "", "motion");
  m.motion.axis_accel_rad_s2 = positive(mo, origin, "motion", "axis_accel_deg_s2") * k_deg;
  m.motion.axis_jerk_rad_s3 = positive(mo, origin, "motion", "axis_jerk_deg_s3") * k_deg;
  m.motion.path_accel_m_s2 = positive(mo, origin, "motion", "path_accel_mm_s2") * 1e-3;
  m.motion.path_jerk_m_s3 = positive(mo, origin, "motion", "path_jerk_mm_s3") * 1e-3;
  m.motion.reduced_speed_m_s = positive(mo, origin, "motion", "reduced_speed_mm_s") * 1e-3;
  return m;
}

worm3dof::Model<double> builtin_worm3dof() {
  return parse_worm3dof(builtin_model_text("worm3dof"), "built-in worm3dof");
}

worm3dof::Model<double> load_worm3dof_file(const std::string& path) {
  return parse_worm3dof(read_model_file(path), path);
}

}  // namespace tendril::host

#include <filesystem>

#include "tendril/arms/lingxtend.hpp"

namespace tendril::host {

namespace {

// theta1..theta4 of the lingxtend model, in the order of the file's `joints` list.
constexpr const char* k_lingxtend_joints[4] = {"theta1", "theta2", "theta3", "theta4"};

// The least cosine over an angle range (rad): where the pitch brings the tool back the most.
double least_cos(double lo, double hi) {
  // cos is smallest at the odd multiple of pi nearest the range, or at an end.
  const double k = std::ceil((lo - std::numbers::pi) / (2 * std::numbers::pi));
  const double odd = std::numbers::pi + 2 * std::numbers::pi * k;
  if (odd <= hi) return -1;
  const double a = std::cos(lo), b = std::cos(hi);
  return a < b ? a : b;
}

}  // namespace

lingxtend::Model<double> parse_lingxtend(std::string_view yaml_text, const std::string& origin) {
  const YAML::Node root = load_root(yaml_text, origin, "lingxtend");

  lingxtend::Model<double> m{};
  const YAML::Node rail = child(root, origin, "", "rail");
  m.rail_length_m = positive(rail, origin, "rail", "length_mm") * 1e-3;
  m.slider_length_m = positive(rail, origin, "rail", "slider_length_mm") * 1e-3;
  m.min_gap_m = number(rail, origin, "rail", "min_gap_mm") * 1e-3;
  if (m.min_gap_m < 0) fail(origin, "rail.min_gap_mm", "must not be negative");

  const YAML::Node link = child(root, origin, "", "linkage");
  m.link_m = positive(link, origin, "linkage", "link_mm") * 1e-3;
  m.gear_distance_m = number(link, origin, "linkage", "gear_distance_mm") * 1e-3;
  if (m.gear_distance_m < 0) fail(origin, "linkage.gear_distance_mm", "must not be negative");
  m.pivot_height_m = number(link, origin, "linkage", "pivot_height_mm") * 1e-3;
  m.apex_height_m = number(link, origin, "linkage", "apex_height_mm") * 1e-3;
  m.apex_lateral_m = number(link, origin, "linkage", "apex_lateral_mm") * 1e-3;
  const double margin_deg = number(link, origin, "linkage", "min_link_elevation_deg");
  if (!(margin_deg > 0 && margin_deg < 90))
    fail(origin, "linkage.min_link_elevation_deg", "must lie strictly between 0 and 90");
  m.min_link_elevation_rad = margin_deg * k_deg;

  const YAML::Node serial = child(root, origin, "", "serial");
  m.d2_m = positive(serial, origin, "serial", "d2_mm") * 1e-3;
  m.d3_m = positive(serial, origin, "serial", "d3_mm") * 1e-3;
  m.d4_m = positive(serial, origin, "serial", "d4_mm") * 1e-3;

  const YAML::Node joints = child(root, origin, "", "joints");
  if (!joints.IsSequence() || joints.size() != 4)
    fail(origin, "joints", "expected a list of 4 joints (theta1..theta4)");
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string path = "joints[" + std::to_string(i) + "]";
    const std::string jn = child(joints[i], origin, path, "name").as<std::string>("");
    if (jn != k_lingxtend_joints[i])
      fail(origin, path + ".name",
           std::string("expected '") + k_lingxtend_joints[i] + "', found '" + jn + "'");
    const double lo = number(joints[i], origin, path, "min_deg");
    const double hi = number(joints[i], origin, path, "max_deg");
    if (!(lo < hi))
      fail(origin, path, "min_deg (" + std::to_string(lo) + ") must be below max_deg (" +
                             std::to_string(hi) + ")");
    m.joint_rad[i] = {lo * k_deg, hi * k_deg};
  }
  // What the closed-form IK assumes of the serial part.
  if (m.joint_rad[0].max - m.joint_rad[0].min > 2 * std::numbers::pi + 1e-12)
    fail(origin, "joints[0]", "theta1's range must be at most 360 deg wide");
  const double half_turn = std::numbers::pi + 1e-12;
  if (m.joint_rad[1].min < -half_turn || m.joint_rad[1].max > half_turn)
    fail(origin, "joints[1]", "theta2's range must lie within -180..180 deg");
  if (!(m.d3_m + m.d4_m * least_cos(m.joint_rad[2].min, m.joint_rad[2].max) > 0))
    fail(origin, "joints[2]", "theta3's range would fold the tool back past joint 2 (d3 + d4 cos)");

  const YAML::Node mo = child(root, origin, "", "motion");
  m.motion.slider_speed_m_s = positive(mo, origin, "motion", "slider_speed_mm_s") * 1e-3;
  m.motion.slider_accel_m_s2 = positive(mo, origin, "motion", "slider_accel_mm_s2") * 1e-3;
  m.motion.slider_jerk_m_s3 = positive(mo, origin, "motion", "slider_jerk_mm_s3") * 1e-3;
  m.motion.joint_speed_rad_s = positive(mo, origin, "motion", "joint_speed_deg_s") * k_deg;
  m.motion.joint_accel_rad_s2 = positive(mo, origin, "motion", "joint_accel_deg_s2") * k_deg;
  m.motion.joint_jerk_rad_s3 = positive(mo, origin, "motion", "joint_jerk_deg_s3") * k_deg;

  // The linkage must work between its limits.
  const double span_lo = lingxtend::min_span(m), span_hi = lingxtend::max_span(m);
  if (span_lo < m.gear_distance_m)
    fail(origin, "rail.min_gap_mm",
         "slider_length_mm + min_gap_mm must be at least linkage.gear_distance_mm (the links "
         "would lean outwards)");
  if (span_lo - m.gear_distance_m >= 2 * m.link_m)
    fail(origin, "linkage.link_mm", "the links cannot close at the minimum gap");
  if (!(m.rail_length_m - m.slider_length_m - span_lo > 0))
    fail(origin, "rail.length_mm", "leaves slider 1 no travel at the minimum gap");
  if (!(span_lo < span_hi))
    fail(origin, "linkage.min_link_elevation_deg",
         "leaves the split no range (the margin's gap is below the minimum gap)");
  return m;
}

lingxtend::Model<double> builtin_lingxtend() {
  return parse_lingxtend(builtin_model_text("lingxtend"), "built-in lingxtend");
}

lingxtend::Model<double> load_lingxtend_file(const std::string& path) {
  return parse_lingxtend(read_model_file(path), path);
}

}  // namespace tendril::host
