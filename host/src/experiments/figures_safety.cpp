// The hold, collision and repeatability experiments' figures (figures.hpp).
#include <string>
#include <vector>

#include "analysis/gnuplot_script.hpp"
#include "analysis/text_format.hpp"
#include "tendril/host/experiments/figures.hpp"
#include "tendril/host/experiments/tables.hpp"

namespace tendril::host::experiments {

namespace {

using analysis::gp_string;
using analysis::render_figure;
namespace text = analysis::text;

const char* const k_colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};

// Three series per motor from one table, e.g. I1_a, I2_a, I3_a.
std::string per_motor(const std::string& csv, const std::string& prefix, const std::string& suffix,
                      const std::string& title, bool first) {
  std::string b;
  for (int i = 1; i <= 3; ++i)
    b += std::string(first && i == 1 ? "" : ", \\\n     ") + (first && i == 1 ? csv : "''") +
         " using \"t_rel_s\":\"" + prefix + std::to_string(i) + suffix +
         "\" with lines lw 2 lc rgb '" + k_colours[i - 1] + "' title " +
         gp_string(title + " " + std::to_string(i));
  return b;
}

std::string hold_body(const HoldResult& h) {
  const std::string csv = gp_string("hold.csv");
  std::string b = "set multiplot layout 3,1 title " +
                  gp_string("power off mid-move with " + text::fixed(h.payload_kg, 1) +
                            " kg at the endpoint (t = 0: the supply goes off)") +
                  "\n";
  b += "set xlabel 't from the cut (s)'\nset key outside right top\n";
  b += "set lmargin at screen 0.09\nset rmargin at screen 0.75\n";
  b += "set xrange [-0.3:" + text::sig(h.window_start_s() - h.cut_s + h.window_s, 6) + "]\n";
  b += "set arrow from " + text::sig(h.window_start_s() - h.cut_s, 6) + ", graph 0 to " +
       text::sig(h.window_start_s() - h.cut_s, 6) + ", graph 1 nohead dt 2 lc rgb '#000000'\n";
  b += "set title 'A: true endpoint, distance from where it was at the cut'\nset ylabel 'um'\n";
  b += "plot " + csv +
       " using \"t_rel_s\":\"moved_since_cut_um\" with lines lw 2 lc rgb '#1f77b4' title "
       "'moved since the cut'\n";
  b += "set title " +
       gp_string("B: drift in the hold window (from the dashed line): largest " +
                 text::fixed(h.drift_m * 1e6, 4) + " um") +
       "\nset ylabel 'um'\n";
  b += "plot " + csv +
       " using \"t_rel_s\":\"drift_true_um\" with lines lw 2 lc rgb '#1f77b4' title 'true "
       "endpoint', \\\n     '' using \"t_rel_s\":\"drift_encoder_um\" with lines lw 1 dt 2 lc "
       "rgb '#d62728' title 'encoder view'\n";
  b += "set title 'C: motor currents'\nset ylabel 'A'\nplot " +
       per_motor(csv, "I", "_a", "motor", true) + "\n";
  b += "unset multiplot\n";
  return b;
}

std::string collision_body(const CollisionRun& r) {
  const std::string csv = gp_string(collision_csv(r));
  const std::string det =
      r.detected ? "stopped " + text::fixed(r.detection_s() * 1e3, 1) + " ms after contact"
                 : std::string("not stopped by an alarm");
  std::string b = "set multiplot layout 3,1 title " +
                  gp_string(r.scenario.id + ", " + r.config.title + ": " + det +
                            " (t = 0: contact; dashed: outputs off)") +
                  "\n";
  b += "set xlabel 't from contact (s)'\nset key outside right top\n";
  b += "set lmargin at screen 0.09\nset rmargin at screen 0.75\n";
  b += "set xrange [-0.05:0.25]\n";
  if (r.stopped)
    b += "set arrow from " + text::sig(r.outputs_off_s - r.contact_s, 6) + ", graph 0 to " +
         text::sig(r.outputs_off_s - r.contact_s, 6) +
         ", graph 1 nohead dt 2 lw 2 lc rgb '#000000'\n";
  b += "set arrow from 0, graph 0 to 0, graph 1 nohead lc rgb '#d62728'\n";
  b += "set title " +
       gp_string("A: contact force (peak " + text::fixed(r.peak_force_n, 1) + " N)") +
       "\nset ylabel 'N'\n";
  b += "plot " + csv +
       " using \"t_rel_s\":\"contact_n\" with lines lw 2 lc rgb '#d62728' title 'contact force'\n";
  b += "set title 'B: motor currents'\nset ylabel 'A'\nplot " +
       per_motor(csv, "I", "_a", "motor", true) + "\n";
  const std::string l = text::sig(r.threshold_v, 6);
  b += "set title 'C: collision residual (effort - prediction, filtered) against its threshold'\n";
  b += "set ylabel 'V'\nplot " + per_motor(csv, "residual", "_v", "motor", true) + ", \\\n     " +
       l + " with lines dt 2 lw 2 lc rgb '#000000' title " +
       gp_string("threshold " + text::fixed(r.threshold_v, 1) + " V") + ", \\\n     -" + l +
       " with lines dt 2 lw 2 lc rgb '#000000' notitle\n";
  b += "unset multiplot\n";
  return b;
}

std::string repeatability_body(const RepeatabilityResult& r) {
  const RepeatabilitySeries& s = r.main;
  const std::string csv = gp_string(repeatability_csv(s));
  std::string b = "set multiplot layout 2,1 title " +
                  gp_string(std::to_string(s.completed) + " returns to one point, backlash " +
                            text::fixed(s.backlash_deg, 2) +
                            " deg at each joint (cf. the LingXtend paper's "
                            "Fig. 16)") +
                  "\n";
  b += "set xlabel 'trial'\nset key outside right top\nset ylabel 'um'\n";
  b += "set lmargin at screen 0.09\nset rmargin at screen 0.75\n";
  b += "set xrange [0.5:" + std::to_string(s.trials.size()) + ".5]\n";
  b += "set title 'A: deviation of the true endpoint from the mean of all trials'\nplot ";
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    b += std::string(a ? ", \\\n     ''" : csv) + " using \"trial\":\"dev_" + axes[a] +
         "_um\" with linespoints lw 2 pt 7 lc rgb '" + k_colours[a] + "' title '" + axes[a] + "'";
  b += "\n";
  b += "set title " +
       gp_string("B: distance from the barycentre; RP = mean + 3 sd = " +
                 text::fixed(s.true_rp.rp * 1e6, 1) + " um (true), " +
                 text::fixed(s.encoder_rp.rp * 1e6, 1) + " um (encoders)") +
       "\n";
  b += "plot " + csv +
       " using \"trial\":\"dist_um\" with linespoints lw 2 pt 7 lc rgb '#1f77b4' title "
       "'true endpoint', \\\n     '' using \"trial\":\"enc_dist_um\" with linespoints lw "
       "1 pt 6 dt 2 lc rgb '#d62728' title 'encoder view', \\\n     " +
       text::sig(s.true_rp.rp * 1e6, 6) +
       " with lines dt 2 lw 2 lc rgb '#000000' title 'RP (true)'\n";
  b += "unset multiplot\n";
  return b;
}

}  // namespace

std::vector<std::string> write_hold_figures(const HoldResult& h, const std::filesystem::path& dir) {
  if (h.records.empty()) return {};
  return render_figure(dir, "hold", 1200, 1000, hold_body(h));
}

std::vector<std::string> write_collision_figures(const CollisionResult& res,
                                                 const std::filesystem::path& dir) {
  std::vector<std::string> files;
  for (const CollisionRun& r : res.runs) {
    if (!r.contact) continue;
    const std::vector<std::string> f = render_figure(
        dir, "collision_" + r.scenario.id + "_" + r.config.id, 1200, 1000, collision_body(r));
    files.insert(files.end(), f.begin(), f.end());
  }
  return files;
}

std::vector<std::string> write_repeatability_figures(const RepeatabilityResult& r,
                                                     const std::filesystem::path& dir) {
  if (r.main.completed < 2) return {};
  return render_figure(dir, "repeatability", 1200, 800, repeatability_body(r));
}

}  // namespace tendril::host::experiments
