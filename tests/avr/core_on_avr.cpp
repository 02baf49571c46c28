// Instantiates the portable core's templates in float for the ATmega2560, so that template
// bodies (not only declarations) are compiled and linked by avr-g++ 5.4 against avr-libc.
// Motion planning is included: S-curves, synchronisation, Cartesian paths and their checks.
// The results are written to volatile storage so that nothing is optimised away; the size of
// the linked image is reported by the test.
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_duck.hpp"
#include "tendril/arms/lingxtend_hold_pose.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_ik_choose.hpp"
#include "tendril/arms/lingxtend_ik_sweep.hpp"
#include "tendril/arms/lingxtend_rotate_about.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_trajectory.hpp"
#include "tendril/kin/dh.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/motion/point_mode.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/protocol/flash.hpp"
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

  // Motion: a synchronised joint move, a square at reduced speed checked against the drives,
  // point mode, and one cycle of the online generator.
  motion::Trajectory<float, 3> move{};
  const motion::CalculationError ce = joint_move(q, ik.q, axis_motion_limits(m), move);
  const Joints<float> mid = joint_move_at(m, move, move.duration / 2);
  motion::Path<float, 5> sq;
  motion::square(e.p_m, Vec3<float>{{0, 1, 0}}, Vec3<float>{{0, 0, 1}}, 0.1f, sq);
  motion::CartesianTrajectory<float, 5> traj;
  const TrajectoryCheck<float> tc = plan_within_limits(
      m, sq, motion::Timing::SCurve,
      motion::PathLimits<float>{m.motion.reduced_speed_m_s, m.motion.path_accel_m_s2,
                                m.motion.path_jerk_m_s3},
      axis_motion_limits(m), 0.01f, traj);
  motion::PointMode<float> pm;
  pm.reset(e.p_m);
  pm.set_target(pm.stepped(2, 0.01f));
  const Vec3<float>& pt = pm.update(0.001f, 0.25f, 2.0f);
  motion::Generator<float, 3> otg(0.001f);
  motion::Input<float, 3> in{};
  for (usize i = 0; i < 3; ++i) {
    in.target_position[i] = a[i];
    in.max_velocity[i] = 1.7f;
    in.max_acceleration[i] = 10.0f;
    in.max_jerk[i] = 100.0f;
  }
  in.synchronize = true;
  motion::Output<float, 3> out{};
  const motion::Result res = otg.update(in, out);

  g_sink = static_cast<float>(status_code(ce.status)) + mid[1] + tc.peak_ratio + pt[2] +
           out.new_position[0] + static_cast<float>(res) + traj.duration() +
           e.p_m[0] + h.m[0][3] + hd.m[1][3] + jg.m[2][1] + ik.q[1] + static_cast<float>(n) +
           j.m[0][0] + s.determinant + qd[0] + ta[1] + rates[2] + a[2] +
           counts_from_axis_angle(m, a[1]) + max_axis_speed_rad_s(m) + max_axis_torque_nm(m) +
           determinant(j) + static_cast<float>(status_code(vs)) +
           (protocol::flash_char(status_name(ik.status)) == 'o' ? 1.0f : 0.0f);

  // LingXtend: FK, pose, Jacobian, singularities, rates, the IK family, a member, full poses by
  // heading, the chooser and the reference sweep (into a small buffer).
  namespace lx = tendril::lingxtend;
  constexpr lx::Model<float> lm = lx::default_model<float>();
  const float lv = static_cast<float>(g_counts) * 1e-3f;  // 1, but not known at compile time
  const lx::Inputs<float> lq{{0.2f * lv, 0.6f * lv, 0.3f, -0.5f, 0.2f, 0.1f}};
  const lx::Endpoint<float> le = lx::forward(lm, lq);
  Mat4<float> lh{};
  const Status lps = lx::pose(lm, lq, lh);
  lx::Mat6<float> lj{};
  const Status ljs = lx::jacobian(lm, lq, lj);
  const lx::SingularityReport<float> ls = lx::singularity(lm, lq);
  lx::Inputs<float> lqd{};
  const Status lrs = lx::input_rates(lm, lq, Vec3<float>{{0.1f, 0.0f, 0.0f}},
                                     Vec3<float>{{0.0f, 0.0f, 0.1f}}, lqd);
  const lx::Target<float> lt{le.p_m, lq[4], lq[5]};
  const lx::IkFamily<float> lf = lx::solve(lm, lt);
  const lx::Member<float> lmb = lx::member(lm, lf, 0.2f * lv, lx::Elbow::Negative);
  lx::Inputs<float> lhd[2];
  const usize lnh = lx::members_at_heading(lm, lf, le.heading_rad, lhd);
  const lx::Choice<float> lc =
      lx::inverse(lm, lt, lx::ChooseOptions<float>{lx::Policy::Nearest, lq, 0.0f});
  const lx::Choice<float> lc2 =
      lx::choose(lm, lf, lx::ChooseOptions<float>{lx::Policy::MostClearance, lq, 0.0f});
  lx::SweepSolution<float> lsw[4];
  const lx::SweepResult lsr = lx::sweep(lm, lt, lsw);
  g_sink = g_sink + le.p_m[0] + lh.m[0][3] + lj.m[2][0] + ls.determinant + lqd[0] +
           static_cast<float>(lf.count) + lmb.q[2] + static_cast<float>(lnh) + lc.q[0] +
           lc2.cost + static_cast<float>(lsr.found) + lx::clearance(lm, lq) +
           static_cast<float>(status_code(lps) + status_code(ljs) + status_code(lrs)) +
           (lx::constraint_name(lf.limit.constraint)[0] == 'n' ? 1.0f : 0.0f);

  // LingXtend's signature motions: rotating about the tool tip, ducking under a bar, holding the
  // pose while the base moves; each planned and checked (at a coarse step: this only builds).
  const lx::InputLimits<float> ll = lx::input_limits(lm);
  const motion::AxisLimits<float> hl{1.5f, 6.0f, 60.0f};
  const lx::RotatePlan<float> lrp =
      lx::plan_rotate_about(lm, lx::RotateRequest<float>{lq, 0.2f * lv, 0.1f, hl, hl}, ll, 0.05f);
  const lx::Sample<float> lrsm = lx::RotateSampler<float>{lm, lrp.trajectory}.sample(0.1f);
  const lx::Inputs<float> lgoal{{0.7f * lv, 0.95f, 0.0f, 0.0f, 0.0f, 0.0f}};
  const lx::DuckPlan<float> ldp =
      lx::plan_duck(lm, lx::DuckRequest<float>{lq, lgoal, {0.3f, 0.55f, 0.65f}, 0.02f}, ll, 0.05f);
  const lx::Sample<float> lds = ldp.trajectory.sample(0.5f);
  const lx::HoldPlan<float> lhp = lx::plan_hold_pose(
      lm,
      lx::HoldRequest<float>{lq,
                             {lx::BaseProfile::Move, 0.0f, 0.0f, 0.1f * lv, {0.5f, 1.0f, 10.0f}}},
      ll, 0.05f);
  g_sink = g_sink + lrp.trajectory.duration() + lrsm.qd[0] + lrp.speed_scale + ldp.check.time_s +
           lds.q[1] + lhp.held_s + lhp.peak_slider_speed_m_s +
           static_cast<float>(status_code(lrp.status) + status_code(ldp.status) +
                              status_code(lhp.status)) +
           (lx::quantity_name(ldp.check.quantity)[0] == 'n' ? 1.0f : 0.0f);
  return 0;
}
