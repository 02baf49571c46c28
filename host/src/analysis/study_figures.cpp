// The tracking studies' figures: postures on the paths (the paper's Fig. 15), velocities
// (Fig. 16) and torques (Fig. 17).
#include <algorithm>
#include <string>
#include <vector>

#include "gnuplot_script.hpp"
#include "tendril/host/analysis/figures.hpp"
#include "tendril/host/analysis/tables.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

const char* const k_colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"};

std::string colour(std::size_t i) {
  return k_colours[i % 6];
}

// Panels of one figure share their plot area, whatever the width of their keys.
const char* const k_margins = "set lmargin at screen 0.07\nset rmargin at screen 0.80\n";

std::string col(const std::string& name) {
  return "\"" + name + "\"";
}

// A horizontal dashed pair of lines at +-limit, titled once.
std::string limit_lines(double limit, const std::string& title) {
  const std::string l = text::sig(limit, 6);
  return ", \\\n     " + l + " with lines dt 2 lw 2 lc rgb '#000000' title " + gp_string(title) +
         ", \\\n     -" + l + " with lines dt 2 lw 2 lc rgb '#000000' notitle";
}

std::string velocity_body(const Arm& arm, const StudyResult& r) {
  const std::string csv = gp_string(r.spec.name + ".csv");
  const std::vector<JointInfo>& joints = arm.joints();
  const std::vector<DriveInfo>& drives = arm.drives();
  std::string s =
      "set multiplot layout 3,1 title " +
      gp_string(arm.name() + ", " + r.spec.title + ": velocities (cf. the paper's Fig. 16)") + "\n";
  s += "set xrange [0:" + text::sig(r.duration_s, 9) + "]\nset xlabel 't (s)'\n";
  s += "set key outside right top\n" + std::string(k_margins);
  s += "set title 'A: endpoint velocity'\nset ylabel 'm/s'\n";
  const char* comps[4] = {"vx_mm_s", "vy_mm_s", "vz_mm_s", "speed_mm_s"};
  const char* names[4] = {"vx", "vy", "vz", "|v|"};
  s += "plot ";
  for (int c = 0; c < 4; ++c)
    s += std::string(c ? ", \\\n     " : "") + (c ? "''" : csv) + " using \"t_s\":(column(" +
         col(comps[c]) + ")/1000) with lines lw 2 lc rgb '" +
         (c == 3 ? std::string("#000000' dt 3") : colour(c) + "'") + " title '" + names[c] + "'";
  s += "\n";
  s += "set title 'B: joint rates by J^-1 (lines) and by differences of the IK angles (points)'\n";
  s += "set ylabel 'rad/s'\nplot ";
  const std::size_t every = r.samples.size() >= 100 ? r.samples.size() / 50 : 1;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    s += std::string(j ? ", \\\n     " : "") + (j ? "''" : csv) +
         " using \"t_s\":" + col(rate_column(joints[j], "jinv")) + " with lines lw 2 lc rgb '" +
         colour(j) + "' title " + gp_string(joints[j].name) +
         ", \\\n     '' using \"t_s\":" + col(rate_column(joints[j], "fd")) + " every " +
         std::to_string(every) + " with points pt 6 ps 0.8 lc rgb '" + colour(j) + "' notitle";
  }
  s += "\n";
  s += "set title 'C: drive-axis rates (what the motors turn) against the motor limit'\n";
  s += "set ylabel 'rad/s'\nplot ";
  for (std::size_t d = 0; d < drives.size(); ++d)
    s += std::string(d ? ", \\\n     " : "") + (d ? "''" : csv) +
         " using \"t_s\":" + col(drive_rate_column(drives[d])) + " with lines lw 2 lc rgb '" +
         colour(d) + "' title " + gp_string(drives[d].name);
  if (!drives.empty())
    s +=
        limit_lines(drives[0].max_speed, "limit " + text::fixed(drives[0].max_speed, 4) + " rad/s");
  s += "\nunset multiplot\n";
  return s;
}

std::string torque_body(const Arm& arm, const StudyResult& r) {
  const std::string csv = gp_string(r.spec.name + ".csv");
  const std::vector<JointInfo>& joints = arm.joints();
  const std::vector<DriveInfo>& drives = arm.drives();
  const Point& f = r.spec.force_n;
  std::string s = "set multiplot layout 2,1 title " +
                  gp_string(arm.name() + ", " + r.spec.title + ": static torques for f = (" +
                            text::fixed(f[0], 3) + ", " + text::fixed(f[1], 3) + ", " +
                            text::fixed(f[2], 3) + ") N (cf. the paper's Fig. 17)") +
                  "\n";
  s += "set xrange [0:" + text::sig(r.duration_s, 9) + "]\nset xlabel 't (s)'\n";
  s += "set key outside right top\nset ylabel 'N m'\n" + std::string(k_margins);
  const double limit = drives.empty() ? 0 : drives[0].max_effort;
  const std::string limit_title = "motor limit " + text::fixed(limit, 3) + " N m";
  s += "set title 'A: joint torques J^T f (what the paper plots as motor torques)'\nplot ";
  for (std::size_t j = 0; j < joints.size(); ++j)
    s += std::string(j ? ", \\\n     " : "") + (j ? "''" : csv) +
         " using \"t_s\":" + col(effort_column(joints[j])) + " with lines lw 2 lc rgb '" +
         colour(j) + "' title " + gp_string(joints[j].name);
  if (!drives.empty()) s += limit_lines(limit, limit_title);
  s += "\nset title 'B: drive-axis torques (what the motors carry)'\nplot ";
  for (std::size_t d = 0; d < drives.size(); ++d)
    s += std::string(d ? ", \\\n     " : "") + (d ? "''" : csv) +
         " using \"t_s\":" + col(drive_effort_column(drives[d])) + " with lines lw 2 lc rgb '" +
         colour(d) + "' title " + gp_string(drives[d].name);
  if (!drives.empty()) s += limit_lines(limit, limit_title);
  s += "\nunset multiplot\n";
  return s;
}

// Ranges that hold every path and every drawn posture, with the same scale on all axes.
std::string pose_ranges(const Arm& arm, const std::vector<StudyResult>& studies) {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  auto take = [&](const Point& p) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a] * 1e3);
      hi[a] = std::max(hi[a], p[a] * 1e3);
    }
  };
  for (const StudyResult& r : studies) {
    for (const StudySample& s : r.samples) take(s.p_m);
    for (std::size_t k : pose_samples(r))
      if (r.samples[k].reached)
        for (const Point& p : arm.skeleton(r.samples[k].q)) take(p);
  }
  // y spans at least the other axes' half-width, so a path in y = 0 is not a degenerate range.
  const double half = std::max({hi[0] - lo[0], hi[2] - lo[2]}) / 4;
  lo[1] = std::min(lo[1], -half);
  hi[1] = std::max(hi[1], half);
  const char* axis[3] = {"x", "y", "z"};
  std::string s;
  for (int a = 0; a < 3; ++a) {
    const double pad = 0.05 * (hi[a] - lo[a]);
    s += "set " + std::string(axis[a]) + "range [" + text::fixed(lo[a] - pad, 0) + ":" +
         text::fixed(hi[a] + pad, 0) + "]\n";
  }
  return s;
}

std::string poses_body(const Arm& arm, const std::vector<StudyResult>& studies,
                       const std::string& kind) {
  std::string s = "set multiplot layout 1," + std::to_string(studies.size()) + " title " +
                  gp_string(arm.name() + ": postures at three points of each " + kind +
                            " (IK for the angles, FK for the joints; cf. the paper's Fig. 15)") +
                  "\n";
  s += pose_ranges(arm, studies);
  s += "set view equal xyz\nset view 66, 28\nset xyplane at 0\n";
  s += "set xlabel 'x (mm)'\nset ylabel 'y (mm)'\nset zlabel 'z (mm)' rotate parallel\n";
  s += "set key at screen 0.5, 0.05 center horizontal maxrows 1 width 2\n";
  for (std::size_t i = 0; i < studies.size(); ++i) {
    const StudyResult& r = studies[i];
    if (i == 1) s += "unset key\n";
    const std::string csv = gp_string(r.spec.name + ".csv");
    s += "set title " + gp_string(r.spec.title) + "\n";
    s += "splot " + csv + " using \"x_mm\":\"y_mm\":\"z_mm\" with lines lw 2 lc rgb '#1f77b4' " +
         "title 'target path', \\\n";
    s += "      '' using \"x_mm\":\"y_mm\":(strlen(strcol(\"outside_range\")) > 0 ? " +
         std::string("column(\"z_mm\") : NaN) with points pt 7 ps 0.6 lc rgb '#d62728' ") +
         "title 'target outside a joint range', \\\n";
    s += "      " + gp_string(r.spec.name + "_poses.csv") +
         " using \"x_mm\":\"y_mm\":\"z_mm\" with linespoints lw 3 pt 7 ps 1 lc rgb '#333333' " +
         "title 'arm at t = 0, T/3, 2T/3'\n";
  }
  s += "unset multiplot\n";
  return s;
}

}  // namespace

std::vector<std::string> write_study_figures(const Arm& arm,
                                             const std::vector<StudyResult>& studies,
                                             const std::string& kind,
                                             const std::filesystem::path& dir) {
  std::vector<std::string> files;
  auto add = [&](const std::vector<std::string>& f) {
    files.insert(files.end(), f.begin(), f.end());
  };
  const int width = 700 * static_cast<int>(std::max<std::size_t>(studies.size(), 1)) + 100;
  add(render_figure(dir, kind + "_poses", width, 760, poses_body(arm, studies, kind)));
  for (const StudyResult& r : studies) {
    add(render_figure(dir, r.spec.name + "_velocity", 1300, 1200, velocity_body(arm, r)));
    add(render_figure(dir, r.spec.name + "_torque", 1300, 850, torque_body(arm, r)));
  }
  return files;
}

}  // namespace tendril::host::analysis
