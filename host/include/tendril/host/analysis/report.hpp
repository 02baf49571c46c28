// The analyses' reports (report.md in the output directory): how the numbers were made, the
// numbers, the figures and tables, and for the worm-drive arm a "paper vs. Tendril" table of
// every number and figure the paper reports, with the reason for each disagreement.
#pragma once

#include <string>
#include <vector>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/host/analysis/arm.hpp"
#include "tendril/host/analysis/tracking.hpp"
#include "tendril/host/analysis/workspace.hpp"

namespace tendril::host::analysis {

// Where the numbers came from, for the report's first lines.
struct ReportContext {
  std::string command;             // the command line that made them
  std::string model;               // "built-in" or the model file
  std::vector<std::string> files;  // every file written, tables and figures
  bool figures = true;             // false: drawn without figures (--no-figures)
};

std::string workspace_report(const Arm& arm, const WorkspaceResult& r, const ReportContext& ctx);

// The LingXtend paper's Table II and Fig. 9 envelope against the computed workspace (a Markdown
// table), for workspace_report().
std::string lingxtend_paper_table(const lingxtend::Model<double>& m, const WorkspaceResult& r);

// `kind` is "circle" or "square"; the paper's comparison covers the circles.
std::string study_report(const Arm& arm, const std::string& kind,
                         const std::vector<StudyResult>& studies, const ReportContext& ctx);

}  // namespace tendril::host::analysis
