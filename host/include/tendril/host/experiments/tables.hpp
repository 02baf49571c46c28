// The experiments' CSV tables: every recorded series, one row a control cycle, units in the
// column names (t_s, true_x_mm, A2_rate_rad_s, I3_a, residual1_v), and one summary table per
// experiment. The figure scripts read the same files by these column names.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/circle.hpp"
#include "tendril/host/experiments/collision.hpp"
#include "tendril/host/experiments/hold.hpp"
#include "tendril/host/experiments/repeatability.hpp"

namespace tendril::host::experiments {

// A column of its own beside the records' (same length as the records).
struct ExtraColumn {
  std::string name;
  std::vector<double> values;
};

// One row per record: times (t_s, and t_rel_s from t0_s), state and fault codes, the
// controller's endpoint target, the true and the encoder endpoint and their errors (mm), the
// drive axes' setpoints, encoder and true angles (deg), the true axis rates and the setpoints'
// (rad/s), the joint rates theta1..theta4 from them, voltages, currents, motor speeds,
// collision residuals, the contact force and the supply; then the extra columns.
void write_records_csv(const std::filesystem::path& path, const std::vector<CycleRecord>& rec,
                       double t0_s, const std::vector<ExtraColumn>& extra = {});

// The CSV file names each experiment writes (tracking runs: <shape>_<config>.csv).
std::string tracking_csv(const TrackingRun& r);
std::string collision_csv(const CollisionRun& r);
std::string repeatability_csv(const RepeatabilitySeries& s);

// Each writes its experiment's tables into `dir` and returns their names.
std::vector<std::string> write_circle_tables(const CircleResult& r,
                                             const std::filesystem::path& dir);
std::vector<std::string> write_hold_tables(const HoldResult& r, const std::filesystem::path& dir);
std::vector<std::string> write_collision_tables(const CollisionResult& r,
                                                const std::filesystem::path& dir);
std::vector<std::string> write_repeatability_tables(const RepeatabilityResult& r,
                                                    const std::filesystem::path& dir);

}  // namespace tendril::host::experiments
