#include "posture.hpp"

#include <cmath>
#include <limits>

#include "error.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "units.hpp"

namespace tendril::cli {

DriveState drive_state(const worm3dof::Model<double>& m, const worm3dof::Joints<double>& q) {
  DriveState s{};
  s.control_rad = worm3dof::control_angles(q);
  s.axis_rad = worm3dof::axis_from_control(s.control_rad);
  for (usize i = 0; i < 3; ++i) {
    const double c = std::round(worm3dof::counts_from_axis_angle(m, s.axis_rad[i]));
    if (!(std::fabs(c) <= static_cast<double>(std::numeric_limits<i32>::max())))
      throw CliError::input("drive axis A" + std::to_string(i + 1) + " at " +
                            num(s.axis_rad[i] * k_deg_per_rad) + " deg reads " + num(c) +
                            " encoder counts, beyond the 32-bit counter");
    s.counts[i] = static_cast<long long>(c);
  }
  return s;
}

void add_drive_json(Json& j, const DriveState& s) {
  j["control_deg"] = json_array(s.control_rad, k_deg_per_rad);
  j["axis_deg"] = json_array(s.axis_rad, k_deg_per_rad);
  j["counts"] = Json::array({s.counts[0], s.counts[1], s.counts[2]});
}

void add_drive_text(Text& t, const DriveState& s, const std::string& indent) {
  t.numbers(indent + "control Phi1 Phi2 Phi3", values(s.control_rad, k_deg_per_rad), 3, "deg");
  t.numbers(indent + "drive axes A1 A2 A3", values(s.axis_rad, k_deg_per_rad), 3, "deg");
  t.cells(indent + "encoder counts A1 A2 A3",
          {std::to_string(s.counts[0]), std::to_string(s.counts[1]), std::to_string(s.counts[2])},
          "counts");
}

}  // namespace tendril::cli
