#include "joint_input.hpp"

#include <cmath>

#include "error.hpp"
#include "numbers.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

constexpr double rad_to_deg(double r) {
  return r * k_deg_per_rad;
}
constexpr double deg_to_rad(double d) {
  return d * k_rad_per_deg;
}

}  // namespace

std::string joint_name(int joint) {
  switch (joint) {
    case 1:
      return "joint 1 (theta1, base)";
    case 2:
      return "joint 2 (theta2, shoulder)";
    case 3:
      return "joint 3 (theta3, elbow)";
    case 4:
      return "joint 4 (theta4, passive end link)";
    default:
      return "joint " + std::to_string(joint);
  }
}

std::string limit_message(const worm3dof::LimitViolation<double>& v, std::string_view link) {
  return joint_name(v.joint) + " = " + num(rad_to_deg(v.value_rad)) + " deg" + std::string(link) +
         " its range [" + num(rad_to_deg(v.min_rad)) + ", " + num(rad_to_deg(v.max_rad)) + "] deg";
}

Json limit_details(const worm3dof::LimitViolation<double>& v) {
  Json d = Json::object();
  d["joint"] = v.joint;
  d["value_deg"] = json_number(rad_to_deg(v.value_rad));
  d["min_deg"] = json_number(rad_to_deg(v.min_rad));
  d["max_deg"] = json_number(rad_to_deg(v.max_rad));
  return d;
}

std::vector<worm3dof::LimitViolation<double>> limit_violations(const worm3dof::Model<double>& m,
                                                               const worm3dof::Joints<double>& q) {
  // The same test as worm3dof::enforce_limits, but for every joint rather than the first.
  const double tol = worm3dof::limit_tolerance<double>();
  std::vector<worm3dof::LimitViolation<double>> out;
  for (usize i = 0; i < 4; ++i) {
    const worm3dof::Range<double> r = worm3dof::joint_range(m, i);
    if (!(q[i] >= r.min - tol && q[i] <= r.max + tol))
      out.push_back({true, static_cast<u8>(i + 1), q[i], r.min, r.max});
  }
  return out;
}

void add_joint_input(CLI::App& cmd, JointInput& in) {
  cmd.add_option(
         "angles", in.angles,
         "T1 T2 T3 [T4]: theta1 theta2 theta3 in degrees, optionally theta4 (it must then equal "
         "theta_end - theta2 - theta3); for --arm lingxtend S1 S2 T1 T2 T3 T4: the sliders in mm "
         "and the four joints in degrees")
      ->type_name("VALUE");
  cmd.add_flag("--no-limits", in.no_limits,
               "Compute for joint angles outside their ranges too (with a warning)");
}

worm3dof::Joints<double> read_joints(const worm3dof::Model<double>& m, const JointInput& in,
                                     std::string_view command, std::vector<std::string>& warnings) {
  const std::size_t n = in.angles.size();
  if (n != 3 && n != 4) {
    std::string got;
    for (const std::string& a : in.angles) got += " '" + std::string(trim(a)) + "'";
    throw CliError::input(std::string(command) +
                          " takes 3 joint angles (T1 T2 T3) or 4 (T1 T2 T3 T4) in degrees, got " +
                          std::to_string(n) + (n > 0 ? ":" + got : ""));
  }
  const std::vector<double> deg =
      parse_numbers(in.angles, {"theta1", "theta2", "theta3", "theta4"});

  // theta4 is passive: the parallelogram sets it. A given one must agree.
  const double theta_end_deg = rad_to_deg(m.theta_end_rad);
  const double expected4 = theta_end_deg - deg[1] - deg[2];
  if (n == 4 && !(std::fabs(deg[3] - expected4) <= k_theta4_tolerance_deg)) {
    Json d = Json::object();
    d["joint"] = 4;
    d["value_deg"] = json_number(deg[3]);
    d["expected_deg"] = json_number(expected4);
    d["tolerance_deg"] = k_theta4_tolerance_deg;
    throw CliError::from_status(
        Status::ConstraintViolated,
        "theta4 = " + num(deg[3]) + " deg contradicts the parallelogram: it must equal " +
            "theta_end - theta2 - theta3 = " + num(theta_end_deg) + " - (" + num(deg[1]) + ") - (" +
            num(deg[2]) + ") = " + num(expected4) + " deg (within " + num(k_theta4_tolerance_deg) +
            " deg); give 3 angles to have it completed",
        d);
  }
  const worm3dof::Joints<double> q =
      worm3dof::complete(m, deg_to_rad(deg[0]), deg_to_rad(deg[1]), deg_to_rad(deg[2]));

  const auto violations = limit_violations(m, q);
  if (violations.empty()) return q;
  if (!in.no_limits)
    throw CliError::from_status(Status::JointLimit,
                                limit_message(violations.front()) +
                                    "; the arm cannot take this posture (--no-limits computes "
                                    "it anyway)",
                                limit_details(violations.front()));
  for (usize i = 0; i < 4; ++i) {
    const double a = rad_to_deg(q[i]);
    if (!(std::fabs(a) <= k_max_angle_deg))
      throw CliError::input("theta" + std::to_string(i + 1) + " = " + num(a) +
                            " deg is beyond one turn; angles must lie within [-" +
                            num(k_max_angle_deg) + ", " + num(k_max_angle_deg) + "] deg");
  }
  std::string w;
  for (const auto& v : violations) w += (w.empty() ? "" : "; ") + limit_message(v);
  warnings.push_back(w + "; computing anyway (--no-limits): the physical arm cannot be there");
  return q;
}

}  // namespace tendril::cli
