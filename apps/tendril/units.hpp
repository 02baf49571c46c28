// The program's units: SI inside (the core), millimetres and degrees on the command line.
#pragma once

#include "tendril/port/math.hpp"

namespace tendril::cli {

inline constexpr double k_mm_per_m = 1000.0;
inline constexpr double k_m_per_mm = 1e-3;
inline constexpr double k_deg_per_rad = 180.0 / math::pi<double>();
inline constexpr double k_rad_per_deg = math::pi<double>() / 180.0;

}  // namespace tendril::cli
