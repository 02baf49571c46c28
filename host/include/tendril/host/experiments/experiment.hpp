// `tendril experiment`: runs the chosen experiments on the virtual worm-drive arm and writes
// their tables, figures and one report.md into an output directory (docs/experiments.md).
//
//   circle         tracking of the stored shapes, paper's PD at 100 Hz vs Tendril's PID at 1 kHz
//   hold           the power cut mid-move with 1 kg, the worm gears holding
//   collision      an obstacle met mid-move, time from contact to the motors off
//   repeatability  20 returns to one point, ISO 9283 RP with backlash
//
// Long runs show a progress bar on a terminal (stderr); a pipe or a file gets nothing.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tendril/host/experiments/circle.hpp"
#include "tendril/host/experiments/collision.hpp"
#include "tendril/host/experiments/hold.hpp"
#include "tendril/host/experiments/repeatability.hpp"

namespace tendril::host::experiments {

enum class Kind { Circle, Hold, Collision, Repeatability };

const char* kind_name(Kind k);  // "circle", ...
// "circle", "hold", "collision", "repeatability" or "all"; nullopt for anything else.
std::optional<std::vector<Kind>> parse_kinds(std::string_view name);

struct RunOptions {
  bool quick = false;   // short versions, for the demo and the tests
  bool figures = true;  // false: tables and report only (no gnuplot needed)
  std::string command;  // the command line, for the report
};

struct Results {
  bool quick = false;
  std::optional<CircleResult> circle;
  std::optional<HoldResult> hold;
  std::optional<CollisionResult> collision;
  std::optional<RepeatabilityResult> repeatability;
  std::vector<std::string> files;  // every file written, report.md first
  double elapsed_s = 0;            // wall-clock time of the runs
};

// Runs `kinds` in order and writes everything into `dir` (made if missing). Throws
// analysis::OutputError (a file cannot be written), analysis::ToolError (gnuplot missing or
// failing) and ExperimentError (the controller refused a line the experiment relies on).
Results run_experiments(const std::vector<Kind>& kinds, const std::filesystem::path& dir,
                        const RunOptions& options);

// The report (report.md) of a finished run.
std::string experiments_report(const Results& r, const RunOptions& options);

}  // namespace tendril::host::experiments
