// `tendril info`: the arm's geometry, joint ranges, calibration posture and drive train, all
// computed from the model in use.
#include <memory>

#include "command.hpp"
#include "lingxtend_commands.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

constexpr double k_rpm_per_rad_s = 60.0 / (2.0 * math::pi<double>());

struct InfoState {
  CommonOptions common;
};

Output run_info(const Arm& arm) {
  if (arm.kind == ArmKind::Lingxtend) return run_lingxtend_info(arm);
  const worm3dof::Model<double>& m = arm.model;
  const worm3dof::DriveParams<double>& d = m.drive;
  const std::vector<double> links_mm = {m.l1_m * k_mm_per_m, m.l2_m * k_mm_per_m,
                                        m.l3_m * k_mm_per_m, m.l4_m * k_mm_per_m};
  const worm3dof::Joints<double> canonical =
      worm3dof::complete(m, m.canonical_rad[0], m.canonical_rad[1], m.canonical_rad[2]);
  const worm3dof::Endpoint<double> e = worm3dof::forward(m, canonical);
  const double belt = worm3dof::belt_ratio(m);
  const double counts_motor = worm3dof::counts_per_gearmotor_rev(m);
  const double counts_axis = worm3dof::counts_per_axis_rev(m);
  const double speed = worm3dof::max_axis_speed_rad_s(m);
  const double torque = worm3dof::max_axis_torque_nm(m);
  const char* joint_labels[4] = {"theta1 (J1, base)", "theta2 (J2, shoulder)", "theta3 (J3, elbow)",
                                 "theta4 (passive end link)"};

  Output out;
  Json& j = out.json = json_header("tendril.info/1", arm);
  j["links_mm"] = Json::array();
  for (double l : links_mm) j["links_mm"].push_back(json_number(l));
  j["theta_end_deg"] = json_number(m.theta_end_rad * k_deg_per_rad);
  Json joints = Json::array();
  for (usize i = 0; i < 4; ++i) {
    const worm3dof::Range<double> r = worm3dof::joint_range(m, i);
    Json o = Json::object();
    o["joint"] = i + 1;
    o["name"] = "theta" + std::to_string(i + 1);
    o["actuated"] = i < 3;
    o["min_deg"] = json_number(r.min * k_deg_per_rad);
    o["max_deg"] = json_number(r.max * k_deg_per_rad);
    joints.push_back(o);
  }
  j["joints"] = joints;
  Json c = Json::object();
  c["theta_deg"] = json_array(canonical, k_deg_per_rad);
  c["x_mm"] = json_number(e.p_m[0] * k_mm_per_m);
  c["y_mm"] = json_number(e.p_m[1] * k_mm_per_m);
  c["z_mm"] = json_number(e.p_m[2] * k_mm_per_m);
  c["theta_end_deg"] = json_number(e.theta_end_rad * k_deg_per_rad);
  j["canonical"] = c;
  Json dj = Json::object();
  dj["supply_v"] = json_number(d.supply_v);
  dj["max_current_a"] = json_number(d.max_current_a);
  dj["gearmotor_no_load_rpm"] = json_number(d.gearmotor_no_load_speed_rad_s * k_rpm_per_rad_s);
  dj["gearmotor_rated_torque_nm"] = json_number(d.gearmotor_rated_torque_nm);
  dj["worm_ratio"] = json_number(d.worm_ratio);
  dj["motor_pulley_teeth"] = json_number(d.motor_pulley_teeth);
  dj["joint_pulley_teeth"] = json_number(d.joint_pulley_teeth);
  dj["encoder_pulses_per_motor_rev"] = json_number(d.encoder_pulses_per_motor_rev);
  dj["encoder_edges_per_pulse"] = json_number(d.encoder_edges_per_pulse);
  dj["belt_ratio"] = json_number(belt);
  dj["counts_per_gearmotor_rev"] = json_number(counts_motor);
  dj["counts_per_axis_rev"] = json_number(counts_axis);
  dj["deg_per_count"] = json_number(360.0 / counts_axis);
  dj["max_axis_speed_rad_s"] = json_number(speed);
  dj["max_axis_speed_deg_s"] = json_number(speed * k_deg_per_rad);
  dj["max_axis_torque_nm"] = json_number(torque);
  j["drive"] = dj;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("links L1 L2 L3 L4", links_mm, 3, "mm");
  t.numbers("end-link angle theta_end", {m.theta_end_rad * k_deg_per_rad}, 3, "deg");
  t.cells("joint ranges", {"min", "max"});
  for (usize i = 0; i < 4; ++i) {
    const worm3dof::Range<double> r = worm3dof::joint_range(m, i);
    t.numbers(std::string("  ") + joint_labels[i], {r.min * k_deg_per_rad, r.max * k_deg_per_rad},
              3, i < 3 ? "deg" : "deg (theta_end - theta2 - theta3)");
  }
  t.numbers("canonical theta1..theta4", values(canonical, k_deg_per_rad), 3, "deg");
  t.numbers("canonical endpoint x y z", values(e.p_m, k_mm_per_m), 3, "mm");
  t.heading("drive train (each of A1, A2, A3)");
  t.field("  supply",
          fixed(d.supply_v, 1) + " V, up to " + fixed(d.max_current_a, 2) + " A per motor");
  t.field("  gearmotor", fixed(d.worm_ratio, 0) + ":1 worm, " +
                             fixed(d.gearmotor_no_load_speed_rad_s * k_rpm_per_rad_s, 2) +
                             " rpm no load, " + fixed(d.gearmotor_rated_torque_nm, 2) +
                             " N m rated");
  t.field("  belt ratio", fixed(belt, 6) + " (joint pulley " + fixed(d.joint_pulley_teeth, 0) +
                              " / motor pulley " + fixed(d.motor_pulley_teeth, 0) + " teeth)");
  t.field("  encoder", fixed(d.encoder_pulses_per_motor_rev, 0) + " pulses per motor rev x " +
                           fixed(d.encoder_edges_per_pulse, 0) + " edges per pulse");
  t.field("  counts per gearmotor rev", fixed(counts_motor, 3));
  t.field("  counts per axis rev",
          fixed(counts_axis, 3) + " (" + fixed(360.0 / counts_axis, 6) + " deg per count)");
  t.field("  max axis speed",
          fixed(speed, 5) + " rad/s (" + fixed(speed * k_deg_per_rad, 3) + " deg/s)");
  t.field("  max axis torque", fixed(torque, 4) + " N m");
  out.text = t.str();
  return out;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  auto st = std::make_shared<InfoState>();
  CLI::App* cmd = app.add_subcommand(
      "info", "The arm's links, joint ranges, calibration posture and drive train");
  add_common_options(*cmd, st->common);
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [](const Arm& arm) { return run_info(arm); }};
}

}  // namespace tendril::cli
