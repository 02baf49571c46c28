// `tendril experiment --arm lingxtend ...`: the LingXtend paper's experiments on the virtual
// LingXtend arm (host/experiments/lingxtend.hpp, docs/experiments.md).
#pragma once

#include <string>

#include "command.hpp"

namespace tendril::cli {

// Runs `kind` (repeatability, tracking, slider, joint-speed or all) into `out_dir`; the
// summary. CliError for an unknown experiment, an unwritable directory, a missing gnuplot.
Output run_lingxtend_experiment(const std::string& kind, const std::string& out_dir, bool quick,
                                bool no_figures, const Arm& arm);

}  // namespace tendril::cli
