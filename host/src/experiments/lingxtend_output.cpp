// The LingXtend experiments' files (lingxtend.hpp): one CSV per recorded run, gnuplot figures,
// report.md with the method, the numbers and the paper's.
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/gnuplot_script.hpp"
#include "analysis/text_format.hpp"
#include "tendril/host/analysis/output_files.hpp"
#include "tendril/host/experiments/lingxtend.hpp"

namespace tendril::host::experiments::lx {

namespace {

namespace fs = std::filesystem;
using analysis::CsvWriter;
using analysis::gp_string;
using analysis::render_figure;
namespace text = analysis::text;

const char* const k_axes[6] = {"s1", "s2", "th1", "th2", "th3", "th4"};

// t, each axis true/measured/set position and true/set rate, tips, state.
void write_samples(const fs::path& path, const std::vector<Sample>& rec, double t0,
                   const std::vector<double>* deviation) {
  std::vector<std::string> cols{"t_s"};
  for (int i = 0; i < 6; ++i) {
    const std::string u = i < 2 ? "_mm" : "_deg";
    const std::string r = i < 2 ? "_mm_s" : "_deg_s";
    const std::string a = k_axes[i];
    for (const char* w : {"true_", "meas_", "set_"}) cols.push_back(a + "_" + w + "pos" + u);
    cols.push_back(a + "_true_rate" + r);
    cols.push_back(a + "_set_rate" + r);
  }
  for (const char* c : {"tip_true_x_mm", "tip_true_y_mm", "tip_true_z_mm", "tip_set_x_mm",
                        "tip_set_y_mm", "tip_set_z_mm", "state"})
    cols.push_back(c);
  if (deviation) cols.push_back("deviation_mm");
  CsvWriter w(path, cols);
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const Sample& s = rec[k];
    w.number(s.t_s - t0);
    for (int i = 0; i < 6; ++i) {
      const double f = i < 2 ? 1e3 : 180.0 / M_PI;
      w.number(s.q_true[i] * f).number(s.q_meas[i] * f).number(s.q_set[i] * f);
      w.number(s.qd_true[i] * f).number(s.qd_set[i] * f);
    }
    for (int j = 0; j < 3; ++j) w.number(s.tip_true[j] * 1e3);
    for (int j = 0; j < 3; ++j) w.number(s.tip_set[j] * 1e3);
    w.number(s.state);
    if (deviation) w.number((*deviation)[k] * 1e3);
    w.end_row();
  }
  w.close();
}

double t0_of(const std::vector<Sample>& r) {
  return r.empty() ? 0 : r.front().t_s;
}

std::string col(const std::string& n) {
  return "(column(\"" + n + "\"))";
}

void repeatability_files(const RepeatabilityResult& r, const fs::path& dir, bool figures,
                         std::vector<std::string>& files) {
  CsvWriter w(dir / "lx_repeatability.csv",
              {"series", "trial", "x_mm", "y_mm", "z_mm", "deviation_um", "distance_um"});
  for (const RepeatSeries* s : {&r.slider1, &r.slider2, &r.end}) {
    for (std::size_t k = 0; k < s->positions.size(); ++k) {
      const Vec3d& p = s->positions[k];
      w.text(s->name).number(static_cast<double>(k + 1));
      w.number(p[0] * 1e3).number(p[1] * 1e3).number(p[2] * 1e3);
      w.number(s->iso.deviations[k][0] * 1e6).number(s->iso.distances[k] * 1e6);
      w.end_row();
    }
  }
  w.close();
  files.push_back("lx_repeatability.csv");
  if (!figures) return;
  std::string b =
      "set multiplot layout 1,3 title 'LingXtend repeatability: deviation from the mean, " +
      std::to_string(r.trials) + " trials at 150 mm/s'\n";
  b += "set key off\nset xlabel 'trial'\nset ylabel 'um'\n";
  int idx = 0;
  for (const RepeatSeries* s : {&r.slider1, &r.slider2, &r.end}) {
    const std::string what = idx < 2 ? "6" : "7";  // deviation_um, distance_um
    b += "set title " + gp_string(s->name + ": RP " + text::fixed(s->iso.rp * 1e6, 1) + " um") +
         "\n";
    b += "plot 'lx_repeatability.csv' using (strcol(1) eq " + gp_string(s->name) +
         " ? $2 : NaN):" + what + " with linespoints pt 7 lc rgb '#1f77b4' notitle\n";
    ++idx;
  }
  b += "unset multiplot\n";
  for (const std::string& f : render_figure(dir, "lx_repeatability", 1500, 450, b))
    files.push_back(f);
}

void tracking_files(const TrackingResult& r, const fs::path& dir, bool figures,
                    std::vector<std::string>& files) {
  for (const TrackingRun* run : {&r.linear10, &r.scurve, &r.paper60}) {
    const std::string name = "lx_tracking_" + run->name + ".csv";
    write_samples(dir / name, run->records, t0_of(run->records), &run->deviation_m);
    files.push_back(name);
  }
  if (!figures) return;
  std::string b =
      "set multiplot layout 2,1 title 'LingXtend tracking A(300,200,400) -> B(580,200,400) mm'\n";
  b += "set xlabel 'x (mm)'\nset ylabel 'deviation from the line A-B (mm)'\nset key below\n";
  b += "set title 'the path: distance of the true tip from the planned line'\n";
  b += "plot 'lx_tracking_linear10.csv' using " + col("tip_true_x_mm") + ":" + col("deviation_mm") +
       " with lines lw 1.5 lc rgb '#d62728' title " +
       gp_string("paper's 10 linear points at 1 kHz, path RMSE " +
                 text::fixed(r.linear10.path.rmse * 1e3, 3) + " mm") +
       ", 'lx_tracking_linear10_60hz.csv' using " + col("tip_true_x_mm") + ":" +
       col("deviation_mm") + " with lines lw 1 lc rgb '#ff7f0e' title " +
       gp_string("paper's 10 linear points at 60 Hz, path RMSE " +
                 text::fixed(r.paper60.path.rmse * 1e3, 3) + " mm") +
       ", 'lx_tracking_scurve.csv' using " + col("tip_true_x_mm") + ":" + col("deviation_mm") +
       " with lines lw 1.5 lc rgb '#1f77b4' title " +
       gp_string("continuous S-curve at 1 kHz, path RMSE " +
                 text::fixed(r.scurve.path.rmse * 1e3, 3) + " mm") +
       "\n";
  b += "set title 'planned and actual x over time'\nset xlabel 't (s)'\nset ylabel 'x (mm)'\n";
  b += "plot 'lx_tracking_linear10.csv' using 1:" + col("tip_set_x_mm") +
       " with lines dt 2 lc rgb '#999999' title 'planned (linear10)', '' using 1:" +
       col("tip_true_x_mm") +
       " with lines lc rgb '#d62728' title 'actual (linear10)', "
       "'lx_tracking_scurve.csv' using 1:" +
       col("tip_set_x_mm") +
       " with lines dt 2 lc rgb '#555555' title 'planned (scurve)', '' using 1:" +
       col("tip_true_x_mm") + " with lines lc rgb '#1f77b4' title 'actual (scurve)'\n";
  b += "unset multiplot\n";
  for (const std::string& f : render_figure(dir, "lx_tracking", 1100, 900, b)) files.push_back(f);
}

void slider_files(const SliderResult& r, const fs::path& dir, bool figures,
                  std::vector<std::string>& files) {
  write_samples(dir / "lx_slider.csv", r.records, t0_of(r.records), nullptr);
  files.push_back("lx_slider.csv");
  if (!figures) return;
  std::string b =
      "set multiplot layout 2,1 title 'LingXtend sliders: 300 mm steps at 750 mm/s, segmented PID "
      "(cf. Fig. 18a)'\n";
  b += "set xlabel 't (s)'\nset key below\nset ylabel 'speed (mm/s)'\n";
  b += "plot 'lx_slider.csv' using 1:" + col("s1_true_rate_mm_s") +
       " with lines lc rgb '#1f77b4' title 'slider 1', '' using 1:" + col("s2_true_rate_mm_s") +
       " with lines lc rgb '#ff7f0e' title 'slider 2', '' using 1:" + col("s1_set_rate_mm_s") +
       " with lines dt 2 lc rgb '#999999' title 'commanded'\n";
  b += "set ylabel 'position - target (mm)'\nset yrange [-5:5]\n";
  b += "plot 'lx_slider.csv' using 1:(" + col("s1_true_pos_mm") +
       " - 500) with lines lc rgb '#1f77b4' title 'slider 1', '' using 1:(" +
       col("s2_true_pos_mm") + " - 1000) with lines lc rgb '#ff7f0e' title 'slider 2'\n";
  b += "unset multiplot\n";
  for (const std::string& f : render_figure(dir, "lx_slider", 1100, 900, b)) files.push_back(f);
}

void joint_files(const JointSpeedResult& r, const fs::path& dir, bool figures,
                 std::vector<std::string>& files) {
  write_samples(dir / "lx_joint_speed.csv", r.records, t0_of(r.records), nullptr);
  files.push_back("lx_joint_speed.csv");
  if (!figures) return;
  std::string b = "set title 'LingXtend theta1: speed against angle, 0 -> 90 deg (cf. Fig. 18b)'\n";
  b += "set xlabel 'theta1 (deg)'\nset ylabel 'deg/s'\nset key below\n";
  b += "plot 'lx_joint_speed.csv' using " + col("th1_set_pos_deg") + ":" +
       col("th1_set_rate_deg_s") +
       " with lines dt 2 lw 2 lc rgb '#999999' title 'commanded', '' using " +
       col("th1_true_pos_deg") + ":" + col("th1_true_rate_deg_s") +
       " with lines lc rgb '#1f77b4' title 'measured (joint output)'\n";
  for (const std::string& f : render_figure(dir, "lx_joint_speed", 1000, 600, b))
    files.push_back(f);
}

std::string um(double m) {
  return text::fixed(m * 1e6, 1) + " µm";
}
std::string mm(double m, int d = 3) {
  return text::fixed(m * 1e3, d) + " mm";
}

std::string report(const Results& r, const RunOptions& o) {
  std::string s = "# LingXtend experiments on the virtual arm\n\n";
  s += "Command: `" + o.command + "`" + (r.quick ? " (quick)" : "") + "\n\n";
  s += "The controller (`LingxtendController`, 1 kHz), its CANopen master (5 ms SYNC) and the six "
       "simulated servo axes of docs/simulation.md, in simulated time. True values are the axes' "
       "load positions; the noise and play are the axis model's: 17-bit motor encoders, current-"
       "sense noise, transmission play and stiffness, a breakaway friction drawn anew at each "
       "breakaway (seeded).\n\n";
  if (r.repeatability) {
    const RepeatabilityResult& x = *r.repeatability;
    s += "## Repeatability (IV.B)\n\n" + std::to_string(x.trials) +
         " returns at 150 mm/s to one point per series, the true position averaged over 50 ms "
         "1.5 s after the motion's end. ISO 9283 RP = l̄ + 3 S_l; sd and range of the reached "
         "positions beside it.\n\n| series | paper | RP | sd | range | trials "
         "|\n|---|---|---|---|---|---|\n";
    const char* paper[3] = {"17 µm", "30 µm", "109 µm"};
    int i = 0;
    for (const RepeatSeries* e : {&x.slider1, &x.slider2, &x.end}) {
      s += "| " + e->name + " | " + paper[i++] + " | " + um(e->iso.rp) + " | " + um(e->sd_m) +
           " | " + um(e->range_m) + " | " + std::to_string(e->positions.size()) +
           (e->alarm.empty() ? "" : " (" + e->alarm + ")") + " |\n";
    }
    s += "\n";
  }
  if (r.tracking) {
    const TrackingResult& t = *r.tracking;
    s += "## Trajectory tracking (IV.C)\n\nA (300, 200, 400) → B (580, 200, 400) mm; the deviation "
         "is the true tip's distance to the segment A–B, every control cycle from the command to "
         "0.5 s after the end; the RMSE is over the motion (command to `motion_complete`), the "
         "arrival (the 0.5 s after) apart; lateral: the distance to the line through A and B, "
         "blind to running past B.\n\n| method | paper | path RMSE | max | lateral RMSE | "
         "arrival max | time |\n|---|---|---|---|---|---|---|\n";
    s += "| 10 linear points (the paper's method) at 1 kHz | 0.38 mm | " +
         mm(t.linear10.path.rmse) + " | " + mm(t.linear10.path.max) + " | " +
         mm(t.linear10.lateral.rmse) + " | " + mm(t.linear10.arrival.max) + " | " +
         text::fixed(t.linear10.duration_s, 2) + " s |\n";
    s += "| 10 linear points at 60 Hz, 1/60 s SYNC (the paper's loop) | 0.38 mm | " +
         mm(t.paper60.path.rmse) + " | " + mm(t.paper60.path.max) + " | " +
         mm(t.paper60.lateral.rmse) + " | " + mm(t.paper60.arrival.max) + " | " +
         text::fixed(t.paper60.duration_s, 2) + " s |\n";
    s += "| continuous S-curve (ours) at 1 kHz | — | " + mm(t.scurve.path.rmse) + " | " +
         mm(t.scurve.path.max) + " | " + mm(t.scurve.lateral.rmse) + " | " +
         mm(t.scurve.arrival.max) + " | " + text::fixed(t.scurve.duration_s, 2) + " s |\n\n";
    s += "The paper's reported 0.38 mm over our path RMSE: " + text::fixed(t.reported_ratio(), 2) +
         " (target ≥ 3). The paper's method's path RMSE over ours on this simulated arm: " +
         text::fixed(t.ratio(), 2) + " on the same 1 kHz loop, " + text::fixed(t.paper_ratio(), 2) +
         " with the paper's 60 Hz loop.\n\n";
  }
  if (r.slider) {
    const SliderResult& x = *r.slider;
    s += "## Slider response (Fig. 18a)\n\nBoth sliders 300 mm at the default speed (speed_pct 50, "
         "750 mm/s).\n\n"
         "| slider | peak speed | within 1 mm after | overshoot | within 0.1 mm after | final "
         "error |\n"
         "|---|---|---|---|---|---|\n";
    int i = 1;
    for (const SliderStep* e : {&x.s1, &x.s2}) {
      s += "| " + std::to_string(i++) + " | " + text::fixed(e->peak_speed_m_s * 1e3, 0) +
           " mm/s | " + text::fixed(e->reach_s, 3) + " s | " + mm(e->overshoot_m) + " | " +
           text::fixed(e->settle_s, 3) + " s | " + mm(e->final_error_m) + " |\n";
    }
    s += "\n";
  }
  if (r.joint_speed) {
    const JointSpeedResult& j = *r.joint_speed;
    s += "## Joint speed against angle (Fig. 18b)\n\ntheta1 0 → 90 deg on its S-curve.\n\n"
         "| peak speed | commanded peak | rms speed error | final error |\n|---|---|---|---|\n";
    s += "| " + text::fixed(j.peak_speed_rad_s * 180 / M_PI, 1) + " deg/s | " +
         text::fixed(j.peak_set_rad_s * 180 / M_PI, 1) + " deg/s | " +
         text::fixed(j.rms_speed_error_rad_s * 180 / M_PI, 2) + " deg/s | " +
         text::fixed(j.final_error_rad * 180 / M_PI, 3) + " deg |\n\n";
  }
  s += "Files: ";
  for (const std::string& f : r.files) s += "`" + f + "` ";
  s += "\n";
  return s;
}

}  // namespace

Results run_experiments(const std::vector<Kind>& kinds, const std::filesystem::path& dir,
                        const RunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  analysis::prepare_output_dir(dir);
  Results r;
  r.quick = o.quick;
  std::vector<std::string> files;
  for (Kind k : kinds) {
    switch (k) {
      case Kind::Repeatability:
        r.repeatability = run_repeatability(o.quick ? 5 : 20, o.quick);
        repeatability_files(*r.repeatability, dir, o.figures, files);
        break;
      case Kind::Tracking:
        r.tracking = run_tracking();
        tracking_files(*r.tracking, dir, o.figures, files);
        break;
      case Kind::Slider:
        r.slider = run_slider();
        slider_files(*r.slider, dir, o.figures, files);
        break;
      case Kind::JointSpeed:
        r.joint_speed = run_joint_speed();
        joint_files(*r.joint_speed, dir, o.figures, files);
        break;
    }
  }
  r.files.push_back("report.md");
  r.files.insert(r.files.end(), files.begin(), files.end());
  r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  analysis::write_text_file(dir / "report.md", report(r, o));
  return r;
}

}  // namespace tendril::host::experiments::lx
