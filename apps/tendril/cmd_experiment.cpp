// `tendril experiment circle|hold|collision|repeatability|all --out DIR [--quick]`: the
// worm-drive paper's experiments on the virtual arm (host/experiments, docs/experiments.md).
// Each writes its CSV tables, its figures (PNG and SVG, by gnuplot) and DIR/report.md, and
// prints a summary; this file reads the options, runs the experiments and formats the summary.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cmd_experiment_lingxtend.hpp"
#include "command.hpp"
#include "error.hpp"
#include "numbers.hpp"
#include "tendril/host/analysis/gnuplot.hpp"
#include "tendril/host/analysis/output_files.hpp"
#include "tendril/host/experiments/experiment.hpp"
#include "tendril/host/experiments/setup.hpp"

namespace tendril::cli {

namespace {

namespace ex = host::experiments;
namespace an = host::analysis;

// gnuplot missing or failing: the program's own code, as for `tendril analyze`.
constexpr int k_code_tool_error = 910;
// The RMSE ratio the tracking experiment aims for (paper's PD at 100 Hz over ours at 1 kHz).
constexpr double k_target_ratio = 3.0;
// The collision experiment's target at 1 kHz: outputs off within this long after contact (s).
constexpr double k_target_detection_s = 0.020;

struct ExperimentState {
  CommonOptions common;
  std::string kind, out;
  bool quick = false;
  bool no_figures = false;
};

Json stats_json(const ex::ErrorStats& e) {
  return Json{{"rmse_mm", json_number(e.rmse * 1e3)}, {"max_mm", json_number(e.max * 1e3)}};
}

Json vec_mm(const ex::Vec3d& v) {
  return Json::array({json_number(v[0] * 1e3), json_number(v[1] * 1e3), json_number(v[2] * 1e3)});
}

double rmse_ratio(const ex::CircleResult& c, std::size_t shape) {
  const ex::TrackingRun& pd = c.run(shape, 0);
  const ex::TrackingRun& ours = c.run(shape, 1);
  if (!pd.completed() || !ours.completed() || !(ours.true_error.rmse > 0)) return 0;
  return pd.true_error.rmse / ours.true_error.rmse;
}

void circle_summary(const ex::CircleResult& c, Text& t, Json& j, std::vector<std::string>& warn) {
  t.heading("tracking (RMSE / max, true endpoint; encoder view)");
  Json runs = Json::array();
  for (std::size_t s = 0; s < c.shapes.size(); ++s) {
    for (std::size_t k = 0; k < c.configs.size(); ++k) {
      const ex::TrackingRun& r = c.run(s, k);
      Json o{{"shape", r.shape.id},
             {"config", r.config.id},
             {"reply", r.reply},
             {"completed", r.completed()},
             {"alarm", r.alarm}};
      o["true"] = stats_json(r.true_error);
      o["encoder"] = stats_json(r.encoder_error);
      o["path"] = stats_json(r.path_error);
      runs.push_back(o);
      const std::string label = r.shape.id + " " + r.config.id;
      if (!r.completed()) {
        t.field(label, r.reply != "ok" ? r.reply : (r.alarm.empty() ? "did not finish" : r.alarm));
        warn.push_back("tracking " + label +
                       " did not complete: " + (r.reply != "ok" ? r.reply : r.alarm));
        continue;
      }
      t.field(label, fixed(r.true_error.rmse * 1e3, 2) + " / " + fixed(r.true_error.max * 1e3, 2) +
                         " mm; encoder " + fixed(r.encoder_error.rmse * 1e3, 2) + " / " +
                         fixed(r.encoder_error.max * 1e3, 2) + " mm");
    }
    const double q = rmse_ratio(c, s);
    if (q > 0) {
      t.field("  " + c.shapes[s].id + " ratio", fixed(q, 2) + "x (target >= 3x)");
      if (q < k_target_ratio)
        warn.push_back(c.shapes[s].id + ": RMSE ratio " + fixed(q, 2) + "x, below the 3x target");
    }
  }
  t.field("paper's XZ circle", c.xz.paper_refusal);
  t.field("feasible XZ circle", "r = " + fixed(c.xz.radius_m * 1e3, 0) + " mm at 2 s a revolution");
  j["circle"] = Json{{"runs", runs},
                     {"xz_refusal", c.xz.paper_refusal},
                     {"xz_radius_mm", json_number(c.xz.radius_m * 1e3)}};
}

void hold_summary(const ex::HoldResult& h, Text& t, Json& j) {
  t.heading("hold (power off mid-move, " + fixed(h.payload_kg, 1) + " kg)");
  t.numbers("coast after the cut", {h.coast_m * 1e3}, 3, "mm");
  t.numbers("drift over the window", {h.drift_m * 1e6, h.window_s}, 4, "um, s");
  t.field("controller reports", h.alarm.empty() ? "no alarm" : h.alarm);
  j["hold"] = Json{{"coast_mm", json_number(h.coast_m * 1e3)},
                   {"drift_um", json_number(h.drift_m * 1e6)},
                   {"encoder_drift_um", json_number(h.encoder_drift_m * 1e6)},
                   {"window_s", json_number(h.window_s)},
                   {"alarm", h.alarm}};
}

void collision_summary(const ex::CollisionResult& c, Text& t, Json& j,
                       std::vector<std::string>& warn) {
  t.heading("collision (contact to outputs off)");
  Json runs = Json::array();
  for (const ex::CollisionRun& r : c.runs) {
    const std::string label = r.scenario.id + " " + r.config.id;
    Json o{{"scenario", r.scenario.id},
           {"config", r.config.id},
           {"contact", r.contact},
           {"detected", r.detected},
           {"alarm", r.alarm}};
    o["detection_ms"] = r.contact && r.detected ? Json(json_number(r.detection_s() * 1e3)) : Json();
    o["peak_force_n"] = json_number(r.peak_force_n);
    runs.push_back(o);
    if (!r.contact) {
      t.field(label, "no contact" + (r.alarm.empty() ? std::string() : " (" + r.alarm + ")"));
      continue;
    }
    if (!r.detected) {
      t.field(label, "not stopped by an alarm");
      warn.push_back("collision " + label + ": the contact was not detected");
      continue;
    }
    t.field(label, fixed(r.detection_s() * 1e3, 1) + " ms, peak " + fixed(r.peak_force_n, 1) +
                       " N (alarm " + std::to_string(r.alarm_code) + ")");
    if (r.config.loop_hz == 1000 && r.detection_s() > k_target_detection_s)
      warn.push_back("collision " + label + ": stopped " + fixed(r.detection_s() * 1e3, 1) +
                     " ms after contact, over the 20 ms target");
  }
  j["collision"] = Json{{"runs", runs}};
}

void repeatability_summary(const ex::RepeatabilityResult& r, Text& t, Json& j) {
  const ex::RepeatabilitySeries& s = r.main;
  t.heading("repeatability (ISO 9283 RP, backlash " + fixed(s.backlash_deg, 2) + " deg)");
  t.field("trials", std::to_string(s.completed) + " of " + std::to_string(s.trials.size()));
  if (s.completed >= 2) {
    t.numbers("RP true, encoders", {s.true_rp.rp * 1e6, s.encoder_rp.rp * 1e6}, 1, "um");
    t.numbers("barycentre - point", {s.accuracy_m * 1e6}, 1, "um");
  }
  if (!s.alarm.empty()) t.field("alarm", s.alarm);
  j["repeatability"] = Json{{"trials", s.trials.size()},
                            {"completed", s.completed},
                            {"backlash_deg", json_number(s.backlash_deg)},
                            {"rp_um", json_number(s.true_rp.rp * 1e6)},
                            {"rp_encoder_um", json_number(s.encoder_rp.rp * 1e6)},
                            {"barycentre_mm", vec_mm(s.true_rp.mean)},
                            {"alarm", s.alarm}};
}

bool temporary_lines_in_force(const ex::Results& r) {
  std::vector<ex::LoopConfig> used;
  if (r.circle)
    for (const ex::LoopConfig& c : r.circle->configs) used.push_back({c});
  if (r.hold) used.push_back({r.hold->config});
  if (r.collision)
    for (const ex::LoopConfig& c : r.collision->configs) used.push_back({c});
  if (r.repeatability) used.push_back({r.repeatability->config});
  for (const ex::LoopConfig& c : used)
    for (const ex::SetupLine& l : ex::setup_lines(c))
      if (l.temporary) return true;
  return false;
}

Output run_experiment(const ExperimentState& st, const Arm& arm) {
  const std::string kind(trim(st.kind));
  if (arm.name == "lingxtend") {
    if (!st.common.arm.model_file.empty())
      throw CliError::input(
          "experiment runs the controller's built-in lingxtend model; --model is not used");
    return run_lingxtend_experiment(kind, unguard(st.out), st.quick, st.no_figures, arm);
  }
  const std::optional<std::vector<ex::Kind>> kinds = ex::parse_kinds(kind);
  if (!kinds)
    throw CliError::input("unknown experiment '" + kind +
                          "' (experiments: circle, hold, collision, repeatability, all)");
  if (arm.name != "worm3dof")
    throw CliError::input("experiment runs on the virtual worm3dof arm only, not '" + arm.name +
                          "'");
  if (!st.common.arm.model_file.empty())
    throw CliError::input(
        "experiment runs the controller's built-in worm3dof model; --model is not used");
  const std::filesystem::path dir(unguard(st.out));
  ex::RunOptions o;
  o.quick = st.quick;
  o.figures = !st.no_figures;
  o.command = "tendril experiment " + kind + " --out " + dir.string() +
              (st.quick ? " --quick" : "") + (st.no_figures ? " --no-figures" : "");
  ex::Results r;
  try {
    r = ex::run_experiments(*kinds, dir, o);
  } catch (const an::OutputError& e) {
    throw CliError::input(e.what());
  } catch (const an::ToolError& e) {
    throw CliError(k_code_tool_error, "tool_error",
                   std::string(e.what()) + "; or pass --no-figures", k_exit_model);
  } catch (const ex::ExperimentError& e) {
    throw CliError::internal(std::string("experiment stopped: ") + e.what());
  }

  Output out;
  Json& j = out.json = json_header("tendril.experiment/1", arm);
  j["experiment"] = kind;
  j["quick"] = st.quick;
  Text t;
  t.field("experiment", kind + (st.quick ? " (quick)" : "") + ", virtual worm3dof arm");
  if (r.circle) circle_summary(*r.circle, t, j, out.warnings);
  if (r.hold) hold_summary(*r.hold, t, j);
  if (r.collision) collision_summary(*r.collision, t, j, out.warnings);
  if (r.repeatability) repeatability_summary(*r.repeatability, t, j);
  if (temporary_lines_in_force(r))
    out.warnings.push_back(
        "temporary thresholds were in force (listed in report.md): the "
        "numbers are provisional");
  t.blank();
  t.numbers("elapsed", {r.elapsed_s}, 1, "s");
  t.field("report", (dir / "report.md").string());
  j["elapsed_s"] = json_number(r.elapsed_s);
  j["out_dir"] = dir.string();
  j["files"] = r.files;
  j["warnings"] = out.warnings;
  out.text = t.str();
  return out;
}

}  // namespace

Command add_experiment_command(CLI::App& app) {
  auto st = std::make_shared<ExperimentState>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "The worm-drive paper's experiments on the virtual arm (tracking, holding with the power "
      "off, collisions, repeatability): CSV tables, PNG and SVG figures (gnuplot) and a report "
      "compared with the paper, in --out DIR");
  cmd->add_option("experiment", st->kind,
                  "circle, hold, collision, repeatability or all; with --arm lingxtend: "
                  "repeatability, tracking, slider, joint-speed or all")
      ->required();
  cmd->add_option("--out", st->out, "Directory for the tables, figures and report.md")
      ->type_name("DIR")
      ->required();
  cmd->add_flag("--quick", st->quick, "Short versions (seconds): for the demo and the tests");
  cmd->add_flag("--no-figures", st->no_figures, "Write the tables and the report only");
  add_common_options(*cmd, st->common);
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [st](const Arm& arm) { return run_experiment(*st, arm); }};
}

}  // namespace tendril::cli
