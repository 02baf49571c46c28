// Holding the end pose while the mobile base moves (the paper's Fig. 15): the arm's rail rides
// on a base that travels along the rail's direction, and the sliders run the other way so that
// the tool stays where it is in the world.
//
// Why only the sliders move. Both sliders moving by the same distance translate C, and with it
// the whole serial part, along the rail without changing anything else: the family of a target
// shifts with the target (lingxtend_ik.hpp). So if the base has moved by b(t) along +x, the
// configuration q0 with both sliders at s_i(t) = s_i(0) - b(t) puts the tool exactly where q0
// put it at the start, in the world; the serial joints stay still. With the whole pose fixed
// (position, heading, pitch, roll) there is no other choice: a full pose has at most two
// members, isolated from each other, so the redundancy cannot buy time. The pose is held until
// the first limit: a slider reaching an end of the rail (slider 1 the start when the base moves
// forward, slider 2 the end when it moves back), or the base moving or accelerating faster than
// the sliders can (1.5 m/s in the paper).
//
// The base's motion along the rail is either a constant velocity for a given time (the sliders
// are assumed to be tracking it already at t = 0), or a rest-to-rest S-curve move of a given
// distance under the base's own limits (motion/rest_to_rest.hpp). The hold time is found by
// sampling the plan at the caller's step and bisecting the first failing step to the scalar's
// resolution.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/rest_to_rest.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

enum class BaseProfile : u8 {
  ConstantVelocity = 0,  // velocity_m_s for duration_s
  Move = 1,              // distance_m from rest to rest under `limits`
};

template <typename T>
struct BaseMotion {
  BaseProfile profile;
  T velocity_m_s;                // ConstantVelocity: signed, along +x of the rail
  T duration_s;                  // ConstantVelocity: how long the base moves (>= 0)
  T distance_m;                  // Move: signed
  motion::AxisLimits<T> limits;  // Move: the base's speed, acceleration and jerk
};

// The base's displacement along the rail's x axis since t = 0 (m, m/s, m/s^2).
template <typename T>
struct BaseTrajectory {
  BaseProfile profile;
  T velocity_m_s;
  T duration_s;
  motion::AxisProfile<T> move;  // Move only

  T duration() const { return duration_s; }

  motion::AxisState<T> at(T t) const {
    if (profile == BaseProfile::Move) return move.at(t);
    const T tc = math::clamp(t, static_cast<T>(0), duration_s);
    return motion::AxisState<T>{velocity_m_s * tc, velocity_m_s, static_cast<T>(0)};
  }
};

// The base's trajectory; false for a motion that is not finite or has a limit that is not
// positive.
template <typename T>
inline bool base_trajectory(const BaseMotion<T>& b, BaseTrajectory<T>& out) {
  out = BaseTrajectory<T>{};
  out.profile = b.profile;
  if (b.profile == BaseProfile::ConstantVelocity) {
    if (!math::isfinite(b.velocity_m_s) || !math::isfinite(b.duration_s) || !(b.duration_s >= 0))
      return false;
    out.velocity_m_s = b.velocity_m_s;
    out.duration_s = b.duration_s;
    return true;
  }
  const motion::AxisLimits<T>& l = b.limits;
  if (!math::isfinite(b.distance_m) || !math::isfinite(l.v_max) || !math::isfinite(l.a_max) ||
      !math::isfinite(l.j_max) || !(l.v_max > 0 && l.a_max > 0 && l.j_max > 0))
    return false;
  motion::rest_to_rest(static_cast<T>(0), b.distance_m, l, out.move);
  out.duration_s = out.move.duration;
  return true;
}

// The sliders' answer to the base, sampled by time; it lasts `duration_s` (the hold time,
// at most the base's duration).
template <typename T>
struct HoldTrajectory {
  Inputs<T> start;
  BaseTrajectory<T> base;
  T duration_s;

  T duration() const { return duration_s; }

  Sample<T> sample(T t) const {
    const motion::AxisState<T> b = base.at(t);
    Sample<T> s{};
    s.status = Status::Ok;
    s.limit = no_violation<T>();
    s.q = start;
    for (usize i = 0; i < 2; ++i) {
      s.q[i] = start[i] - b.p;
      s.qd[i] = -b.v;
      s.qdd[i] = -b.a;
    }
    return s;
  }
};

// The property: the tool's pose in the world (the rail's frame at t = 0) stays that of the start.
template <typename T>
struct PoseStays {
  const Model<T>& m;
  const BaseTrajectory<T>& base;
  Endpoint<T> start;
  T tolerance_m;
  T tolerance_rad;

  bool operator()(T t, const Sample<T>& s, MotionCheck<T>& r) {
    const Endpoint<T> e = forward(m, s.q);
    Vec3<T> world = e.p_m;
    world[0] += base.at(t).p;
    const T d = e.status == Status::Ok ? norm(world - start.p_m) : static_cast<T>(1e30f);
    r.status = Status::Infeasible;
    if (!(d <= tolerance_m)) {
      r.quantity = Quantity::TipDrift;
      r.input = 0;
      r.value = d;
      r.min = 0;
      r.max = tolerance_m;
      return true;
    }
    const T angles[3] = {math::wrap_angle(e.heading_rad - start.heading_rad),
                         math::wrap_angle(e.pitch_rad - start.pitch_rad),
                         math::wrap_angle(e.roll_rad - start.roll_rad)};
    const u8 inputs[3] = {0, 5, 6};
    for (usize k = 0; k < 3; ++k) {
      if (math::fabs(angles[k]) <= tolerance_rad) continue;
      r.quantity = Quantity::OrientationDrift;
      r.input = inputs[k];
      r.value = angles[k];
      r.min = -tolerance_rad;
      r.max = tolerance_rad;
      return true;
    }
    r.status = Status::Ok;
    return false;
  }
};

template <typename T>
struct HoldRequest {
  Inputs<T> start;  // the arm's configuration when the base starts moving
  BaseMotion<T> base;
};

template <typename T>
struct HoldPlan {
  Status status;          // Ok: the pose is held for the whole base motion; JointLimit (a
                          // slider at an end of the rail) or Infeasible (the sliders' speed or
                          // acceleration): the hold ends early, see `ending`; JointLimit /
                          // OutOfReach with held_s 0: the start is outside the limits;
                          // InvalidArgument
  MotionCheck<T> ending;  // what ends the hold and when (time_s = held_s); status Ok when
                          // nothing does
  MotionCheck<T> check;   // of the returned trajectory: Ok, with the peaks (the ending itself
                          // when held_s is 0: the trajectory is then not to be followed)
  HoldTrajectory<T> trajectory;  // from 0 to held_s, within every limit
  T held_s;                      // how long the pose is held
  T base_duration_s;             // how long the base moves
  T peak_slider_speed_m_s;
  T slider_speed_limit_m_s;
};

// Plans the hold: the sliders' motion for the base's, checked at `step_s` (the tool held to
// `tolerance_m` and `tolerance_rad` in the world), cut at the first limit.
template <typename T>
inline HoldPlan<T> plan_hold_pose(const Model<T>& m, const HoldRequest<T>& rq,
                                  const InputLimits<T>& lim, T step_s,
                                  T tolerance_m = drift_tolerance<T>(),
                                  T tolerance_rad = drift_tolerance<T>()) {
  HoldPlan<T> r{};
  r.slider_speed_limit_m_s = math::min(lim.speed[0], lim.speed[1]);
  HoldTrajectory<T>& tr = r.trajectory;
  tr.start = rq.start;
  if (!all_finite(rq.start) || !base_trajectory(rq.base, tr.base) || !valid_limits(lim) ||
      !(step_s > 0)) {
    r.status = Status::InvalidArgument;
    r.check.status = r.ending.status = r.status;
    return r;
  }
  r.base_duration_s = tr.base.duration();
  const Endpoint<T> e0 = forward(m, rq.start);
  Inputs<T> q0 = rq.start;
  const LimitViolation<T> v0 = enforce_limits(m, q0);
  if (e0.status != Status::Ok || v0.violated) {
    r.status = e0.status != Status::Ok              ? e0.status
               : v0.constraint == Constraint::Reach ? Status::OutOfReach
                                                    : Status::JointLimit;
    r.ending.status = r.check.status = r.status;
    r.ending.quantity = Quantity::Position;
    r.ending.constraint = v0.constraint;
    r.ending.input = v0.input;
    r.ending.value = v0.value;
    r.ending.min = v0.min;
    r.ending.max = v0.max;
    return r;
  }

  PoseStays<T> pose{m, tr.base, e0, tolerance_m, tolerance_rad};
  tr.duration_s = r.base_duration_s;
  MotionCheck<T> whole = check(m, tr, lim, step_s, pose);
  if (whole.status == Status::InvalidArgument) {
    r.status = r.check.status = r.ending.status = whole.status;
    return r;
  }
  r.held_s = r.base_duration_s;
  r.ending = whole;
  if (whole.status != Status::Ok) {
    // The first failing step: bisect between the sample before it and it.
    const u32 n = whole.samples > 1 ? whole.samples - 1 : 0;  // index of the offending sample
    const T h = n > 0 ? whole.time_s / static_cast<T>(n) : static_cast<T>(0);
    T good = n > 0 ? whole.time_s - h : static_cast<T>(0), bad = whole.time_s;
    MotionCheck<T> at_bad = whole;
    if (n > 0) {
      for (int it = 0; it < 80; ++it) {
        const T mid = (good + bad) / static_cast<T>(2);
        if (!(mid > good && mid < bad)) break;
        MotionCheck<T> c{};
        if (check_sample(m, tr.sample(mid), mid, lim, pose, c)) {
          bad = mid;
          at_bad = c;
        } else {
          good = mid;
        }
      }
    }
    r.held_s = good;
    r.ending = at_bad;
    r.ending.time_s = good;
  }
  tr.duration_s = r.held_s;
  // Held for no time at all (the start itself breaks a rate limit): there is no trajectory to
  // check, and the ending is the verdict.
  r.check = r.held_s > 0 ? check(m, tr, lim, step_s, pose) : r.ending;
  r.peak_slider_speed_m_s = math::max(r.check.peak_speed[0], r.check.peak_speed[1]);
  r.status = r.check.status != Status::Ok ? r.check.status : r.ending.status;
  return r;
}

}  // namespace lingxtend
}  // namespace tendril
