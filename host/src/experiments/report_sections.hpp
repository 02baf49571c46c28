// The sections of the experiments' report.md, one per experiment (internal to report.cpp).
#pragma once

#include <string>

#include "tendril/host/experiments/experiment.hpp"

namespace tendril::host::experiments::report {

std::string tracking_section(const CircleResult& r, bool figures);
std::string hold_section(const HoldResult& r, bool figures);
std::string collision_section(const CollisionResult& r, bool figures);
std::string repeatability_section(const RepeatabilityResult& r, bool figures);

// The tracking RMSE ratio paper PD 100 Hz / Tendril PID 1 kHz of one shape, true endpoint;
// 0 when either run did not complete.
double rmse_ratio(const CircleResult& r, std::size_t shape);

// "1.23 mm" style helpers shared by report.cpp.
std::string mm(double m, int decimals = 2);
std::string um(double m, int decimals = 1);
std::string ms(double s, int decimals = 1);

}  // namespace tendril::host::experiments::report
