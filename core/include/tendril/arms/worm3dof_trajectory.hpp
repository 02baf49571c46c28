// Checking and timing Cartesian trajectories, and joint moves, for the worm-drive arm.
//
// A trajectory is accepted before the arm moves only if, sampled at a fine step, every target
// is reachable inside the joint ranges and the drive axes' speeds, accelerations and jerks
// (finite differences of the IK solutions) stay inside their limits. The first offending
// sample is reported with its time, the joint or drive axis, the value and the limit.
#pragma once

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/motion/cartesian_trajectory.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/motion/point_mode.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/yield.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace worm3dof {

// Limits of the three drive axes (rad/s, rad/s^2, rad/s^3).
template <typename T>
struct AxisMotionLimits {
  T speed[3];
  T accel[3];
  T jerk[3];
};

// The model's limits: the motors' speed through the belts, the planner's acceleration and jerk.
template <typename T>
constexpr AxisMotionLimits<T> axis_motion_limits(const Model<T>& m) {
  return AxisMotionLimits<T>{
      {max_axis_speed_rad_s(m), max_axis_speed_rad_s(m), max_axis_speed_rad_s(m)},
      {m.motion.axis_accel_rad_s2, m.motion.axis_accel_rad_s2, m.motion.axis_accel_rad_s2},
      {m.motion.axis_jerk_rad_s3, m.motion.axis_jerk_rad_s3, m.motion.axis_jerk_rad_s3}};
}

enum class Quantity : u8 {
  Position = 0,      // a joint angle (IK failed: reach or range)
  Velocity = 1,      // a drive axis's speed
  Acceleration = 2,  // a drive axis's acceleration
  Jerk = 3,          // a drive axis's jerk
};

// The most samples check() takes of one trajectory.
constexpr u32 k_max_check_samples = static_cast<u32>(1) << 22;

template <typename T>
struct TrajectoryCheck {
  Status status;      // Ok, or the IK's OutOfReach / JointLimit, or Infeasible
  T time_s;           // first offending sample
  Quantity quantity;  // what is over its limit
  u8 index;           // joint (1..4) for Position, drive axis (1..3) otherwise
  T value;            // rad, rad/s, rad/s^2 or rad/s^3
  T limit;            // the bound it passes (for Position: the nearer end of the range)
  Vec3<T> target_m;   // the endpoint target at that time
  T peak_ratio;       // largest |value| / limit over all axes and quantities checked
};

// Samples `traj` uniformly at most `step_s` apart (first and last sample at its ends), solves IK at each sample and checks the
// drive axes by finite differences. The IK keeps theta1 continuous through the base axis.
// `yield` is called after every sample (port/yield.hpp).
template <typename T, typename Traj, typename Yield = NoYield>
inline TrajectoryCheck<T> check(const Model<T>& m, const Traj& traj,
                                const AxisMotionLimits<T>& lim, T step_s, Yield yield = Yield{}) {
  TrajectoryCheck<T> r{};
  r.status = Status::Ok;
  // Uniform samples no further apart than step_s, the last one at the end; never more than
  // k_max_check_samples (a duration no one means is refused, not sampled for ever).
  const T duration = traj.duration();
  if (!(step_s > 0) || !(duration >= 0) ||
      !(duration / step_s < static_cast<T>(k_max_check_samples))) {
    r.status = Status::InvalidArgument;
    return r;
  }
  long n = static_cast<long>(duration / step_s);
  if (static_cast<T>(n) * step_s < duration) ++n;
  const T h = n > 0 ? duration / static_cast<T>(n) : step_s;
  Vec3<T> a[4] = {};  // axis angles of the last samples, newest first
  IkOptions<T> opt = default_ik_options<T>();
  for (long k = 0; k <= n; ++k) {
    const T t = k < n ? static_cast<T>(k) * h : duration;
    const Vec3<T> p = traj.position(t);
    const IkResult<T> ik = inverse(m, p, opt);
    if (ik.status != Status::Ok) {
      r.status = ik.status;
      r.time_s = t;
      r.quantity = Quantity::Position;
      r.index = ik.limit.joint;
      r.value = ik.limit.value_rad;
      r.limit = ik.limit.value_rad < ik.limit.min_rad ? ik.limit.min_rad : ik.limit.max_rad;
      r.target_m = p;
      return r;
    }
    opt.theta1_on_axis_rad = ik.q[0];
    for (usize i = 3; i > 0; --i) a[i] = a[i - 1];
    a[0] = axis_from_control(control_angles(ik.q));
    for (usize ax = 0; ax < 3; ++ax) {
      T val[3] = {0, 0, 0};
      const long have = k;  // samples before this one
      if (have >= 1) val[0] = (a[0][ax] - a[1][ax]) / h;
      if (have >= 2) val[1] = (a[0][ax] - 2 * a[1][ax] + a[2][ax]) / (h * h);
      if (have >= 3) val[2] = (a[0][ax] - 3 * a[1][ax] + 3 * a[2][ax] - a[3][ax]) / (h * h * h);
      const T bound[3] = {lim.speed[ax], lim.accel[ax], lim.jerk[ax]};
      for (usize q = 0; q < 3; ++q) {
        if (have < static_cast<long>(q + 1)) continue;
        const T ratio = math::fabs(val[q]) / bound[q];
        if (ratio > r.peak_ratio) r.peak_ratio = ratio;
        if (ratio > 1 && r.status == Status::Ok) {
          r.status = Status::Infeasible;
          r.time_s = t;
          r.quantity = static_cast<Quantity>(q + 1);
          r.index = static_cast<u8>(ax + 1);
          r.value = val[q];
          r.limit = bound[q];
          r.target_m = p;
        }
      }
    }
    if (r.status != Status::Ok) return r;
    yield();
  }
  return r;
}

// Plans `path` with `timing` at the fastest path speed, up to `limits.speed`, whose
// trajectory passes check(); bisection on the speed to 0.1 %. Returns the check of the
// planned trajectory: Ok, or the reason no speed works (a position violation cannot be cured
// by going slower).
template <typename T, usize Cap>
inline TrajectoryCheck<T> plan_within_limits(const Model<T>& m, const motion::Path<T, Cap>& path,
                                             motion::Timing timing,
                                             const motion::PathLimits<T>& limits,
                                             const AxisMotionLimits<T>& axis, T step_s,
                                             motion::CartesianTrajectory<T, Cap>& out) {
  TrajectoryCheck<T> c{};
  if (out.plan(path, timing, limits) != Status::Ok) {
    c.status = Status::InvalidArgument;
    return c;
  }
  c = check(m, out, axis, step_s);
  if (c.status == Status::Ok || c.quantity == Quantity::Position) return c;
  // Velocity scales with the speed, acceleration with its square: start from a safe guess.
  T lo = 0, hi = limits.speed;
  for (int it = 0; it < 40 && hi - lo > static_cast<T>(1e-3f) * limits.speed; ++it) {
    const T mid = (lo + hi) / 2;
    motion::PathLimits<T> l = limits;
    l.speed = mid;
    out.plan(path, timing, l);
    const TrajectoryCheck<T> cm = check(m, out, axis, step_s);
    if (cm.status == Status::Ok) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  if (!(lo > 0)) return c;
  motion::PathLimits<T> l = limits;
  l.speed = lo;
  out.plan(path, timing, l);
  return check(m, out, axis, step_s);
}

// A jerk-limited, synchronised move of the three drive axes from joint configuration q0 to
// q1 (both at rest), in drive-axis space so that every motor's limits apply as they are.
template <typename T>
inline motion::CalculationError joint_move(const Joints<T>& q0, const Joints<T>& q1,
                                           const AxisMotionLimits<T>& lim,
                                           motion::Trajectory<T, 3>& out) {
  const Vec3<T> a0 = axis_from_control(control_angles(q0));
  const Vec3<T> a1 = axis_from_control(control_angles(q1));
  motion::Input<T, 3> in{};
  in.synchronize = true;
  for (usize i = 0; i < 3; ++i) {
    in.current_position[i] = a0[i];
    in.target_position[i] = a1[i];
    in.max_velocity[i] = lim.speed[i];
    in.max_acceleration[i] = lim.accel[i];
    in.max_jerk[i] = lim.jerk[i];
  }
  return motion::calculate(in, out);
}

// Joint configuration of a joint move at time t (drive-axis angles mapped back).
template <typename T>
inline Joints<T> joint_move_at(const Model<T>& m, const motion::Trajectory<T, 3>& tr, T t) {
  T p[3], v[3], a[3];
  tr.at_time(t, p, v, a);
  return joints_from_control(m, control_from_axis(Vec3<T>{{p[0], p[1], p[2]}}));
}

// Point mode on this arm: steps the target by `step_m` along axis 0..2 (x, y, z) only if the
// new target is reachable inside the joint ranges; otherwise the target stays and the IK
// result says why (the joint, its value and its range, or the reach).
template <typename T>
inline IkResult<T> point_mode_step(const Model<T>& m, motion::PointMode<T>& pm, usize axis,
                                   T step_m) {
  const Vec3<T> next = pm.stepped(axis, step_m);
  const IkResult<T> r = inverse(m, next);
  if (r.status == Status::Ok) pm.set_target(next);
  return r;
}

}  // namespace worm3dof
}  // namespace tendril
