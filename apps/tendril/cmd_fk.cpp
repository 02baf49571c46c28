// `tendril fk T1 T2 T3 [T4]`: forward kinematics from joint angles in degrees.
#include <memory>

#include "command.hpp"
#include "joint_input.hpp"
#include "lingxtend_commands.hpp"
#include "posture.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

struct FkState {
  CommonOptions common;
  JointInput joints;
};

Output run_fk(const FkState& st, const Arm& arm) {
  if (arm.kind == ArmKind::Lingxtend) return run_lingxtend_fk(st.joints, arm);
  const worm3dof::Model<double>& m = arm.model;
  Output out;
  const worm3dof::Joints<double> q = read_joints(m, st.joints, "fk", out.warnings);
  const worm3dof::Endpoint<double> e = worm3dof::forward(m, q);
  const Mat4<double> h = worm3dof::pose(m, q);
  const double radius = worm3dof::planar_radius(m, q);
  const DriveState drive = drive_state(m, q);

  Json& j = out.json = json_header("tendril.fk/1", arm);
  j["theta_deg"] = json_array(q, k_deg_per_rad);
  j["within_limits"] = out.warnings.empty();
  j["x_mm"] = json_number(e.p_m[0] * k_mm_per_m);
  j["y_mm"] = json_number(e.p_m[1] * k_mm_per_m);
  j["z_mm"] = json_number(e.p_m[2] * k_mm_per_m);
  j["theta_end_deg"] = json_number(e.theta_end_rad * k_deg_per_rad);
  j["planar_radius_mm"] = json_number(radius * k_mm_per_m);
  j["pose_mm"] = pose_json(h);
  add_drive_json(j, drive);
  j["warnings"] = out.warnings;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("joints theta1..theta4", values(q, k_deg_per_rad), 3, "deg");
  if (!out.warnings.empty()) t.field("", "outside the joint ranges (--no-limits)");
  t.numbers("endpoint x y z", values(e.p_m, k_mm_per_m), 3, "mm");
  t.numbers("end-link angle theta_end", {e.theta_end_rad * k_deg_per_rad}, 3, "deg");
  t.numbers("planar radius R", {radius * k_mm_per_m}, 3, "mm");
  add_drive_text(t, drive);
  t.heading("pose (end frame in base frame; rotation, translation in mm)");
  pose_text(t, h);
  out.text = t.str();
  return out;
}

}  // namespace

Command add_fk_command(CLI::App& app) {
  auto st = std::make_shared<FkState>();
  CLI::App* cmd = app.add_subcommand(
      "fk",
      "Forward kinematics: endpoint, pose and drive train for joint angles in degrees (lingxtend: "
      "tool tip, orientation and linkage for S1 S2 in mm and T1..T4 in degrees)");
  add_joint_input(*cmd, st->joints);
  add_common_options(*cmd, st->common);
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [st](const Arm& arm) { return run_fk(*st, arm); }};
}

}  // namespace tendril::cli
