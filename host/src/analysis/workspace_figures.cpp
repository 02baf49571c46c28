// The workspace figures: the paper's Fig. 10 (three orthogonal views with the arm in its
// canonical pose) and the vertical section.
#include <algorithm>
#include <string>
#include <vector>

#include "gnuplot_script.hpp"
#include "tendril/host/analysis/figures.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

// Viridis, from low to high |det J|.
const char* const k_palette =
    "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";
const char* const k_arm_style = "with linespoints lw 4 pt 7 ps 1.4 lc rgb '#d62728'";

// "R_mm" -> "R (mm)".
std::string axis_label(const std::string& column) {
  const std::size_t u = column.rfind('_');
  return u == std::string::npos ? column : column.substr(0, u) + " (" + column.substr(u + 1) + ")";
}

struct View {
  const char* title;
  const char* u;  // column on the horizontal axis
  const char* v;  // column on the vertical axis
};

std::string view_plot(const View& view, bool colour) {
  std::string s = "set title " + gp_string(view.title) + "\n";
  s += std::string("set xlabel '") + view.u[0] + " (mm)'\nset ylabel '" + view.v[0] + " (mm)'\n";
  const std::string pts = "'workspace_points.csv' using \"" + std::string(view.u) + "\":\"" +
                          view.v + "\"" + (colour ? ":\"abs_det_j_m3\"" : "");
  s += "plot " + pts + " with points pt 7 ps 0.3 " + (colour ? "lc palette" : "lc rgb '#3b528b'") +
       " notitle, \\\n";
  s += "     'workspace_arm.csv' using \"" + std::string(view.u) + "\":\"" + view.v + "\" " +
       k_arm_style + " title 'canonical pose'\n";
  return s;
}

}  // namespace

std::vector<std::string> write_workspace_figures(const Arm& arm, const WorkspaceResult& r,
                                                 const std::filesystem::path& dir) {
  const bool colour = r.has_volume_density;
  std::string title = arm.name() + " workspace: " + text::count(r.samples) +
                      " configurations drawn uniformly over the joint ranges (" +
                      text::count(r.plot_points.size()) + " shown)";
  if (colour) title += "; colour: |det J| (m^3), the manipulability";
  std::string body = k_palette;
  body += "set multiplot layout 1,3 title " + gp_string(title) + "\n";
  body += "set size ratio -1\nset key top left opaque box\nunset colorbox\n";
  const View views[3] = {{"A: side view (XZ)", "x_mm", "z_mm"},
                         {"B: top view (XY)", "x_mm", "y_mm"},
                         {"C: front view (YZ)", "y_mm", "z_mm"}};
  for (int i = 0; i < 3; ++i) {
    if (i == 2 && colour) body += "set colorbox\nset cblabel '|det J| (m^3)'\n";
    body += view_plot(views[i], colour);
  }
  body += "unset multiplot\n";
  std::vector<std::string> files = render_figure(dir, "workspace", 1950, 700, body);

  if (r.has_section) {
    const WorkspaceModel& ws = arm.workspace();
    const std::string u = "section_" + ws.section_u_name(), v = "section_" + ws.section_v_name();
    std::string area = text::plus_minus(r.pixels.estimate, r.pixels.bound) + " m^2 (pixels)";
    if (r.has_section_density)
      area = text::plus_minus(r.section_area_m2.estimate, r.section_area_m2.sigma) + " m^2";
    else if (r.has_membership)
      area = text::plus_minus(r.section_hit_or_miss.estimate, r.section_hit_or_miss.sigma) +
             " m^2 (hit or miss)";
    // A rail arm's section is parallel to the rail; a turning arm's is its own plane.
    const char* plane = r.reach_from == ReachFrom::RailLine
                            ? "vertical section parallel to the rail, through C's line"
                            : "vertical section in the arm's plane";
    std::string s = k_palette;
    s += "set size ratio -1\nset key top left opaque box\n";
    s += "set title " + gp_string(arm.name() + ": " + plane + ", area " + area) + "\n";
    s += "set xlabel " + gp_string(axis_label(ws.section_u_name())) + "\nset ylabel " +
         gp_string(axis_label(ws.section_v_name())) + "\n";
    if (colour) s += "set cblabel '|det J| (m^3)'\n";
    s += "plot 'workspace_points.csv' using \"" + u + "\":\"" + v + "\"" +
         (colour ? ":\"abs_det_j_m3\" with points pt 7 ps 0.3 lc palette"
                 : " with points pt 7 ps 0.3 lc rgb '#3b528b'") +
         " notitle, \\\n";
    // The canonical pose lies in the section plane (worm3dof: theta1 = 0; lingxtend: every
    // joint but slider 1's pivot, drawn where it lies along the rail): its x is the section's u.
    s += "     'workspace_arm.csv' using \"x_mm\":\"z_mm\" " + std::string(k_arm_style) +
         " title 'canonical pose'\n";
    // As tall as the section's shape needs beside the title and the axes, at most 900 pixels.
    const double u_span = r.section_u_m.max - r.section_u_m.min;
    const double v_span = r.section_v_m.max - r.section_v_m.min;
    const int height =
        u_span > 0 ? std::clamp(static_cast<int>(1200 * v_span / u_span) + 250, 500, 900) : 900;
    const std::vector<std::string> more = render_figure(dir, "workspace_section", 1200, height, s);
    files.insert(files.end(), more.begin(), more.end());
  }
  return files;
}

}  // namespace tendril::host::analysis
