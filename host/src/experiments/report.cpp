// The experiments' report.md (experiment.hpp): how the numbers were made, the setup lines, the
// paper vs Tendril table, then one section per experiment and the list of files.
#include <string>
#include <utility>
#include <vector>

#include "analysis/markdown.hpp"
#include "analysis/text_format.hpp"
#include "report_sections.hpp"
#include "tendril/host/experiments/experiment.hpp"
#include "tendril/host/experiments/setup.hpp"

namespace tendril::host::experiments {

namespace {

namespace md = analysis::md;
namespace text = analysis::text;
using report::mm;
using report::ms;
using report::um;

std::string setup_section(const Results& r) {
  std::string s =
      "## Setup\n\nEvery run powers up a fresh virtual arm, calibrated at rest in the "
      "calibration posture, and sends the lines of its loop first:\n\n";
  // Each loop once, with the experiments that use it.
  std::vector<std::pair<LoopConfig, std::string>> loops;
  auto use = [&](const LoopConfig& c, const char* what) {
    for (auto& [loop, users] : loops)
      if (loop.id == c.id) {
        if (users.find(what) == std::string::npos) users += std::string(", ") + what;
        return;
      }
    loops.push_back({c, what});
  };
  if (r.circle)
    for (const LoopConfig& c : r.circle->configs) use(c, "tracking");
  if (r.hold) use(r.hold->config, "hold");
  if (r.collision)
    for (const LoopConfig& c : r.collision->configs) use(c, "collisions");
  if (r.repeatability) use(r.repeatability->config, "repeatability");
  for (const auto& [c, users] : loops)
    s += "*" + c.title + "* (" + users + "):\n\n" + setup_markdown(setup_lines(c)) + "\n";
  if (s.find("(**temporary**)") != std::string::npos)
    s += "Lines marked **temporary** loosen a monitor that trips on normal motion of the plant "
         "as the controller is tuned now; the numbers that depend on them are provisional.\n\n";
  return s;
}

std::string tracking_rows(const CircleResult& c, std::vector<std::vector<std::string>>& rows) {
  std::string best;
  for (std::size_t i = 0; i < c.shapes.size(); ++i) {
    if (c.configs.size() < 2) continue;
    const TrackingRun& pd = c.run(i, 0);
    const TrackingRun& ours = c.run(i, 1);
    const double q = report::rmse_ratio(c, i);
    auto cell = [](const TrackingRun& t) {
      return t.completed() ? mm(t.true_error.rmse) + " (max " + mm(t.true_error.max) + ")"
                           : std::string("did not complete");
    };
    rows.push_back({"tracking RMSE, " + c.shapes[i].title + " (8.2, 9.6)",
                    "not measured; PD at about 100 Hz (" + cell(pd) + " on our plant)",
                    cell(ours) + "; ratio " + (q > 0 ? text::fixed(q, 2) + "×" : "–"),
                    q >= 3 ? "target ≥ 3× met" : "target ≥ 3× **not met**"});
  }
  return best;
}

std::string paper_section(const Results& r) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"control loop (7.6–7.9, 9.6)",
                  "PD (ki = 0), about 100 Hz, on the Mega with 490 Hz PWM",
                  "PID with velocity and acceleration feed-forward at 1 kHz, the same code on the "
                  "Mega and here; the paper's PD kept as `set controller 1`",
                  "the baseline runs the paper's PD on the same simulated plant"});
  if (r.circle) {
    tracking_rows(*r.circle, rows);
    const XzChoice& x = r.circle->xz;
    rows.push_back({"XZ circle (8.1)", "\"comfortably fits\" the workspace",
                    "refused: `" + x.paper_refusal + "`; the nearest feasible one, r = " +
                        mm(x.radius_m, 0) + " at 2 s a revolution, is run instead",
                    "θ3 would reach −33.7°, past −35°; the axes would need 107 % of the motors' "
                    "speed"});
  }
  if (r.hold) {
    const HoldResult& h = r.hold.value();
    rows.push_back({"holding without power (2.5, 9.1)",
                    "the worm drives are not back-drivable: the arm holds its posture unpowered",
                    "drift " + um(h.drift_m, 3) + " over " + text::fixed(h.window_s, 0) +
                        " s with " + text::fixed(h.payload_kg, 0) + " kg, after a coast of " +
                        mm(h.coast_m, 2) + "; the controller: " +
                        (h.alarm.empty() ? std::string("no alarm") : "`" + h.alarm + "`"),
                    "the coast is the rotors' momentum, which the worm passes forward"});
  }
  if (r.collision) {
    std::string ours;
    for (const CollisionRun& c : r.collision->runs) {
      if (!c.contact || !c.stopped) continue;
      ours += (ours.empty() ? "" : "; ") + c.scenario.id + " " + c.config.id + ": " +
              (c.detected ? ms(c.detection_s()) : std::string("not detected"));
    }
    rows.push_back({"collision detection (9.5)",
                    "proposed, not built: compare the motor current with the task's",
                    "contact to outputs off: " + (ours.empty() ? std::string("–") : ours),
                    "target 20 ms at 1 kHz"});
  }
  if (r.repeatability) {
    const RepeatabilitySeries& s = r.repeatability->main;
    rows.push_back({"repeatability (LingXtend IV.B)",
                    "LingXtend: 0.109 mm at the arm's end (20 trials, 150 mm/s); the worm-drive "
                    "paper reports none",
                    s.completed >= 2
                        ? "RP " + um(s.true_rp.rp) + " with " + text::fixed(s.backlash_deg, 2) +
                              "° backlash (" + std::to_string(s.completed) + " trials)"
                        : std::string("–"),
                    "a simulated plant, stated backlash and disturbances"});
  }
  return "## Paper vs Tendril\n\n" +
         md::table({"what (paper section)", "paper", "Tendril (this run)", "note"}, rows) + "\n";
}

}  // namespace

std::string experiments_report(const Results& r, const RunOptions& options) {
  std::string s = "# Experiments on the virtual worm-drive arm\n\n";
  s += "Made by `" + options.command + "`" + (r.quick ? " (the short version, --quick)" : "") +
       " in " + text::fixed(r.elapsed_s, 1) +
       " s. The controller that runs on the Arduino Mega "
       "(`core/include/tendril/controller/`) runs here on the simulated drive train "
       "(`sim/plant`, docs/simulation.md) behind the line protocol, in simulated time; the "
       "bench sends protocol lines as a host would and records every control cycle through "
       "`VirtualArm::on_cycle`. *True* values come from the plant's state, *encoder* values "
       "from the controller's own view. Method and discussion: docs/experiments.md.\n\n";
  s += paper_section(r);
  s += setup_section(r);
  if (r.circle) s += report::tracking_section(*r.circle, options.figures);
  if (r.hold) s += report::hold_section(*r.hold, options.figures);
  if (r.collision) s += report::collision_section(*r.collision, options.figures);
  if (r.repeatability) s += report::repeatability_section(*r.repeatability, options.figures);
  s += "## Files\n\n" + md::file_list(r.files);
  return s;
}

}  // namespace tendril::host::experiments
