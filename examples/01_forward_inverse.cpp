// 01 - forward and inverse kinematics of the worm-drive arm with the portable core.
//
// The core is header-only and allocation-free: the same calls run on the Arduino Mega (in
// float) and on a PC (here in double). Lengths in metres, angles in radians.
#include <cstdio>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"

using namespace tendril;

int main() {
  constexpr auto arm = worm3dof::default_model<double>();
  const double deg = math::pi<double>() / 180.0;

  // The canonical posture: base straight ahead, upper arm vertical, forearm horizontal.
  const worm3dof::Joints<double> q = worm3dof::complete(arm, 0.0, 90 * deg, -90 * deg);
  const worm3dof::Endpoint<double> e = worm3dof::forward(arm, q);
  std::printf("FK(0, 90, -90) deg = (%.1f, %.1f, %.1f) mm, theta_end %.1f deg\n",
              e.p_m[0] * 1e3, e.p_m[1] * 1e3, e.p_m[2] * 1e3, e.theta_end_rad / deg);

  // A target 100 mm to the left and 50 mm lower: solve, then check by FK.
  const Vec3<double> target{{0.475, 0.100, 0.550}};
  const worm3dof::IkResult<double> r = worm3dof::inverse(arm, target);
  if (r.status != Status::Ok) {
    std::printf("IK failed: %s\n", status_name(r.status));
    return 1;
  }
  std::printf("IK(475, 100, 550) mm = (%.3f, %.3f, %.3f, %.3f) deg\n", r.q[0] / deg,
              r.q[1] / deg, r.q[2] / deg, r.q[3] / deg);
  const Vec3<double> back = worm3dof::forward(arm, r.q).p_m;
  std::printf("FK of that = (%.6f, %.6f, %.6f) mm\n", back[0] * 1e3, back[1] * 1e3,
              back[2] * 1e3);

  // What the motors see: drive-axis angles and encoder counts from the calibration posture.
  const Vec3<double> axis = worm3dof::axis_from_control(worm3dof::control_angles(r.q));
  for (int i = 0; i < 3; ++i)
    std::printf("axis %d: %8.3f deg = %9.1f counts\n", i + 1, axis[i] / deg,
                worm3dof::counts_from_axis_angle(arm, axis[i]));

  // Out of the joint ranges: the result names the joint, its value and the range.
  const worm3dof::IkResult<double> bad = worm3dof::inverse(arm, Vec3<double>{{0.2, 0.4, 0.6}});
  if (bad.status == Status::JointLimit)
    std::printf("IK(200, 400, 600) mm: joint %d would be %.1f deg, outside [%.1f, %.1f] deg\n",
                bad.limit.joint, bad.limit.value_rad / deg, bad.limit.min_rad / deg,
                bad.limit.max_rad / deg);
  return bad.status == Status::JointLimit ? 0 : 1;
}
