// The tracking experiment's figures (figures.hpp): paths in their planes, errors over time,
// joint and drive-axis rates.
#include <string>
#include <vector>

#include "analysis/gnuplot_script.hpp"
#include "analysis/text_format.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/host/experiments/figures.hpp"
#include "tendril/host/experiments/tables.hpp"

namespace tendril::host::experiments {

namespace {

using analysis::gp_string;
using analysis::render_figure;
namespace text = analysis::text;

const char* const k_colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"};
const char* const k_axis_names[3] = {"x", "y", "z"};

// "<prefix><i><suffix>", built by appending (GCC 12 warns falsely on "A" + std::to_string(i)).
std::string numbered(const char* prefix, int i, const std::string& suffix) {
  std::string s(prefix);
  s += std::to_string(i);
  s += suffix;
  return s;
}

std::string col(const std::string& name) {
  return "column(\"" + name + "\")";
}

// A column during the shape phase only (NaN elsewhere, so gnuplot leaves a gap).
std::string in_shape(const std::string& name) {
  return "(" + col("phase") + " == 1 ? " + col(name) + " : NaN)";
}

std::vector<const TrackingRun*> runs_of(const CircleResult& r, std::size_t shape) {
  std::vector<const TrackingRun*> out;
  for (std::size_t c = 0; c < r.configs.size(); ++c) {
    const TrackingRun& run = r.run(shape, c);
    if (!run.records.empty() && run.shape_end_s > run.shape_start_s) out.push_back(&run);
  }
  return out;
}

std::string path_body(const ShapeSpec& s, const std::vector<const TrackingRun*>& runs) {
  const std::string u = k_axis_names[s.plane[0]], v = k_axis_names[s.plane[1]];
  std::string b = "set multiplot layout 1," + std::to_string(runs.size()) + " title " +
                  gp_string(s.title + ": commanded and measured paths") + "\n";
  b += "set size ratio -1\nset xlabel " + gp_string(u + " (mm)") + "\nset ylabel " +
       gp_string(v + " (mm)") + "\nset key below\n";
  for (const TrackingRun* r : runs) {
    const std::string csv = gp_string(tracking_csv(*r));
    b += "set title " +
         gp_string(r->config.title + ": RMSE " + text::fixed(r->true_error.rmse * 1e3, 2) +
                   " mm, max " + text::fixed(r->true_error.max * 1e3, 2) + " mm") +
         "\n";
    b += "plot " + csv + " using " + in_shape("plane_u_target_mm") + ":" +
         in_shape("plane_v_target_mm") +
         " with lines lw 3 lc rgb '#999999' title 'commanded', \\\n";
    b += "     '' using " + in_shape("plane_u_true_mm") + ":" + in_shape("plane_v_true_mm") +
         " with lines lw 1.5 lc rgb '#1f77b4' title 'measured (true endpoint)', \\\n";
    b += "     '' using " + in_shape("plane_u_encoder_mm") + ":" + in_shape("plane_v_encoder_mm") +
         " with lines lw 1 dt 2 lc rgb '#d62728' title 'as the encoders see it'\n";
  }
  b += "unset multiplot\n";
  return b;
}

std::string error_body(const ShapeSpec& s, const std::vector<const TrackingRun*>& runs) {
  std::string b = "set multiplot layout " + std::to_string(runs.size()) + ",1 title " +
                  gp_string(s.title + ": endpoint error over the shape") + "\n";
  b += "set xlabel 't from the shape''s start (s)'\nset ylabel 'mm'\nset key outside right top\n";
  b += "set lmargin at screen 0.08\nset rmargin at screen 0.75\n";
  for (const TrackingRun* r : runs) {
    const std::string csv = gp_string(tracking_csv(*r));
    b += "set xrange [0:" + text::sig(r->shape_end_s - r->shape_start_s, 6) + "]\n";
    b += "set title " + gp_string(r->config.title) + "\n";
    b += "plot " + csv + " using \"t_rel_s\":" + in_shape("err_true_mm") +
         " with lines lw 2 lc rgb '#1f77b4' title 'true endpoint - target', \\\n";
    b += "     '' using \"t_rel_s\":" + in_shape("err_encoder_mm") +
         " with lines lw 1 dt 2 lc rgb '#d62728' title 'encoder view - target', \\\n";
    b += "     '' using \"t_rel_s\":" + in_shape("err_path_mm") +
         " with lines lw 1.5 lc rgb '#2ca02c' title 'distance from the shape'\n";
  }
  b += "unset multiplot\n";
  return b;
}

std::string velocity_body(const ShapeSpec& s, const std::vector<const TrackingRun*>& runs) {
  const double limit = worm3dof::max_axis_speed_rad_s(worm3dof::default_model<double>());
  std::string b = "set multiplot layout " + std::to_string(runs.size() + 1) + ",1 title " +
                  gp_string(s.title + ": velocities (cf. the paper's Fig. 16B)") + "\n";
  b +=
      "set xlabel 't from the shape''s start (s)'\nset ylabel 'rad/s'\nset key outside right top\n";
  b += "set lmargin at screen 0.08\nset rmargin at screen 0.75\n";
  const double d = runs.front()->shape_end_s - runs.front()->shape_start_s;
  b += "set xrange [0:" + text::sig(d, 6) + "]\n";
  for (const TrackingRun* r : runs) {
    const std::string csv = gp_string(tracking_csv(*r));
    b +=
        "set title " +
        gp_string(r->config.title + ": joint rates, measured (lines) and " + "commanded (dashed)") +
        "\n";
    b += "plot ";
    for (int j = 1; j <= 4; ++j) {
      const std::string n = numbered("theta", j, "");
      b += std::string(j > 1 ? ", \\\n     " : "") + (j > 1 ? "''" : csv) +
           " using \"t_rel_s\":" + in_shape(n + "_rate_rad_s") + " with lines lw 2 lc rgb '" +
           k_colours[j - 1] + "' title '" + n +
           "', \\\n     '' using \"t_rel_s\":" + in_shape(n + "_set_rate_rad_s") +
           " with lines lw 1 dt 2 lc rgb '" + k_colours[j - 1] + "' notitle";
    }
    b += "\n";
  }
  b += "set title 'drive axes (what the motors turn), measured, against the motor limit'\nplot ";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string csv = gp_string(tracking_csv(*runs[k]));
    for (int a = 1; a <= 3; ++a)
      b += std::string(k + a > 1 ? ", \\\n     " : "") + csv +
           " using \"t_rel_s\":" + in_shape(numbered("A", a, "_rate_rad_s")) + " with lines lw " +
           (k == 0 ? "1 dt 2" : "2") + " lc rgb '" + k_colours[a - 1] + "' title " +
           gp_string(numbered("A", a, " " + runs[k]->config.id));
  }
  const std::string l = text::sig(limit, 6);
  b += ", \\\n     " + l + " with lines lw 2 dt 3 lc rgb '#000000' title " +
       gp_string("limit " + text::fixed(limit, 4) + " rad/s") + ", \\\n     -" + l +
       " with lines lw 2 dt 3 lc rgb '#000000' notitle\n";
  b += "unset multiplot\n";
  return b;
}

}  // namespace

std::vector<std::string> write_circle_figures(const CircleResult& r,
                                              const std::filesystem::path& dir) {
  std::vector<std::string> files;
  auto add = [&](const std::vector<std::string>& f) {
    files.insert(files.end(), f.begin(), f.end());
  };
  for (std::size_t s = 0; s < r.shapes.size(); ++s) {
    const std::vector<const TrackingRun*> runs = runs_of(r, s);
    if (runs.empty()) continue;
    const ShapeSpec& shape = r.shapes[s];
    const int w = 620 * static_cast<int>(runs.size()) + 80;
    add(render_figure(dir, shape.id + "_path", w, 700, path_body(shape, runs)));
    add(render_figure(dir, shape.id + "_error", 1200, 380 * static_cast<int>(runs.size()) + 60,
                      error_body(shape, runs)));
    add(render_figure(dir, shape.id + "_velocity", 1200,
                      330 * static_cast<int>(runs.size() + 1) + 60, velocity_body(shape, runs)));
  }
  return files;
}

}  // namespace tendril::host::experiments
