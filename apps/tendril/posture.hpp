// A posture seen from the drive train: control angles Phi (eqs. 8-10), drive-axis angles and
// the encoder counts that read them (worm3dof_drive.hpp). Shared by fk and ik.
#pragma once

#include <array>

#include "output.hpp"
#include "tendril/arms/worm3dof.hpp"

namespace tendril::cli {

struct DriveState {
  Vec3<double> control_rad;         // Phi1..Phi3
  Vec3<double> axis_rad;            // A1..A3, at the joint pulleys
  std::array<long long, 3> counts;  // encoder counts of A1..A3, rounded to the nearest
};

// Throws CliError (100) when a count does not fit the firmware's 32-bit counters.
DriveState drive_state(const worm3dof::Model<double>& m, const worm3dof::Joints<double>& q);

// Adds "control_deg", "axis_deg" and "counts" to a JSON object.
void add_drive_json(Json& j, const DriveState& s);

// Adds the control angles, drive-axis angles and counts as three aligned lines; `indent`
// prefixes the labels.
void add_drive_text(Text& t, const DriveState& s, const std::string& indent = "");

}  // namespace tendril::cli
