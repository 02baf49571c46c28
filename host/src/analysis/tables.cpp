// CSV tables of the workspace and of the tracking studies.
#include "tendril/host/analysis/tables.hpp"

#include <cmath>
#include <numbers>

#include "tendril/host/analysis/output_files.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

constexpr double k_mm = 1e3;

std::string breach_text(const Arm& arm, const std::vector<LimitBreach>& breaches) {
  std::string s;
  for (const LimitBreach& b : breaches) {
    const JointInfo& j = arm.joints()[b.joint];
    const ColumnUnits u = column_units(j.revolute);
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s %.3f %s %s %.3f %s", j.name.c_str(),
                  b.value * u.position_scale, u.position, b.value < b.bound ? "<" : ">",
                  b.bound * u.position_scale, u.position);
    s += (s.empty() ? "" : "; ") + std::string(buf);
  }
  return s;
}

std::string over_text(const Arm& arm, const StudySample& s) {
  std::string t;
  for (std::size_t d = 0; d < arm.drives().size(); ++d) {
    const DriveInfo& di = arm.drives()[d];
    if (!s.drive_rate.empty() && std::fabs(s.drive_rate[d]) > di.max_speed)
      t += (t.empty() ? "" : "; ") + di.id + " speed";
    if (!s.drive_effort.empty() && std::fabs(s.drive_effort[d]) > di.max_effort)
      t += (t.empty() ? "" : "; ") + di.id + " torque";
  }
  return t;
}

}  // namespace

ColumnUnits column_units(bool revolute) {
  return revolute ? ColumnUnits{"deg", 180.0 / std::numbers::pi, "rad_s", "nm"}
                  : ColumnUnits{"mm", k_mm, "m_s", "n"};
}

std::string position_column(const JointInfo& j) {
  return j.name + "_" + column_units(j.revolute).position;
}
std::string rate_column(const JointInfo& j, const std::string& how) {
  return j.name + "_rate_" + how + "_" + column_units(j.revolute).rate;
}
std::string drive_rate_column(const DriveInfo& d) {
  return d.id + "_rate_" + column_units(d.revolute).rate;
}
std::string effort_column(const JointInfo& j) {
  return j.name + (j.revolute ? "_torque_" : "_force_") + column_units(j.revolute).effort;
}
std::string drive_effort_column(const DriveInfo& d) {
  return d.id + (d.revolute ? "_torque_" : "_force_") + column_units(d.revolute).effort;
}

std::vector<std::string> write_workspace_tables(const Arm& arm, const WorkspaceResult& r,
                                                const std::filesystem::path& dir) {
  const WorkspaceModel& ws = arm.workspace();
  const std::vector<std::string> names = ws.sample_names();
  std::vector<std::string> cols = {"x_mm", "y_mm", "z_mm"};
  if (r.has_section) {
    cols.push_back("section_" + ws.section_u_name());
    cols.push_back("section_" + ws.section_v_name());
  }
  if (r.has_volume_density) cols.push_back("abs_det_j_m3");
  std::vector<double> scale;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const ColumnUnits u = column_units(!ws.sample_is_length(i));
    cols.push_back(names[i] + "_" + u.position);
    scale.push_back(u.position_scale);
  }
  CsvWriter pts(dir / "workspace_points.csv", cols);
  for (std::size_t i = 0; i < r.plot_points.size(); ++i) {
    const WorkspaceSample& s = r.plot_points[i];
    pts.number(s.x_m * k_mm).number(s.y_m * k_mm).number(s.z_m * k_mm);
    if (r.has_section) pts.number(s.section_u_m * k_mm).number(s.section_v_m * k_mm);
    if (r.has_volume_density) pts.number(s.volume_weight);
    for (std::size_t a = 0; a < names.size(); ++a)
      pts.number(r.plot_coordinates[i * names.size() + a] * scale[a]);
    pts.end_row();
  }
  pts.close();

  CsvWriter pose(dir / "workspace_arm.csv", {"point", "x_mm", "y_mm", "z_mm"});
  const std::vector<Point> sk = arm.skeleton(arm.canonical());
  for (std::size_t i = 0; i < sk.size(); ++i) {
    pose.number(static_cast<double>(i)).number(sk[i][0] * k_mm).number(sk[i][1] * k_mm);
    pose.number(sk[i][2] * k_mm).end_row();
  }
  pose.close();

  CsvWriter m(dir / "workspace_measures.csv",
              {"quantity", "value", "uncertainty", "unit", "method"});
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    m.text(std::string(axis[a]) + "_min").number(r.envelope_m[a].min * k_mm).empty().text("mm");
    m.text("sample minimum").end_row();
    m.text(std::string(axis[a]) + "_max").number(r.envelope_m[a].max * k_mm).empty().text("mm");
    m.text("sample maximum").end_row();
  }
  m.text("max_horizontal_radius").number(r.max_horizontal_radius_m * k_mm).empty().text("mm");
  m.text("sample maximum of sqrt(x^2 + y^2), about the base frame's z axis").end_row();
  m.text("max_abs_y").number(r.max_abs_y_m * k_mm).empty().text("mm");
  m.text(r.reach_from == ReachFrom::RailLine
             ? "sample maximum of |y|: the reach across the rail, from its line (x axis)"
             : "sample maximum of |y|")
      .end_row();
  if (r.has_membership) {
    const HitOrMissEstimate& v = r.volume_hit_or_miss;
    m.text("volume").number(v.estimate).number(v.sigma).text("m^3");
    m.text("hit or miss, " + std::to_string(v.hits) + " of " + std::to_string(v.points) +
           " points of a " + text::sig(v.box_measure, 4) +
           " m^3 box reached by IK; uncertainty 1 sigma")
        .end_row();
  }
  if (r.has_volume_density) {
    m.text("volume").number(r.volume_m3.estimate).number(r.volume_m3.sigma).text("m^3");
    m.text("change of variables, |box| mean |det J|; uncertainty 1 sigma").end_row();
  }
  m.text("volume").number(r.voxels.estimate).number(r.voxels.bound).text("m^3");
  m.text("voxel occupancy, " + text::fixed(r.voxels.cell_m * k_mm, 3) +
         " mm voxels; uncertainty worst-case bound")
      .end_row();
  m.text("volume").number(r.voxels_coarse.estimate).number(r.voxels_coarse.bound).text("m^3");
  m.text("voxel occupancy at twice the voxel edge; uncertainty worst-case bound").end_row();
  if (r.has_section) {
    if (r.has_section_density) {
      m.text("section_area").number(r.section_area_m2.estimate).number(r.section_area_m2.sigma);
      m.text("m^2").text("change of variables in the section plane; uncertainty 1 sigma").end_row();
    }
    if (r.has_membership) {
      const HitOrMissEstimate& a = r.section_hit_or_miss;
      m.text("section_area").number(a.estimate).number(a.sigma).text("m^2");
      m.text("hit or miss, " + std::to_string(a.hits) + " of " + std::to_string(a.points) +
             " points of a " + text::sig(a.box_measure, 4) +
             " m^2 rectangle reached by IK; uncertainty 1 sigma")
          .end_row();
    }
    m.text("section_area").number(r.pixels.estimate).number(r.pixels.bound).text("m^2");
    m.text("pixel occupancy, " + text::fixed(r.pixels.cell_m * k_mm, 3) +
           " mm pixels; uncertainty worst-case bound")
        .end_row();
  }
  m.text("samples").number(static_cast<double>(r.samples)).empty().text("").text("drawn").end_row();
  m.text("valid_samples").number(static_cast<double>(r.valid_samples)).empty().text("");
  m.text("with a configuration").end_row();
  m.text("outside_grid").number(static_cast<double>(r.outside_grid)).empty().text("");
  m.text("samples beyond the occupancy grids (0 expected)").end_row();
  m.close();
  return {"workspace_points.csv", "workspace_arm.csv", "workspace_measures.csv"};
}

std::vector<std::size_t> pose_samples(const StudyResult& r) {
  const std::size_t n = r.samples.size();
  return {0, n / 3, (2 * n) / 3};
}

std::vector<std::string> write_study_tables(const Arm& arm, const StudyResult& r,
                                            const std::filesystem::path& dir) {
  const std::vector<JointInfo>& joints = arm.joints();
  const std::vector<DriveInfo>& drives = arm.drives();
  std::vector<std::string> cols = {"t_s",     "x_mm",    "y_mm",       "z_mm",   "vx_mm_s",
                                   "vy_mm_s", "vz_mm_s", "speed_mm_s", "reached"};
  for (const JointInfo& j : joints) cols.push_back(position_column(j));
  for (const JointInfo& j : joints) cols.push_back(rate_column(j, "jinv"));
  for (const JointInfo& j : joints) cols.push_back(rate_column(j, "fd"));
  for (const DriveInfo& d : drives) cols.push_back(drive_rate_column(d));
  for (const JointInfo& j : joints) cols.push_back(effort_column(j));
  for (const DriveInfo& d : drives) cols.push_back(drive_effort_column(d));
  cols.push_back("outside_range");
  cols.push_back("over_limit");
  const std::string name = r.spec.name + ".csv";
  CsvWriter t(dir / name, cols);
  auto series = [&](const std::vector<double>& v, std::size_t n, double scale) {
    for (std::size_t i = 0; i < n; ++i) {
      if (v.empty())
        t.empty();
      else
        t.number(v[i] * scale);
    }
  };
  for (const StudySample& s : r.samples) {
    t.number(s.t_s);
    for (int a = 0; a < 3; ++a) t.number(s.p_m[a] * k_mm);
    for (int a = 0; a < 3; ++a) t.number(s.v_m_s[a] * k_mm);
    t.number(norm(s.v_m_s) * k_mm).number(s.reached ? 1 : 0);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (s.q.empty())
        t.empty();
      else
        t.number(s.q[j] * column_units(joints[j].revolute).position_scale);
    }
    series(s.qd_jinv, joints.size(), 1.0);
    series(s.qd_fd, joints.size(), 1.0);
    series(s.drive_rate, drives.size(), 1.0);
    series(s.tau, joints.size(), 1.0);
    series(s.drive_effort, drives.size(), 1.0);
    t.text(breach_text(arm, s.breaches)).text(over_text(arm, s));
    t.end_row();
  }
  t.close();

  // The arm at three samples: one block of joint origins each, blocks apart by a blank line.
  const std::string poses = r.spec.name + "_poses.csv";
  CsvWriter p(dir / poses, {"pose", "t_s", "x_mm", "y_mm", "z_mm"});
  int pose = 0;
  for (std::size_t k : pose_samples(r)) {
    const StudySample& s = r.samples[k];
    if (!s.reached) continue;
    if (pose > 0) p.blank_line();
    for (const Point& q : arm.skeleton(s.q)) {
      p.number(pose).number(s.t_s).number(q[0] * k_mm).number(q[1] * k_mm).number(q[2] * k_mm);
      p.end_row();
    }
    ++pose;
  }
  p.close();
  return {name, poses};
}

}  // namespace tendril::host::analysis
