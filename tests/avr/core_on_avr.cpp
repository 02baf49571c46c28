// Instantiates the portable core's templates in float for the ATmega2560, so that template
// bodies (not only declarations) are compiled and linked by avr-g++ 5.4 against avr-libc.
// The results are written to volatile storage so that nothing is optimised away; the size of
// the linked image is reported by the test.
#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/kin/dh.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/status.hpp"

using namespace tendril;
using namespace tendril::worm3dof;

volatile float g_sink;
volatile i32 g_counts = 1000;

int main() {
  constexpr Model<float> m = default_model<float>();
  const Joints<float> q = joints_from_control(
      m, control_from_axis(Vec3<float>{{axis_angle_from_counts(m, g_counts), 0.1f, -0.2f}}));

  const Endpoint<float> e = forward(m, q);
  const Mat4<float> h = pose(m, q);
  const Mat4<float> hd = dh_chain(m).forward(q);
  const Mat<float, 6, 4> jg = dh_chain(m).geometric_jacobian(q);
  const IkResult<float> ik = inverse(m, e.p_m);
  IkResult<float> all[4];
  const usize n = inverse_all(m, e.p_m, all);
  const Mat4<float> j = jacobian(m, q);
  const SingularityReport<float> s = singularity(m, q);
  Joints<float> qd{};
  const Status vs = joint_velocities(m, q, Vec3<float>{{0.1f, 0.0f, 0.0f}}, 0.0f, qd);
  const Vec4<float> tau = joint_torques(m, q, Vec3<float>{{0.0f, 0.0f, 9.81f}});
  const Vec3<float> ta = axis_torques(tau);
  const Vec3<float> rates = axis_rates(qd);
  const Vec3<float> a = axis_from_control(control_angles(ik.q));

  g_sink = e.p_m[0] + h.m[0][3] + hd.m[1][3] + jg.m[2][1] + ik.q[1] + static_cast<float>(n) +
           j.m[0][0] + s.determinant + qd[0] + ta[1] + rates[2] + a[2] +
           counts_from_axis_angle(m, a[1]) + max_axis_speed_rad_s(m) + max_axis_torque_nm(m) +
           determinant(j) + static_cast<float>(status_code(vs)) +
           (status_name(ik.status)[0] == 'o' ? 1.0f : 0.0f);
  return 0;
}
