#include "tendril/host/model_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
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
  if (!(v > 0)) fail(origin, path + "." + key, "must be greater than 0 (is " + std::to_string(v) + ")");
  return v;
}

}  // namespace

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
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ModelError(origin + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ModelError(origin + ": expected a mapping at the top level");
  const YAML::Node name = child(root, origin, "", "name");
  if (name.as<std::string>("") != "worm3dof")
    fail(origin, "name", "expected 'worm3dof', found '" + name.as<std::string>("") + "'");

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
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_worm3dof(text.str(), path);
}

}  // namespace tendril::host
