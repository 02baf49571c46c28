// `tendril experiment --arm lingxtend`: runs the LingXtend experiments and formats their
// summary (cmd_experiment_lingxtend.hpp).
#include "cmd_experiment_lingxtend.hpp"

#include <filesystem>

#include "error.hpp"
#include "output.hpp"
#include "tendril/host/analysis/gnuplot.hpp"
#include "tendril/host/analysis/output_files.hpp"
#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/lingxtend.hpp"

namespace tendril::cli {

namespace {

namespace lx = host::experiments::lx;
namespace an = host::analysis;

constexpr int k_code_tool_error = 910;
constexpr double k_target_ratio = 3.0;  // the paper's 0.38 mm over the S-curve's RMSE

Json series_json(const lx::RepeatSeries& s) {
  return Json{{"trials", s.positions.size()},
              {"rp_um", json_number(s.iso.rp * 1e6)},
              {"sd_um", json_number(s.sd_m * 1e6)},
              {"range_um", json_number(s.range_m * 1e6)},
              {"alarm", s.alarm}};
}

}  // namespace

Output run_lingxtend_experiment(const std::string& kind, const std::string& out_dir, bool quick,
                                bool no_figures, const Arm& arm) {
  const std::optional<std::vector<lx::Kind>> kinds = lx::parse_kinds(kind);
  if (!kinds)
    throw CliError::input("unknown experiment '" + kind +
                          "' for the lingxtend arm (experiments: repeatability, tracking, "
                          "slider, joint-speed, all)");
  const std::filesystem::path dir(out_dir);
  lx::RunOptions o;
  o.quick = quick;
  o.figures = !no_figures;
  o.command = "tendril experiment --arm lingxtend " + kind + " --out " + dir.string() +
              (quick ? " --quick" : "") + (no_figures ? " --no-figures" : "");
  lx::Results r;
  try {
    r = lx::run_experiments(*kinds, dir, o);
  } catch (const an::OutputError& e) {
    throw CliError::input(e.what());
  } catch (const an::ToolError& e) {
    throw CliError(k_code_tool_error, "tool_error",
                   std::string(e.what()) + "; or pass --no-figures", k_exit_model);
  } catch (const host::experiments::ExperimentError& e) {
    throw CliError::internal(std::string("experiment stopped: ") + e.what());
  }
  Output out;
  Json& j = out.json = json_header("tendril.experiment/1", arm);
  j["experiment"] = kind;
  j["quick"] = quick;
  Text t;
  t.field("experiment", kind + (quick ? " (quick)" : "") + ", virtual lingxtend arm");
  if (r.repeatability) {
    const lx::RepeatabilityResult& x = *r.repeatability;
    t.heading("repeatability at 150 mm/s (ISO 9283 RP; paper 17, 30, 109 um)");
    Json rj;
    for (const lx::RepeatSeries* s : {&x.slider1, &x.slider2, &x.end}) {
      t.numbers(s->name + " RP, sd, range", {s->iso.rp * 1e6, s->sd_m * 1e6, s->range_m * 1e6}, 1,
                "um");
      if (!s->alarm.empty()) out.warnings.push_back(s->name + " stopped: " + s->alarm);
    }
    rj["slider1"] = series_json(x.slider1);
    rj["slider2"] = series_json(x.slider2);
    rj["end"] = series_json(x.end);
    j["repeatability"] = rj;
  }
  if (r.tracking) {
    const lx::TrackingResult& x = *r.tracking;
    t.heading("tracking A(300,200,400) -> B(580,200,400) mm, path deviation (paper 0.38 mm)");
    t.numbers("linear10 RMSE, max", {x.linear10.path.rmse * 1e3, x.linear10.path.max * 1e3}, 3,
              "mm");
    t.numbers("linear10 at 60 Hz RMSE, max", {x.paper60.path.rmse * 1e3, x.paper60.path.max * 1e3},
              3, "mm");
    t.numbers("scurve RMSE, max", {x.scurve.path.rmse * 1e3, x.scurve.path.max * 1e3}, 3, "mm");
    t.numbers("lateral RMSE linear10, scurve",
              {x.linear10.lateral.rmse * 1e3, x.scurve.lateral.rmse * 1e3}, 3, "mm");
    t.numbers("paper's 0.38 mm over ours", {x.reported_ratio()}, 2, "");
    t.numbers("linear10 over ours (same loop, paper's 60 Hz)", {x.ratio(), x.paper_ratio()}, 2,
              "");
    if (x.linear10.path.rmse > lx::TrackingResult::k_paper_rmse_m)
      out.warnings.push_back("tracking: the paper's method's path RMSE is above the paper's 0.38 mm");
    if (x.reported_ratio() < k_target_ratio)
      out.warnings.push_back("tracking: the S-curve's path RMSE is " +
                             std::to_string(x.reported_ratio()) +
                             " times lower than the paper's 0.38 mm, below the target 3");
    for (const lx::TrackingRun* run : {&x.linear10, &x.scurve, &x.paper60})
      if (!run->alarm.empty()) out.warnings.push_back("tracking " + run->name + ": " + run->alarm);
    j["tracking"] = Json{{"paper_rmse_mm", json_number(lx::TrackingResult::k_paper_rmse_m * 1e3)},
                         {"reported_ratio", json_number(x.reported_ratio())},
                         {"linear10_rmse_mm", json_number(x.linear10.path.rmse * 1e3)},
                         {"linear10_max_mm", json_number(x.linear10.path.max * 1e3)},
                         {"linear10_lateral_rmse_mm", json_number(x.linear10.lateral.rmse * 1e3)},
                         {"linear10_60hz_rmse_mm", json_number(x.paper60.path.rmse * 1e3)},
                         {"scurve_rmse_mm", json_number(x.scurve.path.rmse * 1e3)},
                         {"scurve_lateral_rmse_mm", json_number(x.scurve.lateral.rmse * 1e3)},
                         {"scurve_max_mm", json_number(x.scurve.path.max * 1e3)},
                         {"ratio", json_number(x.ratio())},
                         {"paper_ratio", json_number(x.paper_ratio())}};
  }
  if (r.slider) {
    const lx::SliderResult& x = *r.slider;
    t.heading("sliders, 300 mm steps");
    int i = 1;
    Json a = Json::array();
    for (const lx::SliderStep* s : {&x.s1, &x.s2}) {
      t.numbers("slider " + std::to_string(i++) + " peak mm/s, reach s, settle s",
                {s->peak_speed_m_s * 1e3, s->reach_s, s->settle_s}, 3, "");
      a.push_back(Json{{"peak_speed_mm_s", json_number(s->peak_speed_m_s * 1e3)},
                       {"reach_s", json_number(s->reach_s)},
                       {"settle_s", json_number(s->settle_s)},
                       {"overshoot_mm", json_number(s->overshoot_m * 1e3)},
                       {"final_error_mm", json_number(s->final_error_m * 1e3)}});
    }
    if (!x.alarm.empty()) out.warnings.push_back("slider: " + x.alarm);
    j["slider"] = a;
  }
  if (r.joint_speed) {
    const lx::JointSpeedResult& x = *r.joint_speed;
    t.heading("theta1 0 -> 90 deg");
    t.numbers("peak, commanded, rms error",
              {x.peak_speed_rad_s * 57.2957795, x.peak_set_rad_s * 57.2957795,
               x.rms_speed_error_rad_s * 57.2957795},
              2, "deg/s");
    if (!x.alarm.empty()) out.warnings.push_back("joint-speed: " + x.alarm);
    j["joint_speed"] = Json{{"peak_deg_s", json_number(x.peak_speed_rad_s * 57.2957795)},
                            {"commanded_peak_deg_s", json_number(x.peak_set_rad_s * 57.2957795)},
                            {"rms_error_deg_s", json_number(x.rms_speed_error_rad_s * 57.2957795)}};
  }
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

}  // namespace tendril::cli
