// 02 - velocities and static torques of the worm-drive arm through its Jacobian.
//
// Moving the endpoint at the paper's circle speed (0.47 m/s) straight up from the canonical
// posture, and holding a 1 kg payload there: joint rates through J^-1, torques through J^T,
// both compared with what the worm gearmotors and belts can deliver.
#include <cstdio>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"

using namespace tendril;

int main() {
  constexpr auto arm = worm3dof::default_model<double>();
  const double deg = math::pi<double>() / 180.0;
  const worm3dof::Joints<double> q = worm3dof::complete(arm, 0.0, 90 * deg, -90 * deg);

  const worm3dof::SingularityReport<double> s = worm3dof::singularity(arm, q);
  std::printf("det J = %.5f m^3 (sin theta3 %.3f, %.0f mm from the base axis)\n", s.determinant,
              s.sin_theta3, s.axis_distance_m * 1e3);

  worm3dof::Joints<double> qd{};
  if (worm3dof::joint_velocities(arm, q, Vec3<double>{{0.0, 0.0, 0.47}}, 0.0, qd) != Status::Ok)
    return 1;
  const Vec3<double> rates = worm3dof::axis_rates(qd);
  const double limit = worm3dof::max_axis_speed_rad_s(arm);
  for (int i = 0; i < 3; ++i)
    std::printf("axis %d: %6.3f rad/s of %.3f rad/s\n", i + 1, rates[i], limit);

  const Vec4<double> tau = worm3dof::joint_torques(arm, q, Vec3<double>{{0.0, 0.0, 9.80665}});
  const Vec3<double> t = worm3dof::axis_torques(tau);
  for (int i = 0; i < 3; ++i)
    std::printf("axis %d: %6.3f N m of %.3f N m to hold 1 kg\n", i + 1, t[i],
                worm3dof::max_axis_torque_nm(arm));
  return 0;
}
