// The experiments' report, one section per experiment (report_sections.hpp).
#include "report_sections.hpp"

#include <cmath>

#include "analysis/markdown.hpp"
#include "analysis/text_format.hpp"
#include "tendril/host/experiments/setup.hpp"
#include "tendril/host/experiments/tables.hpp"

namespace tendril::host::experiments::report {

namespace md = analysis::md;
namespace text = analysis::text;

std::string mm(double m, int decimals) {
  return text::fixed(m * 1e3, decimals) + " mm";
}
std::string um(double m, int decimals) {
  return text::fixed(m * 1e6, decimals) + " µm";
}
std::string ms(double s, int decimals) {
  return text::fixed(s * 1e3, decimals) + " ms";
}

namespace {

std::string figure(const std::string& stem, const std::string& caption, bool figures) {
  if (!figures) return "";
  return "![" + caption + "](" + stem + ".png)\n\n";
}

std::string outcome(const TrackingRun& r) {
  if (r.reply != "ok") return "refused: `" + r.reply + "`";
  if (r.end == RunEnd::Alarm) return "alarm: `" + r.alarm + "`";
  if (r.end == RunEnd::Timeout) return "did not finish";
  return "completed";
}

std::string rad_s(const Vec3d& v) {
  return text::fixed(v[0], 3) + ", " + text::fixed(v[1], 3) + ", " + text::fixed(v[2], 3);
}

}  // namespace

double rmse_ratio(const CircleResult& r, std::size_t shape) {
  if (r.configs.size() < 2) return 0;
  const TrackingRun& pd = r.run(shape, 0);
  const TrackingRun& ours = r.run(shape, 1);
  if (!pd.completed() || !ours.completed() || !(ours.true_error.rmse > 0)) return 0;
  return pd.true_error.rmse / ours.true_error.rmse;
}

std::string tracking_section(const CircleResult& r, bool figures) {
  std::string s = "## 1. Tracking the stored shapes\n\n";
  s += "The paper's circles (section 8.1: radius 150 mm about (475, 0, 600) mm, one revolution "
       "in 2 s, 471 mm/s) and Tendril's 200 mm square, each sent as its `run` line to a fresh "
       "arm. The controller times each shape as one S-curve along its length (start and end at "
       "rest; path acceleration 2 m/s², jerk 20 m/s³), so a revolution takes 2.34 s. The "
       "statistics cover the shape itself (from the first cycle in state `tracking` for the "
       "planned duration), not the approach line or the settling after it. *True* is the "
       "plant's endpoint against the controller's target at the same cycle, *encoder* is the "
       "controller's own forward kinematics of its encoder counts against the same target, "
       "*path* is the true endpoint's distance from the geometric shape.\n\n";
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < r.shapes.size(); ++i) {
    for (std::size_t c = 0; c < r.configs.size(); ++c) {
      const TrackingRun& t = r.run(i, c);
      const bool ok = t.reply == "ok" && !t.records.empty() && t.true_error.samples > 0;
      rows.push_back({r.shapes[i].title, t.config.title, outcome(t),
                      ok ? mm(t.true_error.rmse) : "–", ok ? mm(t.true_error.max) : "–",
                      ok ? mm(t.encoder_error.rmse) : "–", ok ? mm(t.encoder_error.max) : "–",
                      ok ? mm(t.path_error.rmse) : "–", ok ? rad_s(t.peak_axis_rate_rad_s) : "–"});
    }
  }
  s += md::table({"shape", "controller", "outcome", "RMSE true", "max true", "RMSE encoder",
                  "max encoder", "RMSE path", "peak A1, A2, A3 (rad/s)"},
                 rows);
  s += "\n";
  if (r.configs.size() >= 2) {
    s += "Ratio of the RMSE (true endpoint), paper's PD at 100 Hz over Tendril's PID at 1 kHz "
         "(target: at least 3):\n\n";
    std::vector<std::vector<std::string>> ratio_rows;
    for (std::size_t i = 0; i < r.shapes.size(); ++i) {
      const double q = rmse_ratio(r, i);
      ratio_rows.push_back({r.shapes[i].title,
                            q > 0 ? text::fixed(q, 2) + "×" : "– (a run did not complete)",
                            q >= 3 ? "met" : (q > 0 ? "**not met**" : "–")});
    }
    s += md::table({"shape", "RMSE ratio", "≥ 3×"}, ratio_rows) + "\n";
  }
  s += "### The XZ circle\n\n";
  s += "`run circle xz` (the paper's XZ circle) is refused before anything moves:\n\n    " +
       r.xz.paper_refusal + "\n\n";
  s += "At 45° round the wrist would be 574 mm from the shoulder, which needs θ3 = −33.7°, outside "
       "the arm's −145 … −35°; its shoulder and forearm axes would also need 1.886 rad/s, 107 % "
       "of the motors' 1.759 rad/s. Moving the centre does not cure the speed: within 100 mm "
       "towards the base or down, the XZ circle at 2 s a revolution stays at 100 % of the "
       "limits. The nearest feasible one keeps the centre and the 2 s a revolution and shrinks "
       "the radius, in 5 mm steps, until the controller's own trajectory check accepts it with "
       "the margin of the stored XY and YZ circles (their larger peak demand: " +
       text::fixed(r.xz.reference_ratio * 100, 1) +
       " % of the limits): **r = " + mm(r.xz.radius_m, 0) + "** (" +
       text::fixed(r.xz.peak_ratio * 100, 1) +
       " %). The largest radius the check accepts at all is " + mm(r.xz.first_accepted_m, 0) +
       " (" + text::fixed(r.xz.first_accepted_ratio * 100, 1) +
       " %), too close to the motors' limit to leave anything for the feedback. The controller "
       "stores only the paper's circles, so the bench streams this one in point mode (`point x`, "
       "`point z`, one step a control period along the same S-curve timing; `path_accel_mm_s2 "
       "10000` and `speed_mm_s 1000` let point mode's chaser follow); its target therefore lags "
       "the circle a little and cuts inside it, which the path error shows.\n\n";
  for (std::size_t i = 0; i < r.shapes.size(); ++i) {
    const std::string& id = r.shapes[i].id;
    s += figure(id + "_path", r.shapes[i].title + ": paths", figures);
    s += figure(id + "_error", r.shapes[i].title + ": errors", figures);
    s += figure(id + "_velocity", r.shapes[i].title + ": velocities", figures);
  }
  return s;
}

std::string hold_section(const HoldResult& h, bool figures) {
  std::string s = "## 2. Holding with the power off\n\n";
  s += "A fresh arm (" + h.config.title + ") carries " + text::fixed(h.payload_kg, 1) +
       " kg at the endpoint and runs `" + h.move_line + "`; " + text::fixed(h.cut_s, 3) +
       " s into the run, half-way along it, the 24 V supply goes off (`Plant::set_supply_on"
       "(false)`: the bridges source nothing, the currents decay through the diodes, the motors "
       "coast). The drift is measured over a window of " +
       text::fixed(h.window_s, 1) + " s that starts " + text::fixed(h.settle_s, 1) +
       " s after the motors stand still (the links ring out on the belts in between).\n\n";
  std::vector<std::vector<std::string>> rows = {
      {"motors at rest after the cut", h.came_to_rest ? ms(h.rest_s - h.cut_s) : "not within 3 s"},
      {"endpoint coast, cut to rest", mm(h.coast_m, 3)},
      {"ring-out on the belts after rest (largest movement)", um(h.ring_m, 1)},
      {"**drift in the hold window, true endpoint**", "**" + um(h.drift_m, 4) + "**"},
      {"drift in the hold window, encoder view", um(h.encoder_drift_m, 4)},
      {"encoder view − true endpoint at the end (belts stretched by the load)",
       mm(h.encoder_gap_m, 3)},
      {"controller's alarm", h.alarm.empty() ? "none" : "`" + h.alarm + "`"},
      {"alarm after the cut", h.alarmed ? ms(h.alarm_after_cut_s) : "–"},
  };
  s += md::table({"measure", "value"}, rows) + "\n";
  s += "Status at the end:\n\n    " + h.status_line + "\n\n";
  s += figure("hold", "power off mid-move", figures);
  return s;
}

std::string collision_section(const CollisionResult& r, bool figures) {
  std::string s = "## 3. Collisions\n\n";
  s += "Contact is the instant the endpoint enters the obstacle (the first non-zero contact "
       "force), interpolated between control cycles from the penetration depth; *outputs off* "
       "is the first cycle after it that ends with every bridge disabled (the controller has "
       "latched an alarm; `outputs_off()` disables the bridges in the same cycle). The "
       "obstacles are spring-dampers (20 N/mm, 50 N s/m).\n\n";
  for (const CollisionScenario& sc : r.scenarios) s += "- **" + sc.id + "**: " + sc.title + "\n";
  s += "\n";
  std::vector<std::vector<std::string>> rows;
  for (const CollisionRun& c : r.runs) {
    const bool both = c.contact && c.stopped;
    rows.push_back(
        {c.scenario.id, c.config.title, text::fixed(c.threshold_v, 1) + " V",
         c.contact ? text::fixed(c.contact_s, 4) + " s" : "no contact",
         both ? (c.detected ? "**" + ms(c.detection_s()) + "**" : "not detected (motion ended)")
              : "–",
         both ? ms(c.currents_off_s - c.contact_s) : "–",
         both ? ms(c.motors_still_s - c.contact_s) : "–",
         c.contact ? text::fixed(c.force_at_stop_n, 1) + " N" : "–",
         c.contact ? text::fixed(c.peak_force_n, 1) + " N" : "–",
         c.contact ? mm(c.max_penetration_m, 2) : "–",
         c.alarm.empty() ? "none" : "`" + c.alarm + "`"});
  }
  s += md::table({"scenario", "controller", "threshold", "contact at", "contact → outputs off",
                  "→ currents < 10 mA", "→ motors still", "force at the stop", "peak force",
                  "deepest", "alarm"},
                 rows);
  s += "\nTarget: outputs off within 20 ms of contact at 1 kHz.\n\n";
  for (const CollisionRun& c : r.runs)
    if (c.contact)
      s += figure("collision_" + c.scenario.id + "_" + c.config.id,
                  c.scenario.id + ", " + c.config.title, figures);
  return s;
}

std::string repeatability_section(const RepeatabilityResult& r, bool figures) {
  const RepeatabilityOptions& o = r.options;
  std::string s = "## 4. Repeatability\n\n";
  s += "As the LingXtend paper tests it (section IV.B: 20 trials at 150 mm/s, the spread of the "
       "reached positions) and ISO 9283 defines it: of the n positions P_j reached for one "
       "commanded point, the barycentre P̄, each distance l_j = |P_j − P̄|, their mean l̄ and "
       "sample standard deviation S_l, and **RP = l̄ + 3 S_l**. The arm (" +
       r.config.title + ") moves from the start (" + mm(r.start_m[0], 0) + ", " +
       mm(r.start_m[1], 0) + ", " + mm(r.start_m[2], 0) + ") to the point (" + mm(r.point_m[0], 0) +
       ", " + mm(r.point_m[1], 0) + ", " + mm(r.point_m[2], 0) + ") and back, " +
       std::to_string(o.trials) + " times at " + text::fixed(r.speed_mm_s, 0) +
       " mm/s; each position is the true endpoint (the dial indicator) averaged over 50 ms at "
       "rest, 0.2 s after the motion ended, and beside it the encoder view.\n\n";
  s += "Assumptions (the plant is deterministic and has no sensor noise): **backlash " +
       text::fixed(o.backlash_deg, 2) +
       "° at each joint** (a dead band between gearbox and joint pulley, invisible to the "
       "encoders); a seeded random force (seed " +
       std::to_string(o.seed) +
       ") uniform in a ball "
       "of " +
       text::fixed(o.disturbance_n, 1) +
       " N on the endpoint during the move out and the "
       "first " +
       text::fixed(o.release_s, 1) +
       " s of the return, standing for the varying "
       "friction and contact loads of a real arm, so that each trial takes up the backlash "
       "differently; the controller's in-position band (0.05° at the axes); the encoders' "
       "quantisation (0.0175° at the joint).\n\n";
  std::vector<std::vector<std::string>> rows;
  std::vector<const RepeatabilitySeries*> all = {&r.main};
  for (const RepeatabilitySeries& x : r.reference) all.push_back(&x);
  for (const RepeatabilitySeries* x : all) {
    const bool ok = x->completed >= 2;
    rows.push_back({text::fixed(x->backlash_deg, 2) + "°",
                    std::to_string(x->completed) + " of " + std::to_string(x->trials.size()),
                    ok ? "**" + um(x->true_rp.rp) + "**" : "–",
                    ok ? um(x->true_rp.mean_distance) : "–", ok ? um(x->true_rp.sd_distance) : "–",
                    ok ? um(x->true_rp.axis_sd[0]) + ", " + um(x->true_rp.axis_sd[1]) + ", " +
                             um(x->true_rp.axis_sd[2])
                       : "–",
                    ok ? um(x->encoder_rp.rp) : "–", ok ? um(x->accuracy_m) : "–",
                    x->alarm.empty() ? "none" : "`" + x->alarm + "`"});
  }
  s += md::table({"backlash", "trials used", "RP (true)", "l̄", "S_l", "sd x, y, z", "RP (encoders)",
                  "AP: barycentre − point", "alarm"},
                 rows);
  s += "\n";
  s += figure("repeatability", "repeatability", figures);
  return s;
}

}  // namespace tendril::host::experiments::report
