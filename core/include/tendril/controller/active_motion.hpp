// The motions the worm-arm controller queues and executes: what a queue entry holds, the
// check that accepts or refuses it before the arm moves, the running motion evaluated by
// time, and the speed scale that feed hold, resume and reduced mode act on.
//
// A queued motion is a few numbers (kind, target, speed), not a trajectory: it is checked
// against the soft joint ranges and the drive limits when it is queued, from the pose where
// the motion before it ends, and planned again when it starts. Only the running motion holds
// a trajectory, which is evaluated analytically at the motion's own time tau; tau advances at
// s x real time, the speed scale s in [0, 1] (1: as planned). Scaling time keeps the arm on
// its path: the endpoint slows down along it, stops on it (s = 0) and continues from there.
#pragma once

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/arms/worm3dof_trajectory.hpp"
#include "tendril/controller/feed_scale.hpp"
#include "tendril/controller/monitors.hpp"
#include "tendril/controller/stored_paths.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/motion/cartesian_trajectory.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/motion/path.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/yield.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

enum class MotionKind : u8 {
  Line = 0,    // move: straight line to target (m) at speed (m/s)
  Joints = 1,  // joints: synchronised drive-axis S-curves to target (theta1..3, rad), speed (rad/s)
  Run = 2,     // run: approach line, then a stored shape
};

template <typename T>
struct MotionEntry {
  MotionKind kind;
  protocol::RunShape shape;  // Run
  Vec3<T> target;            // Line: endpoint (m); Joints: theta1..theta3 (rad)
  T speed;                   // Line: endpoint (m/s); Joints: axis (rad/s); Run: approach (m/s)
};

// Where a motion starts or ends.
template <typename T>
struct Pose {
  Vec3<T> p_m;
  worm3dof::Joints<T> q;
};

// The limits a plan must keep (SI).
template <typename T>
struct PlanLimits {
  worm3dof::AxisMotionLimits<T> axis;  // drive-axis speed, acceleration, jerk
  T path_accel;                        // endpoint (m/s^2)
  T path_jerk;                         // endpoint (m/s^3)
  T endpoint_speed;                    // cap on the endpoint speed (m/s): reduced or max
};

// Samples the trajectory check takes at most: bounds the time a `move` costs to accept (one
// IK a sample).
constexpr usize k_check_samples = 500;

// The check's step: duration / k_check_samples, but at least 2 ms in double and 10 ms in
// single precision, where the third difference of IK angles rounded to ~3e-7 rad would
// otherwise read as jerk (8 x 3e-7 rad / h^3 is 2.4 rad/s^3 at 10 ms, against a 105 rad/s^3
// limit; at 1 ms it would be 2400).
template <typename T>
inline T check_step_s(T duration_s) {
  const T floor = sizeof(T) <= 4 ? static_cast<T>(0.01) : static_cast<T>(0.002);
  const T step = duration_s / static_cast<T>(k_check_samples);
  return step > floor ? step : floor;
}

// A refused trajectory as a Fault in protocol units: JointLimit names the joint, its angle
// and the bound (deg); OutOfReach the shoulder-wrist distance and the reach it passes (mm);
// Infeasible the drive axis (1..3; +10 for its acceleration, +20 its jerk), the value and the
// limit (deg/s, deg/s^2, deg/s^3).
template <typename T>
inline Fault<T> trajectory_fault(const worm3dof::Model<T>& m,
                                 const worm3dof::TrajectoryCheck<T>& c) {
  if (c.status == Status::Ok) return no_fault<T>();
  if (c.status == Status::OutOfReach) {
    const worm3dof::IkResult<T> ik = worm3dof::inverse(m, c.target_m);
    const T lim = ik.wrist_distance_m > ik.reach_max_m ? ik.reach_max_m : ik.reach_min_m;
    return make_fault(c.status, 0, ik.wrist_distance_m * static_cast<T>(1000),
                      lim * static_cast<T>(1000));
  }
  const i8 quantity = c.status != Status::Infeasible                         ? 0
                      : c.quantity == worm3dof::Quantity::Acceleration ? 10
                      : c.quantity == worm3dof::Quantity::Jerk         ? 20
                                                                       : 0;
  return make_fault(c.status, static_cast<i8>(c.index + quantity), math::rad_to_deg(c.value),
                    math::rad_to_deg(c.limit));
}

// An IK failure as a Fault with `code` (JointLimit/OutOfReach as trajectory_fault).
template <typename T>
inline Fault<T> ik_fault(const worm3dof::IkResult<T>& ik, Status code) {
  if (ik.status == Status::OutOfReach) {
    const T lim = ik.wrist_distance_m > ik.reach_max_m ? ik.reach_max_m : ik.reach_min_m;
    return make_fault(code, 0, ik.wrist_distance_m * static_cast<T>(1000),
                      lim * static_cast<T>(1000));
  }
  const T bound = ik.limit.value_rad < ik.limit.min_rad ? ik.limit.min_rad : ik.limit.max_rad;
  return make_fault(code, static_cast<i8>(ik.limit.joint), math::rad_to_deg(ik.limit.value_rad),
                    math::rad_to_deg(bound));
}

// Plans the line from a to b at `speed` (m/s) with S-curve timing.
template <typename T>
inline Status plan_line(const Vec3<T>& a, const Vec3<T>& b, T speed, const PlanLimits<T>& lim,
                        motion::CartesianTrajectory<T, k_path_capacity>& out) {
  return out.plan(motion::line<T, k_path_capacity>(a, b), motion::Timing::SCurve,
                  motion::PathLimits<T>{speed, lim.path_accel, lim.path_jerk});
}

// Checks a Cartesian trajectory on the soft model; Ok or the first offending sample. A
// trajectory refused for a drive limit is scanned on for a target outside the joint ranges,
// which is reported instead: going slower cures the first, nothing cures the second.
template <typename T, typename Yield = NoYield>
inline Fault<T> check_cartesian(const worm3dof::Model<T>& soft,
                                const motion::CartesianTrajectory<T, k_path_capacity>& tr,
                                const PlanLimits<T>& lim, Yield yield = Yield{}) {
  const T step = check_step_s(tr.duration());
  const worm3dof::TrajectoryCheck<T> c = worm3dof::check(soft, tr, lim.axis, step, yield);
  if (c.status == Status::Infeasible) {
    worm3dof::IkOptions<T> opt = worm3dof::default_ik_options<T>();
    for (T t = c.time_s; t < tr.duration() + step; t += step) {
      const worm3dof::IkResult<T> ik =
          worm3dof::inverse(soft, tr.position(math::min(t, tr.duration())), opt);
      if (ik.status != Status::Ok) return ik_fault(ik, ik.status);
      opt.theta1_on_axis_rad = ik.q[0];
      yield();
    }
  }
  return trajectory_fault(soft, c);
}

// Samples of a joint move taken to find its peak endpoint speed and theta3's extremes.
constexpr usize k_joint_move_samples = 40;

// Plans a joint move from q0 to q1 with drive-axis speed `speed` (rad/s), stretched in time
// if its endpoint would pass lim.endpoint_speed (speed, acceleration and jerk scaled by
// 1/k, 1/k^2, 1/k^3 give the same motion k times slower). `peak_m_s` receives the endpoint's
// peak speed (sampled). With `soft` non-null, every sample is checked against its ranges.
template <typename T, typename Yield = NoYield>
inline Fault<T> plan_joint_move(const worm3dof::Model<T>& m, const worm3dof::Joints<T>& q0,
                                const worm3dof::Joints<T>& q1, T speed, const PlanLimits<T>& lim,
                                const worm3dof::Model<T>* soft, motion::Trajectory<T, 3>& out,
                                T& peak_m_s, Yield yield = Yield{}) {
  worm3dof::AxisMotionLimits<T> al = lim.axis;
  for (usize i = 0; i < 3; ++i) al.speed[i] = math::min(speed, lim.axis.speed[i]);
  for (int pass = 0; pass < 2; ++pass) {
    const motion::CalculationError e = worm3dof::joint_move(q0, q1, al, out);
    if (e.status != Status::Ok) {
      return make_fault(Status::Infeasible, static_cast<i8>(e.axis + 1), static_cast<T>(0),
                        static_cast<T>(0));
    }
    peak_m_s = 0;
    const T h = out.duration / static_cast<T>(k_joint_move_samples);
    Vec3<T> prev = worm3dof::forward(m, q0).p_m;
    for (usize k = 1; k <= k_joint_move_samples && h > 0; ++k) {
      const worm3dof::Joints<T> q = worm3dof::joint_move_at(m, out, h * static_cast<T>(k));
      if (soft != nullptr && pass == 0) {
        const worm3dof::LimitViolation<T> v = worm3dof::check_limits(*soft, q);
        if (v.violated) {
          const T bound = v.value_rad < v.min_rad ? v.min_rad : v.max_rad;
          return make_fault(Status::JointLimit, static_cast<i8>(v.joint),
                            math::rad_to_deg(v.value_rad), math::rad_to_deg(bound));
        }
      }
      const Vec3<T> p = worm3dof::forward(m, q).p_m;
      peak_m_s = math::max(peak_m_s, norm(p - prev) / h);
      prev = p;
      yield();
    }
    // Sampled differences under-read the peak a little: keep 5 % clear of the cap.
    const T cap = lim.endpoint_speed * static_cast<T>(0.95);
    if (!(peak_m_s > cap) || pass == 1) break;
    const T k = peak_m_s / cap;
    for (usize i = 0; i < 3; ++i) {
      al.speed[i] /= k;
      al.accel[i] /= k * k;
      al.jerk[i] /= k * k * k;
    }
  }
  return no_fault<T>();
}

// `soft` with each joint range widened to take in q: a joint move that starts past a range
// (after a jog or an alarm there) is checked as coming back, not refused at its first sample.
// theta4's range follows theta2's and theta3's.
template <typename T>
inline worm3dof::Model<T> widened_to(const worm3dof::Model<T>& soft, const worm3dof::Joints<T>& q) {
  worm3dof::Model<T> m = soft;
  for (usize j = 0; j < 3; ++j) {
    m.joint_rad[j].min = math::min(m.joint_rad[j].min, q[j]);
    m.joint_rad[j].max = math::max(m.joint_rad[j].max, q[j]);
  }
  return m;
}

// Checks `e` as it would run from `from`, and gives the pose where it ends. Refuses (before
// anything moves) with the first limit it would break. `yield` is called between the check's
// samples (port/yield.hpp); `from` is copied first, as what yield runs may move it.
template <typename T, typename Yield = NoYield>
inline Fault<T> check_entry(const worm3dof::Model<T>& m, const worm3dof::Model<T>& soft,
                            const MotionEntry<T>& e, const Pose<T> from, const PlanLimits<T>& lim,
                            Pose<T>& end, Yield yield = Yield{}) {
  motion::CartesianTrajectory<T, k_path_capacity> tr;
  switch (e.kind) {
    case MotionKind::Line: {
      if (plan_line(from.p_m, e.target, e.speed, lim, tr) != Status::Ok) {
        return make_fault(Status::InvalidArgument, 4, e.speed * static_cast<T>(1000),
                          static_cast<T>(0));
      }
      const Fault<T> f = check_cartesian(soft, tr, lim, yield);
      if (f.raised()) return f;
      const worm3dof::IkResult<T> ik = worm3dof::inverse(soft, e.target);
      if (ik.status != Status::Ok) return ik_fault(ik, ik.status);
      end = Pose<T>{e.target, ik.q};
      return no_fault<T>();
    }
    case MotionKind::Joints: {
      worm3dof::Joints<T> q1 = worm3dof::complete(m, e.target[0], e.target[1], e.target[2]);
      const worm3dof::LimitViolation<T> v = worm3dof::check_limits(soft, q1);
      if (v.violated) {
        const T bound = v.value_rad < v.min_rad ? v.min_rad : v.max_rad;
        return make_fault(Status::JointLimit, static_cast<i8>(v.joint),
                          math::rad_to_deg(v.value_rad), math::rad_to_deg(bound));
      }
      motion::Trajectory<T, 3> jt;
      T peak = 0;
      const worm3dof::Model<T> around = widened_to(soft, from.q);
      const Fault<T> f = plan_joint_move(m, from.q, q1, e.speed, lim, &around, jt, peak, yield);
      if (f.raised()) return f;
      end = Pose<T>{worm3dof::forward(m, q1).p_m, q1};
      return no_fault<T>();
    }
    case MotionKind::Run: {
      StoredPath<T> path;
      if (stored_path(e.shape, path) != Status::Ok) {
        return make_fault(Status::InvalidArgument, 0, static_cast<T>(e.shape), static_cast<T>(0));
      }
      const Vec3<T> start = path.start();
      if (plan_line(from.p_m, start, e.speed, lim, tr) != Status::Ok) {
        return make_fault(Status::InvalidArgument, 0, e.speed * static_cast<T>(1000),
                          static_cast<T>(0));
      }
      Fault<T> f = check_cartesian(soft, tr, lim, yield);
      if (f.raised()) return f;
      const T speed = math::min(stored_path_speed_m_s<T>(), lim.endpoint_speed);
      if (plan_stored(e.shape, speed, lim.path_accel, lim.path_jerk, tr) != Status::Ok) {
        return make_fault(Status::InvalidArgument, 0, speed * static_cast<T>(1000),
                          static_cast<T>(0));
      }
      f = check_cartesian(soft, tr, lim, yield);
      if (f.raised()) return f;
      const Vec3<T> last = tr.position(tr.duration());
      const worm3dof::IkResult<T> ik = worm3dof::inverse(soft, last);
      if (ik.status != Status::Ok) return ik_fault(ik, ik.status);
      end = Pose<T>{last, ik.q};
      return no_fault<T>();
    }
  }
  return make_fault(Status::InvalidArgument, 0, static_cast<T>(0), static_cast<T>(0));
}

// The ramp time that changes the speed scale by |ds| at nominal axis rates `axis_rate`
// (rad/s) and endpoint speed `path_speed` (m/s) while the ramp's own contribution to the
// acceleration (ds' v) and jerk (ds'' v) stays within the limits: the quintic's peak slope is
// 1.875 |ds| / T and its peak curvature 5.774 |ds| / T^2. At least 10 ms.
template <typename T>
inline T ramp_time_s(T ds, const Vec3<T>& axis_rate, T path_speed, const PlanLimits<T>& lim) {
  ds = math::fabs(ds);
  T t = static_cast<T>(0.01);
  const T k1 = static_cast<T>(1.875), k2 = static_cast<T>(5.7735);
  for (usize i = 0; i < 3; ++i) {
    const T v = math::fabs(axis_rate[i]) * ds;
    t = math::max(t, k1 * v / lim.axis.accel[i]);
    t = math::max(t, math::sqrt(k2 * v / lim.axis.jerk[i]));
  }
  const T v = path_speed * ds;
  t = math::max(t, k1 * v / lim.path_accel);
  t = math::max(t, math::sqrt(k2 * v / lim.path_jerk));
  return t;
}

// The running motion.
template <typename T>
class ActiveMotion {
 public:
  enum class Phase : u8 {
    None = 0,
    Line = 1,      // a move
    Joints = 2,    // a joint move
    Approach = 3,  // the line to a stored shape's start
    Shape = 4,     // the stored shape
  };

  Phase phase() const { return phase_; }
  bool active() const { return phase_ != Phase::None; }
  bool cartesian() const {
    return phase_ == Phase::Line || phase_ == Phase::Approach || phase_ == Phase::Shape;
  }
  bool tracking() const { return phase_ == Phase::Shape; }
  T duration() const { return phase_ == Phase::Joints ? u_.joints.duration : u_.cart.duration(); }
  T peak_endpoint_m_s() const { return peak_m_s_; }
  void clear() { phase_ = Phase::None; }

  // Plans `e` from `from`. Status Ok, or the plan's failure (the entry was checked when
  // queued, so only a change of limits since can make it fail).
  Status start(const worm3dof::Model<T>& m, const MotionEntry<T>& e, const Pose<T>& from,
               const PlanLimits<T>& lim) {
    phase_ = Phase::None;
    switch (e.kind) {
      case MotionKind::Line: {
        const T speed = math::min(e.speed, lim.endpoint_speed);
        u_.cart = motion::CartesianTrajectory<T, k_path_capacity>();
        if (plan_line(from.p_m, e.target, speed, lim, u_.cart) != Status::Ok)
          return Status::InvalidArgument;
        peak_m_s_ = speed;
        phase_ = Phase::Line;
        return Status::Ok;
      }
      case MotionKind::Joints: {
        const worm3dof::Joints<T> q1 = worm3dof::complete(m, e.target[0], e.target[1], e.target[2]);
        u_.joints = motion::Trajectory<T, 3>();
        const Fault<T> f =
            plan_joint_move(m, from.q, q1, e.speed, lim,
                            static_cast<const worm3dof::Model<T>*>(nullptr), u_.joints, peak_m_s_);
        if (f.raised()) return f.status;
        phase_ = Phase::Joints;
        return Status::Ok;
      }
      case MotionKind::Run: {
        shape_ = e.shape;
        StoredPath<T> path;
        if (stored_path(e.shape, path) != Status::Ok) return Status::InvalidArgument;
        const Vec3<T> start = path.start();
        if (norm(start - from.p_m) > static_cast<T>(1e-4)) {  // farther than 0.1 mm: approach
          const T speed = math::min(e.speed, lim.endpoint_speed);
          u_.cart = motion::CartesianTrajectory<T, k_path_capacity>();
          if (plan_line(from.p_m, start, speed, lim, u_.cart) != Status::Ok)
            return Status::InvalidArgument;
          peak_m_s_ = speed;
          phase_ = Phase::Approach;
          return Status::Ok;
        }
        return start_shape(lim);
      }
    }
    return Status::InvalidArgument;
  }

  // After the approach: the stored shape itself.
  Status start_shape(const PlanLimits<T>& lim) {
    const T speed = math::min(stored_path_speed_m_s<T>(), lim.endpoint_speed);
    u_.cart = motion::CartesianTrajectory<T, k_path_capacity>();
    if (plan_stored(shape_, speed, lim.path_accel, lim.path_jerk, u_.cart) != Status::Ok) {
      phase_ = Phase::None;
      return Status::InvalidArgument;
    }
    peak_m_s_ = speed;
    phase_ = Phase::Shape;
    return Status::Ok;
  }

  // Endpoint target at motion time tau (Cartesian phases).
  Vec3<T> position(T tau) const { return u_.cart.position(tau); }

  // Joint target at motion time tau (joint phase).
  worm3dof::Joints<T> joints(const worm3dof::Model<T>& m, T tau) const {
    return worm3dof::joint_move_at(m, u_.joints, math::min(tau, u_.joints.duration));
  }

  // Drive-axis rates (rad/s) of a joint move at tau, as planned (s = 1).
  Vec3<T> joint_axis_rates(T tau) const {
    T p[3], v[3], a[3];
    u_.joints.at_time(math::min(tau, u_.joints.duration), p, v, a);
    return Vec3<T>{{v[0], v[1], v[2]}};
  }

 private:
  // One trajectory at a time: a Cartesian one or a joint move share the storage. Both types
  // are trivially copyable, so assigning a fresh value makes that member the active one.
  union Storage {
    Storage() : joints() {}
    motion::Trajectory<T, 3> joints;
    motion::CartesianTrajectory<T, k_path_capacity> cart;
  };
  Storage u_;
  protocol::RunShape shape_ = protocol::RunShape::CircleXy;
  T peak_m_s_ = 0;
  Phase phase_ = Phase::None;
};

}  // namespace controller
}  // namespace tendril
