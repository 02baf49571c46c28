// `tendril jacobian T1 T2 T3 [T4]`: the Jacobian (eq. 12), its determinant and singularities,
// and optionally joint and drive-axis rates for an endpoint velocity (eq. 15) and torques for
// an endpoint force (eq. 16), checked against the drive train's limits.
#include <cmath>
#include <memory>

#include "command.hpp"
#include "error.hpp"
#include "joint_input.hpp"
#include "lingxtend_commands.hpp"
#include "numbers.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

// Tolerances of worm3dof::singularity() (its defaults), printed with the report.
constexpr double k_sin_tolerance = 1e-3;
constexpr double k_axis_tolerance_mm = 1.0;

struct JacobianState {
  CommonOptions common;
  JointInput joints;
  std::vector<std::string> velocity;  // VX VY VZ, mm/s
  std::string end_rate = "0";         // deg/s
  std::vector<std::string> force;     // FX FY FZ, N
  std::vector<std::string> angular;   // WX WY WZ, deg/s (lingxtend)
  CLI::Option* end_rate_option = nullptr;
  CLI::Option* angular_option = nullptr;
};

// Rows x, y, z scale from m/rad to mm/rad; the theta_end row is rad/rad.
double row_scale(usize r) {
  return r < 3 ? k_mm_per_m : 1.0;
}

std::string angles_text(const worm3dof::Joints<double>& q) {
  std::string s = "(";
  for (usize i = 0; i < 4; ++i) s += (i ? ", " : "") + num(q[i] * k_deg_per_rad);
  return s + ") deg";
}

std::string percent(double fraction) {
  return fixed(100.0 * fraction, 1) + "%";
}

// Per-axis share of a limit, and which axes exceed it.
struct LimitCheck {
  Vec3<double> fraction;
  bool over[3];
  bool any_over;
};

LimitCheck check_axes(const Vec3<double>& values, double limit) {
  LimitCheck c{};
  for (usize i = 0; i < 3; ++i) {
    c.fraction[i] = std::fabs(values[i]) / limit;
    c.over[i] = std::fabs(values[i]) > limit;
    c.any_over = c.any_over || c.over[i];
  }
  return c;
}

Json over_json(const LimitCheck& c) {
  return Json::array({c.over[0], c.over[1], c.over[2]});
}

void check_text(Text& t, const std::string& label, const LimitCheck& c, const std::string& what) {
  std::vector<std::string> cells;
  for (usize i = 0; i < 3; ++i) cells.push_back(percent(c.fraction[i]) + (c.over[i] ? "!" : ""));
  t.cells(label, cells, "of the limit");
  std::string over;
  for (usize i = 0; i < 3; ++i)
    if (c.over[i]) over += (over.empty() ? "A" : ", A") + std::to_string(i + 1);
  t.field("", c.any_over ? "OVER THE LIMIT: " + over + " (" + what + ")" : "within the limit");
}

[[noreturn]] void fail_singular(const worm3dof::SingularityReport<double>& s,
                                const worm3dof::Joints<double>& q) {
  std::string why;
  if (s.elbow_straight)
    why = "the elbow is straight or folded (sin theta3 = " + num(s.sin_theta3) + ", below " +
          num(k_sin_tolerance) + ")";
  if (s.on_base_axis)
    why += std::string(why.empty() ? "" : " and ") + "the endpoint is " +
           num(s.axis_distance_m * k_mm_per_m) + " mm from the base axis (below " +
           num(k_axis_tolerance_mm) + " mm)";
  if (why.empty()) why = "J cannot be inverted to working precision";
  Json d = Json::object();
  d["theta_deg"] = json_array(q, k_deg_per_rad);
  d["elbow_straight"] = s.elbow_straight;
  d["on_base_axis"] = s.on_base_axis;
  d["sin_theta3"] = json_number(s.sin_theta3);
  d["axis_distance_mm"] = json_number(s.axis_distance_m * k_mm_per_m);
  throw CliError::from_status(Status::Singular,
                              "the Jacobian is singular at theta = " + angles_text(q) + ": " + why +
                                  "; no joint velocities give an arbitrary endpoint velocity",
                              d);
}

void add_velocity(Output& out, Text& t, const worm3dof::Model<double>& m,
                  const worm3dof::Joints<double>& q, const JacobianState& st) {
  const std::vector<double> v =
      parse_numbers(st.velocity, {"--velocity VX", "--velocity VY", "--velocity VZ"});
  const double end_rate_deg_s = parse_number(st.end_rate, "--end-rate");
  const Vec3<double> v_mm_s{{v[0], v[1], v[2]}};
  if (end_rate_deg_s != 0.0)
    out.warnings.push_back(
        "--end-rate " + num(end_rate_deg_s) +
        " deg/s: the parallelogram holds theta_end fixed, so this arm cannot turn its end link; "
        "the rates are those of the free 4-joint chain and the drive axes will not follow them");
  worm3dof::Joints<double> qd{};
  const Status s =
      worm3dof::joint_velocities(m, q, k_m_per_mm * v_mm_s, end_rate_deg_s * k_rad_per_deg, qd);
  if (s == Status::Singular) fail_singular(worm3dof::singularity(m, q), q);
  if (s != Status::Ok)
    throw CliError::from_status(
        s, "the joint velocities cannot be computed at theta = " + angles_text(q));
  const Vec3<double> axis = worm3dof::axis_rates(qd);
  const double limit = worm3dof::max_axis_speed_rad_s(m);
  const LimitCheck c = check_axes(axis, limit);

  Json j = Json::object();
  j["endpoint_mm_s"] = json_array(v_mm_s);
  j["end_rate_deg_s"] = json_number(end_rate_deg_s);
  j["joint_deg_s"] = json_array(qd, k_deg_per_rad);
  j["joint_rad_s"] = json_array(qd);
  j["axis_rad_s"] = json_array(axis);
  j["axis_deg_s"] = json_array(axis, k_deg_per_rad);
  j["max_axis_speed_rad_s"] = json_number(limit);
  j["max_axis_speed_deg_s"] = json_number(limit * k_deg_per_rad);
  j["axis_speed_fraction"] = json_array(c.fraction);
  j["over_limit"] = over_json(c);
  j["within_limits"] = !c.any_over;
  out.json["velocity"] = j;

  t.blank();
  t.numbers("endpoint velocity vx vy vz", values(v_mm_s), 3, "mm/s");
  t.numbers("end-link rate", {end_rate_deg_s}, 3, "deg/s");
  t.numbers("joint rates theta1..theta4", values(qd, k_deg_per_rad), 3, "deg/s");
  t.numbers("", values(qd), 5, "rad/s");
  t.numbers("drive-axis rates A1 A2 A3", values(axis), 5, "rad/s");
  t.numbers("", values(axis, k_deg_per_rad), 3, "deg/s");
  t.field("axis speed limit",
          fixed(limit, 5) + " rad/s (" + fixed(limit * k_deg_per_rad, 3) + " deg/s)");
  check_text(t, "speed use A1 A2 A3", c, "max " + fixed(limit, 5) + " rad/s");
}

void add_force(Output& out, Text& t, const worm3dof::Model<double>& m,
               const worm3dof::Joints<double>& q, const JacobianState& st) {
  const std::vector<double> f = parse_numbers(st.force, {"--force FX", "--force FY", "--force FZ"});
  const Vec3<double> f_n{{f[0], f[1], f[2]}};
  const Vec4<double> tau = worm3dof::joint_torques(m, q, f_n);
  const Vec3<double> axis = worm3dof::axis_torques(tau);
  const double limit = worm3dof::max_axis_torque_nm(m);
  const LimitCheck c = check_axes(axis, limit);

  Json j = Json::object();
  j["force_n"] = json_array(f_n);
  j["joint_torque_nm"] = json_array(tau);
  j["axis_torque_nm"] = json_array(axis);
  j["max_axis_torque_nm"] = json_number(limit);
  j["axis_torque_fraction"] = json_array(c.fraction);
  j["over_limit"] = over_json(c);
  j["within_limits"] = !c.any_over;
  out.json["force"] = j;

  t.blank();
  t.numbers("endpoint force fx fy fz", values(f_n), 3, "N");
  t.numbers("joint torques tau1..tau4", values(tau), 4, "N m");
  t.numbers("drive-axis torques A1 A2 A3", values(axis), 4, "N m");
  t.field("axis torque limit", fixed(limit, 4) + " N m");
  check_text(t, "torque use A1 A2 A3", c, "max " + fixed(limit, 4) + " N m");
}

Output run_jacobian(const JacobianState& st, const Arm& arm) {
  if (arm.kind == ArmKind::Lingxtend) {
    if (st.end_rate_option->count() > 0)
      throw CliError::input(
          "jacobian --end-rate applies to --arm worm3dof only; the lingxtend "
          "arm takes a tool angular velocity with --angular WX WY WZ");
    return run_lingxtend_jacobian(st.joints, {st.velocity, st.angular, st.force}, arm);
  }
  if (st.angular_option->count() > 0)
    throw CliError::input("jacobian --angular applies to --arm lingxtend only");
  const worm3dof::Model<double>& m = arm.model;
  Output out;
  const worm3dof::Joints<double> q = read_joints(m, st.joints, "jacobian", out.warnings);
  const Mat4<double> jac = worm3dof::jacobian(m, q);
  const double det_m3 = worm3dof::jacobian_determinant(m, q);
  const double det_mm3 = det_m3 * k_mm_per_m * k_mm_per_m * k_mm_per_m;
  const worm3dof::SingularityReport<double> s =
      worm3dof::singularity(m, q, k_sin_tolerance, k_axis_tolerance_mm * k_m_per_mm);

  Json& j = out.json = json_header("tendril.jacobian/1", arm);
  j["theta_deg"] = json_array(q, k_deg_per_rad);
  j["within_limits"] = out.warnings.empty();
  j["jacobian_row_units"] = Json::array({"mm/rad", "mm/rad", "mm/rad", "rad/rad"});
  Json rows = Json::array();
  for (usize r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (usize c = 0; c < 4; ++c) row.push_back(json_number(jac.m[r][c] * row_scale(r)));
    rows.push_back(row);
  }
  j["jacobian"] = rows;
  j["determinant_mm3"] = json_number(det_mm3);
  j["determinant_m3"] = json_number(det_m3);
  Json sj = Json::object();
  sj["singular"] = s.singular;
  sj["elbow_straight"] = s.elbow_straight;
  sj["on_base_axis"] = s.on_base_axis;
  sj["sin_theta3"] = json_number(s.sin_theta3);
  sj["axis_distance_mm"] = json_number(s.axis_distance_m * k_mm_per_m);
  sj["sin_tolerance"] = k_sin_tolerance;
  sj["axis_tolerance_mm"] = k_axis_tolerance_mm;
  j["singularity"] = sj;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("joints theta1..theta4", values(q, k_deg_per_rad), 3, "deg");
  if (!out.warnings.empty()) t.field("", "outside the joint ranges (--no-limits)");
  t.heading("Jacobian d(x, y, z, theta_end)/d(theta1..theta4), eq. 12");
  t.cells("", {"theta1", "theta2", "theta3", "theta4"});
  const char* row_names[4] = {"  x", "  y", "  z", "  theta_end"};
  for (usize r = 0; r < 4; ++r) {
    std::vector<double> row;
    for (usize c = 0; c < 4; ++c) row.push_back(jac.m[r][c] * row_scale(r));
    t.numbers(row_names[r], row, 3, r < 3 ? "mm/rad" : "rad/rad");
  }
  t.field("determinant",
          num(det_mm3) + " mm^3 (" + num(det_m3) + " m^3; closed form -L2 L3 sin(theta3) R)");
  std::string report;
  if (!s.singular) {
    report = "none";
  } else {
    if (s.elbow_straight) report = "SINGULAR: elbow straight or folded";
    if (s.on_base_axis)
      report += std::string(report.empty() ? "SINGULAR: " : ", ") + "endpoint on the base axis";
  }
  t.field("singularity", report + " (sin theta3 = " + fixed(s.sin_theta3, 6) + ", |R| = " +
                             fixed(s.axis_distance_m * k_mm_per_m, 3) + " mm; limits " +
                             num(k_sin_tolerance) + " and " + num(k_axis_tolerance_mm) + " mm)");

  if (!st.velocity.empty()) add_velocity(out, t, m, q, st);
  if (!st.force.empty()) add_force(out, t, m, q, st);
  j["warnings"] = out.warnings;
  out.text = t.str();
  return out;
}

}  // namespace

Command add_jacobian_command(CLI::App& app) {
  auto st = std::make_shared<JacobianState>();
  CLI::App* cmd = app.add_subcommand(
      "jacobian",
      "Jacobian, determinant and singularities; joint rates for an endpoint velocity and "
      "torques for an endpoint force");
  add_joint_input(*cmd, st->joints);
  CLI::Option* velocity =
      cmd->add_option("--velocity", st->velocity,
                      "Endpoint velocity in mm/s: prints joint and drive-axis rates")
          ->expected(3)
          ->type_name("MM_S");
  st->end_rate_option =
      cmd->add_option("--end-rate", st->end_rate,
                      "End-link rate d(theta_end)/dt in deg/s for --velocity (this arm holds "
                      "theta_end fixed, so anything but 0 is hypothetical)")
          ->type_name("DEG_S")
          ->capture_default_str()
          ->needs(velocity);
  st->angular_option =
      cmd->add_option("--angular", st->angular,
                      "lingxtend: tool angular velocity in deg/s for --velocity (default 0 0 0)")
          ->expected(3)
          ->type_name("DEG_S")
          ->needs(velocity);
  cmd->add_option("--force", st->force,
                  "Force in N the arm exerts at the endpoint (to hold a mass M: 0 0 M*g): "
                  "prints joint and drive-axis torques")
      ->expected(3)
      ->type_name("N");
  add_common_options(*cmd, st->common);
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [st](const Arm& arm) { return run_jacobian(*st, arm); }};
}

}  // namespace tendril::cli
