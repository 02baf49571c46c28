// Timed motions of the LingXtend arm and the check every plan passes before it is returned.
//
// A trajectory is any object with
//   T duration() const;              // s
//   Sample<T> sample(T t) const;     // the six inputs, their rates and accelerations at t (s)
// sampled by time, never by index. The signature motions (lingxtend_rotate_about.hpp,
// lingxtend_duck.hpp, lingxtend_hold_pose.hpp) build theirs on the core's S-curves; check()
// samples one uniformly and reports the first violation: its time, the input, the constraint,
// the value and the range it leaves. What is checked at every sample:
//   - position: every mechanism limit (enforce_limits(): rail, gap, linkage margin, joints);
//   - velocity and acceleration of each input against InputLimits (from the model's motion
//     limits: the sliders' 1.5 m/s of the paper, our choices for the rest);
//   - the motion's own property, given as a functor (the tool tip staying put, the arm staying
//     under an obstacle, the end pose staying fixed in the world).
// Jerk is not checked: the S-curves bound it where they drive an input directly, and a motion
// mapped through the kinematics has no jerk limit to meet.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

// Rate limits of the six inputs: m/s, m/s^2, m/s^3 for the sliders; rad/s, rad/s^2, rad/s^3
// for the joints.
template <typename T>
struct InputLimits {
  T speed[6];
  T accel[6];
  T jerk[6];
};

// The model's motion limits, input by input.
template <typename T>
inline InputLimits<T> input_limits(const Model<T>& m) {
  InputLimits<T> l{};
  for (usize i = 0; i < 6; ++i) {
    const bool slider = i < 2;
    l.speed[i] = slider ? m.motion.slider_speed_m_s : m.motion.joint_speed_rad_s;
    l.accel[i] = slider ? m.motion.slider_accel_m_s2 : m.motion.joint_accel_rad_s2;
    l.jerk[i] = slider ? m.motion.slider_jerk_m_s3 : m.motion.joint_jerk_rad_s3;
  }
  return l;
}

// The state of the arm at one time of a trajectory.
template <typename T>
struct Sample {
  Status status;            // Ok; otherwise no configuration exists at this time (position)
  LimitViolation<T> limit;  // why, when not Ok
  Inputs<T> q;              // m, rad
  Inputs<T> qd;             // m/s, rad/s
  Inputs<T> qdd;            // m/s^2, rad/s^2
};

// How far the tool may drift from where a motion must keep it: 1 um and 1 urad, plus what the
// scalar's rounding allows (256 machine epsilons of a metre or a radian: 3e-5 in float).
template <typename T>
constexpr T drift_tolerance() {
  return static_cast<T>(1e-6) + static_cast<T>(256) * math::epsilon<T>();
}

// What a sample violates.
enum class Quantity : u8 {
  None = 0,
  Position = 1,          // a mechanism limit: see `constraint`
  Velocity = 2,          // an input's speed
  Acceleration = 3,      // an input's acceleration
  Clearance = 4,         // the arm too high under an obstacle (value: its top, m)
  TipDrift = 5,          // the tool tip moved (value: its distance from where it must be, m)
  OrientationDrift = 6,  // the tool turned (value: the angle, rad; input 0 heading, 5 pitch,
                         // 6 roll)
};

constexpr const char* quantity_name(Quantity q) {
  return q == Quantity::None               ? "none"
         : q == Quantity::Position         ? "position"
         : q == Quantity::Velocity         ? "velocity"
         : q == Quantity::Acceleration     ? "acceleration"
         : q == Quantity::Clearance        ? "clearance"
         : q == Quantity::TipDrift         ? "tip_drift"
         : q == Quantity::OrientationDrift ? "orientation_drift"
                                           : "unknown";
}

// The verdict on a trajectory: Ok, or its first offending sample.
template <typename T>
struct MotionCheck {
  Status status;  // Ok; JointLimit or OutOfReach (position); Infeasible (rates, the
                  // motion's property); InvalidArgument (bad step, too many samples)
  T time_s;       // of the first offending sample
  Quantity quantity;
  Constraint constraint;  // for Position: which mechanism limit
  u8 input;               // 1-based input (1, 2: sliders; 3..6: theta1..theta4); 0: both
                          // sliders, or not one input
  T value;                // m, rad, m/s, rad/s, m/s^2, rad/s^2 (see Quantity)
  T min;                  // the range the value must stay in (rates: [-limit, limit])
  T max;
  Inputs<T> peak_speed;  // largest |rate| of each input over the samples checked
  Inputs<T> peak_accel;  // largest |acceleration| of each input
  u32 samples;           // samples checked
};

// A motion property that always holds.
struct NoProperty {
  template <typename T>
  bool operator()(T, const Sample<T>&, MotionCheck<T>&) {
    return false;
  }
};

// Most samples check() takes, so that a nonsensical step is refused rather than run for ever.
constexpr u32 kMaxCheckSamples = static_cast<u32>(1) << 22;

// Relative slack on rate limits: a profile cruising at its limit must pass.
template <typename T>
constexpr T rate_tolerance() {
  return static_cast<T>(64) * math::epsilon<T>();
}

// Checks one sample at time t: positions, rates, accelerations, then the property. Updates the
// peaks; returns true and fills the verdict's status, time, quantity, input, value and range
// when the sample violates something.
template <typename T, typename Property>
inline bool check_sample(const Model<T>& m, const Sample<T>& s, T t, const InputLimits<T>& lim,
                         Property& prop, MotionCheck<T>& r) {
  r.time_s = t;
  r.constraint = Constraint::None;
  if (s.status != Status::Ok) {
    r.status = s.status;
    r.quantity = Quantity::Position;
    r.constraint = s.limit.constraint;
    r.input = s.limit.input;
    r.value = s.limit.value;
    r.min = s.limit.min;
    r.max = s.limit.max;
    return true;
  }
  Inputs<T> q = s.q;
  const LimitViolation<T> v = enforce_limits(m, q);
  if (v.violated) {
    r.status = v.constraint == Constraint::Reach ? Status::OutOfReach : Status::JointLimit;
    r.quantity = Quantity::Position;
    r.constraint = v.constraint;
    r.input = v.input;
    r.value = v.value;
    r.min = v.min;
    r.max = v.max;
    return true;
  }
  const T slack = static_cast<T>(1) + rate_tolerance<T>();
  for (usize i = 0; i < 6; ++i) {
    const T sp = math::fabs(s.qd[i]), ac = math::fabs(s.qdd[i]);
    r.peak_speed[i] = math::max(r.peak_speed[i], sp);
    r.peak_accel[i] = math::max(r.peak_accel[i], ac);
  }
  for (usize k = 0; k < 2; ++k) {
    for (usize i = 0; i < 6; ++i) {
      const T val = k == 0 ? s.qd[i] : s.qdd[i];
      const T bound = k == 0 ? lim.speed[i] : lim.accel[i];
      if (!(math::fabs(val) <= bound * slack)) {
        r.status = Status::Infeasible;
        r.quantity = k == 0 ? Quantity::Velocity : Quantity::Acceleration;
        r.input = static_cast<u8>(i + 1);
        r.value = val;
        r.min = -bound;
        r.max = bound;
        return true;
      }
    }
  }
  return prop(t, s, r);
}

// Samples `traj` uniformly at most `step_s` apart (the first and last samples at its ends) and
// returns Ok with the peaks, or the first offending sample.
template <typename T, typename Traj, typename Property>
inline MotionCheck<T> check(const Model<T>& m, const Traj& traj, const InputLimits<T>& lim,
                            T step_s, Property& prop) {
  MotionCheck<T> r{};
  r.status = Status::Ok;
  const T duration = traj.duration();
  if (!(step_s > 0) || !(duration >= 0) ||
      !(duration / step_s < static_cast<T>(kMaxCheckSamples))) {
    r.status = Status::InvalidArgument;
    return r;
  }
  u32 n = static_cast<u32>(duration / step_s);
  if (static_cast<T>(n) * step_s < duration) ++n;
  const T h = n > 0 ? duration / static_cast<T>(n) : static_cast<T>(0);
  for (u32 k = 0; k <= n; ++k) {
    const T t = k < n ? static_cast<T>(k) * h : duration;
    ++r.samples;
    if (check_sample(m, traj.sample(t), t, lim, prop, r)) return r;
  }
  r.status = Status::Ok;
  r.quantity = Quantity::None;
  r.time_s = duration;
  return r;
}

template <typename T, typename Traj>
inline MotionCheck<T> check(const Model<T>& m, const Traj& traj, const InputLimits<T>& lim,
                            T step_s) {
  NoProperty none;
  return check(m, traj, lim, step_s, none);
}

// ---------------------------------------------------------------------------------------------
// Joint moves: the six inputs from one configuration to another, at rest at both ends, on
// synchronised S-curves (motion/otg.hpp) under each input's own limits.

template <typename T>
inline motion::CalculationError joint_move(const Inputs<T>& from, const Inputs<T>& to,
                                           const InputLimits<T>& lim,
                                           motion::Trajectory<T, 6>& out) {
  motion::Input<T, 6> in{};
  in.synchronize = true;
  for (usize i = 0; i < 6; ++i) {
    in.current_position[i] = from[i];
    in.target_position[i] = to[i];
    in.max_velocity[i] = lim.speed[i];
    in.max_acceleration[i] = lim.accel[i];
    in.max_jerk[i] = lim.jerk[i];
  }
  return motion::calculate(in, out);
}

// The sample of a joint move at time t (s) from its start.
template <typename T>
inline Sample<T> joint_move_sample(const motion::Trajectory<T, 6>& tr, T t) {
  Sample<T> s{};
  s.status = Status::Ok;
  s.limit = no_violation<T>();
  for (usize i = 0; i < 6; ++i) {
    const motion::AxisState<T> a = tr.axis[i].at(t);
    s.q[i] = a.p;
    s.qd[i] = a.v;
    s.qdd[i] = a.a;
  }
  return s;
}

// Whether every limit of lim is positive and finite.
template <typename T>
inline bool valid_limits(const InputLimits<T>& lim) {
  for (usize i = 0; i < 6; ++i) {
    const T v[3] = {lim.speed[i], lim.accel[i], lim.jerk[i]};
    for (usize k = 0; k < 3; ++k)
      if (!(math::isfinite(v[k]) && v[k] > 0)) return false;
  }
  return true;
}

}  // namespace lingxtend
}  // namespace tendril
