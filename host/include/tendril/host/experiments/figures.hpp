// The experiments' figures, drawn by gnuplot from the CSV tables (tables.hpp), each as PNG and
// SVG with the script that drew it (the analysis tools' render_figure):
//
//   <shape>_path         commanded, true and encoder paths in the shape's plane, one panel a
//                        configuration (cf. the paper's Fig. 15 targets)
//   <shape>_error        endpoint error over the shape, true and encoder view, per configuration
//   <shape>_velocity     joint rates measured and commanded, per configuration, and the drive
//                        axes against the motor limit (cf. the paper's Fig. 16)
//   hold                 endpoint movement after the power cut, the drift in the hold window,
//                        motor currents and speeds
//   collision_<s>_<c>    contact force, motor currents and the collision residuals against the
//                        threshold, around the contact
//   repeatability        each trial's deviation from the barycentre and its distance, with RP
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tendril/host/experiments/circle.hpp"
#include "tendril/host/experiments/collision.hpp"
#include "tendril/host/experiments/hold.hpp"
#include "tendril/host/experiments/repeatability.hpp"

namespace tendril::host::experiments {

// Each draws its experiment's figures in `dir`, where its tables are, and returns the files
// made. Throws analysis::ToolError when gnuplot is missing or fails.
std::vector<std::string> write_circle_figures(const CircleResult& r,
                                              const std::filesystem::path& dir);
std::vector<std::string> write_hold_figures(const HoldResult& r, const std::filesystem::path& dir);
std::vector<std::string> write_collision_figures(const CollisionResult& r,
                                                 const std::filesystem::path& dir);
std::vector<std::string> write_repeatability_figures(const RepeatabilityResult& r,
                                                     const std::filesystem::path& dir);

}  // namespace tendril::host::experiments
