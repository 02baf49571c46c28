// Figures of the analyses, drawn by gnuplot from the CSV tables (tables.hpp), each as PNG and
// SVG with the script that drew it:
//
//   workspace.png       three orthogonal views of the sampled endpoints with the arm in its
//                       canonical pose (the paper's Fig. 10), coloured by |det J|
//   workspace_section   the arm's vertical section (where the planar linkage reaches)
//   <kind>_poses        the arm at three points of each path (Fig. 15)
//   <name>_velocity     endpoint velocity, joint rates by J^-1 and by differences, drive-axis
//                       rates against the motor limit (Fig. 16)
//   <name>_torque       joint torques J^T f and drive-axis torques against their limit (Fig. 17)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tendril/host/analysis/arm.hpp"
#include "tendril/host/analysis/tracking.hpp"
#include "tendril/host/analysis/workspace.hpp"

namespace tendril::host::analysis {

// Draws the workspace figures in `dir`, where write_workspace_tables() has written the data.
// Returns the files made. Throws ToolError (gnuplot.hpp) when gnuplot is missing or fails.
std::vector<std::string> write_workspace_figures(const Arm& arm, const WorkspaceResult& r,
                                                 const std::filesystem::path& dir);

// Draws the figures of the studies of one kind ("circle" or "square") in `dir`, where
// write_study_tables() has written their data. Returns the files made. Throws ToolError.
std::vector<std::string> write_study_figures(const Arm& arm,
                                             const std::vector<StudyResult>& studies,
                                             const std::string& kind,
                                             const std::filesystem::path& dir);

}  // namespace tendril::host::analysis
