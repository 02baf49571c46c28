// The LingXtend paper's own workspace numbers, which the workspace report compares with (section
// III.B, Fig. 9, Table II).
#pragma once

#include <cstddef>

namespace tendril::host::analysis::lingxtend_paper {

// Section III.B: "A set of 1000 randomly generated points was used to show the workspace".
inline constexpr std::size_t k_workspace_samples = 1000;

// Table II: workspace volumes (mm^3) of the paper's arm, the UR3 and the IRB 360-1/800.
inline constexpr double k_volume_mm3 = 1.4e9;
inline constexpr double k_ur3_volume_mm3 = 5e8;
inline constexpr double k_irb360_volume_mm3 = 1e8;

// Table II: maximum horizontal working radius (mm) and vertical working cross-section (mm^2).
inline constexpr double k_max_horizontal_radius_mm = 574;
inline constexpr double k_vertical_section_mm2 = 6e5;

// Section III.B, from Fig. 9: the three-dimensional envelope (mm).
inline constexpr double k_envelope_x_mm[2] = {-812, 535};
inline constexpr double k_envelope_y_mm[2] = {-1673, 600};
inline constexpr double k_envelope_z_mm[2] = {-611.7, 117.1};

}  // namespace tendril::host::analysis::lingxtend_paper
