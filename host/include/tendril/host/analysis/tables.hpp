// The CSV tables every analysis writes: each computed series, one column per quantity, with
// its unit in the column name (x_mm, theta2_deg, A2_rate_rad_s, tau2_nm). The figure scripts
// read the same files by these column names.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tendril/host/analysis/arm.hpp"
#include "tendril/host/analysis/tracking.hpp"
#include "tendril/host/analysis/workspace.hpp"

namespace tendril::host::analysis {

// Units of a joint's or drive's quantities in the tables: degrees, rad/s and N m for a
// revolute one; millimetres, m/s and N for a prismatic one.
struct ColumnUnits {
  const char* position;   // "deg" or "mm"
  double position_scale;  // from SI to that unit
  const char* rate;       // "rad_s" or "m_s"
  const char* effort;     // "nm" or "n"
};
ColumnUnits column_units(bool revolute);

// Column names of a study's table.
std::string position_column(const JointInfo& j);                      // "theta2_deg"
std::string rate_column(const JointInfo& j, const std::string& how);  // "theta2_rate_jinv_rad_s"
std::string drive_rate_column(const DriveInfo& d);                    // "A2_rate_rad_s"
std::string effort_column(const JointInfo& j);                        // "theta2_torque_nm"
std::string drive_effort_column(const DriveInfo& d);                  // "A2_torque_nm"

// Writes workspace_points.csv (the plot subsample; section coordinates as section_<name>),
// workspace_arm.csv (the canonical pose) and workspace_measures.csv (every number of the
// summary). Returns the file names.
std::vector<std::string> write_workspace_tables(const Arm& arm, const WorkspaceResult& r,
                                                const std::filesystem::path& dir);

// Writes <name>.csv (every sample) and <name>_poses.csv (the arm at three samples).
std::vector<std::string> write_study_tables(const Arm& arm, const StudyResult& r,
                                            const std::filesystem::path& dir);

// The three samples the pose figure draws the arm at: a third of the way round each.
std::vector<std::size_t> pose_samples(const StudyResult& r);

}  // namespace tendril::host::analysis
