// Rotating the tool about a fixed point (the paper's Fig. 13): the tool tip stays where it is
// while the tool's heading, and optionally its pitch, sweep a requested range.
//
// What is possible. The tip P and the roll stay; the heading psi = theta1 + theta2 is the
// redundant coordinate of the five-constraint task (lingxtend_ik.hpp), so sweeping it alone
// moves along one IK family: the sliders translate together and theta1, theta2 turn. The pitch
// can sweep too: it sets C's height (Z_C = z - d4 sin(theta3)), so the sliders also split or
// close, and it changes the planar reach d3 + d4 cos(theta3); each pitch has its own family.
// For a given heading and pitch the configuration is a full pose: the elbow sits `run` behind
// the tip along the heading, link d2 must reach it from the line of C (y = e4), and of the two
// places for C along the rail (one per sign of cos(theta1)) the start's is kept all along.
// Hence:
//   - a heading the family cannot take with this sign of cos(theta1) ends the sweep: where the
//     elbow is more than d2 across the rail from C's line (Reach), the family turns back, at
//     theta1 = +-90 deg (link d2 across the rail, a singular configuration of the Jacobian,
//     where the sliders' rate per unit of heading grows without bound);
//   - so does any mechanism limit: the rail's ends, theta1's and theta2's ranges, and with a
//     pitch sweep the gap and the linkage margin.
// The path is the straight line from (psi0, pitch0) to (psi0 + sweep, pitch0 + change), timed
// by one rest-to-rest S-curve of its parameter (motion/rest_to_rest.hpp) under the heading's
// and the pitch's speed, acceleration and jerk limits. The inputs follow through a closed form
// evaluated on jets (math/jet.hpp), so their rates and accelerations are exact. When an input
// would pass its own rate limit the whole motion is slowed by time scaling (speeds scale with
// k, accelerations with k^2), never reshaped.
//
// Fixed capacity, no heap: the range is scanned at kRotateScanSteps points (and the first
// failure located by bisection); an excursion outside the limits narrower than one step can only
// be caught by the final check, which samples the timed trajectory at the caller's step.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "tendril/math/jet.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/rest_to_rest.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

constexpr u32 kRotateScanSteps = 1024;

namespace detail {

// The configuration (as jets) with the tool tip at p, heading psi, pitch, roll, and the given
// sign of cos(theta1). Status OutOfReach (with `limit`) where C cannot be at the height the
// pitch needs or link d2 cannot reach the elbow from C's line; limits are not checked.
template <typename T>
struct PoseJets {
  Status status;
  LimitViolation<T> limit;
  Jet<T> q[6];
};

template <typename T>
inline PoseJets<T> pose_jets(const Model<T>& m, const Vec3<T>& p, const Jet<T>& psi,
                             const Jet<T>& pitch, T roll, T sign_c1) {
  PoseJets<T> r{};
  r.status = Status::Ok;
  r.limit = no_violation<T>();
  const T tol = limit_tolerance<T>();
  const T base = m.pivot_height_m + m.apex_height_m;
  // C's height from the pitch (eq. 15, theta3 from the horizontal), the links' spread from it.
  const Jet<T> rise = constant(p[2] - base) - m.d4_m * math::sin(pitch);
  if (!(rise.v >= -tol && rise.v <= m.link_m + tol)) {
    r.status = Status::OutOfReach;
    r.limit = violation<T>(Constraint::Reach, 0, rise.v + base, base, base + m.link_m);
    return r;
  }
  Jet<T> w2 = constant(m.link_m * m.link_m) - rise * rise;
  if (w2.v < 0) w2 = constant(static_cast<T>(0));
  const Jet<T> spread = math::sqrt(w2);
  // The elbow: behind the tip by the second planar link, along the heading.
  const Jet<T> run = constant(m.d3_m) + m.d4_m * math::cos(pitch);
  const Jet<T> ex = constant(p[0]) - run * math::cos(psi);
  const Jet<T> ey = constant(p[1]) - run * math::sin(psi);
  const Jet<T> sin1 = (static_cast<T>(1) / m.d2_m) * (ey - constant(m.apex_lateral_m));
  if (!(math::fabs(sin1.v) <= static_cast<T>(1) + tol)) {
    r.status = Status::OutOfReach;
    r.limit = violation<T>(Constraint::Reach, 0, math::fabs(ey.v - m.apex_lateral_m),
                           static_cast<T>(0), m.d2_m);
    return r;
  }
  Jet<T> c2 = constant(static_cast<T>(1)) - sin1 * sin1;
  if (c2.v < 0) c2 = constant(static_cast<T>(0));
  const Jet<T> cos1 = sign_c1 * math::sqrt(c2);
  Jet<T> theta1 = math::atan2(sin1, cos1);
  theta1.v = into_range(theta1.v, m.joint_rad[0]);
  // C = elbow - d2 e(theta1); slider 1 from eq. 1, slider 2 from the split.
  const Jet<T> cx = ex - m.d2_m * cos1;
  const Jet<T> s1 = cx - constant(m.slider_length_m / static_cast<T>(2)) - spread;
  r.q[0] = s1;
  r.q[1] = s1 + constant(m.gear_distance_m) + static_cast<T>(2) * spread;
  r.q[2] = theta1;
  r.q[3] = psi - theta1;
  r.q[3].v = math::wrap_angle(r.q[3].v);
  r.q[4] = pitch;
  r.q[5] = constant(roll);
  return r;
}

}  // namespace detail

// A sweep about the tool tip, sampled by time.
template <typename T>
struct RotateTrajectory {
  Vec3<T> point_m;      // the tool tip, fixed
  T heading0_rad;       // theta1 + theta2 at the start (not wrapped)
  T heading_sweep_rad;  // signed
  T pitch0_rad;
  T pitch_change_rad;  // signed
  T roll_rad;
  T sign_c1;                    // +1 or -1: the sign of cos(theta1), kept all along
  motion::AxisProfile<T> path;  // the path parameter, 0 to 1, at rest at both ends

  T duration() const { return path.duration; }

  // Heading and pitch at time t (rad), with their rates (rad/s) and accelerations (rad/s^2).
  Jet<T> heading(T t) const {
    const motion::AxisState<T> s = path.at(t);
    return Jet<T>{heading0_rad + heading_sweep_rad * s.p, heading_sweep_rad * s.v,
                  heading_sweep_rad * s.a};
  }
  Jet<T> pitch(T t) const {
    const motion::AxisState<T> s = path.at(t);
    return Jet<T>{pitch0_rad + pitch_change_rad * s.p, pitch_change_rad * s.v,
                  pitch_change_rad * s.a};
  }

  Sample<T> sample_with(const Model<T>& m, T t) const {
    const detail::PoseJets<T> j =
        detail::pose_jets(m, point_m, heading(t), pitch(t), roll_rad, sign_c1);
    Sample<T> s{};
    s.status = j.status;
    s.limit = j.limit;
    for (usize i = 0; i < 6; ++i) {
      s.q[i] = j.q[i].v;
      s.qd[i] = j.q[i].d;
      s.qdd[i] = j.q[i].dd;
    }
    return s;
  }
};

// The trajectory with its model, as check() samples it.
template <typename T>
struct RotateSampler {
  const Model<T>& m;
  const RotateTrajectory<T>& tr;
  T duration() const { return tr.duration(); }
  Sample<T> sample(T t) const { return tr.sample_with(m, t); }
};

// The property: the tool tip stays on the point.
template <typename T>
struct TipStays {
  const Model<T>& m;
  Vec3<T> point_m;
  T tolerance_m;

  bool operator()(T, const Sample<T>& s, MotionCheck<T>& r) {
    const Endpoint<T> e = forward(m, s.q);
    const T d = e.status == Status::Ok ? norm(e.p_m - point_m) : static_cast<T>(1e30f);
    if (d <= tolerance_m) return false;
    r.status = Status::Infeasible;
    r.quantity = Quantity::TipDrift;
    r.input = 0;
    r.value = d;
    r.min = 0;
    r.max = tolerance_m;
    return true;
  }
};

template <typename T>
struct RotateRequest {
  Inputs<T> start;                       // the arm's configuration; its tool tip stays put
  T heading_sweep_rad;                   // signed change of the heading
  T pitch_change_rad;                    // signed change of the pitch (0: the heading alone)
  motion::AxisLimits<T> heading_limits;  // the heading's speed, acceleration, jerk (rad/s...)
  motion::AxisLimits<T> pitch_limits;    // the pitch's
};

template <typename T>
struct RotatePlan {
  Status status;         // Ok; JointLimit / OutOfReach: the range leaves the family (or the
                         // start is outside the limits); InvalidArgument; Infeasible: the
                         // final check failed (see `check`)
  MotionCheck<T> check;  // of the returned trajectory; when refused, the violation (for a range
                         // that leaves the family: the first configuration beyond it, time 0)
  RotateTrajectory<T> trajectory;  // valid when Ok
  T leave_heading_rad;  // refused for the range: the heading (and pitch) at which it leaves
  T leave_pitch_rad;
  T leave_fraction;   // how much of the sweep lies inside, 0..1
  T speed_scale;      // k in (0, 1]: the heading and pitch limits were scaled by k, k^2, k^3
  u8 limiting_input;  // 1..6: the input whose rate limit set k < 1; 0 when k = 1
};

namespace detail {

// The configuration at path fraction lambda, with its limits checked.
template <typename T>
inline Sample<T> rotate_at(const Model<T>& m, const RotateTrajectory<T>& tr, T lambda,
                           LimitViolation<T>& why) {
  const Jet<T> psi = constant(tr.heading0_rad + tr.heading_sweep_rad * lambda);
  const Jet<T> pitch = constant(tr.pitch0_rad + tr.pitch_change_rad * lambda);
  const PoseJets<T> j = pose_jets(m, tr.point_m, psi, pitch, tr.roll_rad, tr.sign_c1);
  Sample<T> s{};
  s.status = j.status;
  why = j.limit;
  if (j.status != Status::Ok) return s;
  for (usize i = 0; i < 6; ++i) s.q[i] = j.q[i].v;
  Inputs<T> q = s.q;
  why = enforce_limits(m, q);
  if (why.violated)
    s.status = why.constraint == Constraint::Reach ? Status::OutOfReach : Status::JointLimit;
  return s;
}

// The rest-to-rest profile of the path parameter under the heading's and pitch's limits, each
// scaled by k (speeds), k^2 (accelerations), k^3 (jerks).
template <typename T>
inline void rotate_profile(const RotateRequest<T>& rq, T k, motion::AxisProfile<T>& out) {
  const T big = static_cast<T>(1e30f);
  motion::AxisLimits<T> l{big, big, big};
  const T dh = math::fabs(rq.heading_sweep_rad), dp = math::fabs(rq.pitch_change_rad);
  const motion::AxisLimits<T>* lims[2] = {&rq.heading_limits, &rq.pitch_limits};
  const T ds[2] = {dh, dp};
  for (usize a = 0; a < 2; ++a) {
    if (!(ds[a] > 0)) continue;
    l.v_max = math::min(l.v_max, k * lims[a]->v_max / ds[a]);
    l.a_max = math::min(l.a_max, k * k * lims[a]->a_max / ds[a]);
    l.j_max = math::min(l.j_max, k * k * k * lims[a]->j_max / ds[a]);
  }
  motion::rest_to_rest(static_cast<T>(0), dh > 0 || dp > 0 ? static_cast<T>(1) : static_cast<T>(0),
                       l, out);
}

template <typename T>
inline bool positive_limits(const motion::AxisLimits<T>& l) {
  return math::isfinite(l.v_max) && math::isfinite(l.a_max) && math::isfinite(l.j_max) &&
         l.v_max > 0 && l.a_max > 0 && l.j_max > 0;
}

}  // namespace detail

// Plans the sweep. The start must be inside every limit; the whole range must lie inside the
// family (else the heading at which it leaves and why); the trajectory is checked at `step_s`
// with the tool tip held to `tip_tolerance_m` before it is returned.
template <typename T>
inline RotatePlan<T> plan_rotate_about(const Model<T>& m, const RotateRequest<T>& rq,
                                       const InputLimits<T>& lim, T step_s,
                                       T tip_tolerance_m = drift_tolerance<T>()) {
  RotatePlan<T> r{};
  r.speed_scale = 1;
  r.leave_fraction = 1;
  if (!all_finite(rq.start) || !math::isfinite(rq.heading_sweep_rad) ||
      !math::isfinite(rq.pitch_change_rad) || !detail::positive_limits(rq.heading_limits) ||
      !detail::positive_limits(rq.pitch_limits) || !valid_limits(lim) || !(step_s > 0)) {
    r.status = Status::InvalidArgument;
    r.check.status = r.status;
    return r;
  }
  RotateTrajectory<T>& tr = r.trajectory;
  const Endpoint<T> e = forward(m, rq.start);
  tr.point_m = e.p_m;
  tr.heading0_rad = rq.start[2] + rq.start[3];
  tr.heading_sweep_rad = rq.heading_sweep_rad;
  tr.pitch0_rad = rq.start[4];
  tr.pitch_change_rad = rq.pitch_change_rad;
  tr.roll_rad = rq.start[5];
  tr.sign_c1 = math::cos(rq.start[2]) >= 0 ? static_cast<T>(1) : static_cast<T>(-1);

  // The range: scanned, then the first step that fails bisected to the scalar's resolution.
  LimitViolation<T> why = no_violation<T>();
  Inputs<T> q0 = rq.start;
  const LimitViolation<T> v0 = e.status == Status::Ok ? enforce_limits(m, q0) : why;
  Sample<T> s = detail::rotate_at(m, tr, static_cast<T>(0), why);
  if (e.status != Status::Ok || v0.violated || s.status != Status::Ok) {
    if (v0.violated) why = v0;
    r.status = e.status != Status::Ok                ? e.status
               : why.constraint == Constraint::Reach ? Status::OutOfReach
                                                     : Status::JointLimit;
    r.leave_fraction = 0;
    r.leave_heading_rad = tr.heading0_rad;
    r.leave_pitch_rad = tr.pitch0_rad;
  } else {
    T good = 0;
    for (u32 k = 1; k <= kRotateScanSteps && r.status == Status::Ok; ++k) {
      const T lam = static_cast<T>(k) / static_cast<T>(kRotateScanSteps);
      s = detail::rotate_at(m, tr, lam, why);
      if (s.status == Status::Ok) {
        good = lam;
        continue;
      }
      T bad = lam;
      LimitViolation<T> why_bad = why;
      Status st_bad = s.status;
      for (int it = 0; it < 60; ++it) {
        const T mid = (good + bad) / static_cast<T>(2);
        if (!(mid > good && mid < bad)) break;
        LimitViolation<T> w;
        const Sample<T> sm = detail::rotate_at(m, tr, mid, w);
        if (sm.status == Status::Ok) {
          good = mid;
        } else {
          bad = mid;
          why_bad = w;
          st_bad = sm.status;
        }
      }
      r.status = st_bad;
      why = why_bad;
      r.leave_fraction = good;
      r.leave_heading_rad = tr.heading0_rad + tr.heading_sweep_rad * bad;
      r.leave_pitch_rad = tr.pitch0_rad + tr.pitch_change_rad * bad;
    }
  }
  if (r.status != Status::Ok) {
    r.check.status = r.status;
    r.check.quantity = Quantity::Position;
    r.check.constraint = why.constraint;
    r.check.input = why.input;
    r.check.value = why.value;
    r.check.min = why.min;
    r.check.max = why.max;
    return r;
  }

  // Timing: at the given limits first, then slowed by the largest rate ratio found on a dense
  // sampling of that trajectory, then checked; a peak between samples slows it once more.
  const RotateSampler<T> sampler{m, tr};
  TipStays<T> tip{m, tr.point_m, tip_tolerance_m};
  detail::rotate_profile(rq, static_cast<T>(1), tr.path);
  T k = 1;
  const u32 dense = 2048;
  T worst = 0;
  for (u32 i = 0; i <= dense; ++i) {
    const Sample<T> si = sampler.sample(tr.duration() * static_cast<T>(i) / static_cast<T>(dense));
    for (usize j = 0; j < 6; ++j) {
      const T rv = math::fabs(si.qd[j]) / lim.speed[j];
      const T ra = math::sqrt(math::fabs(si.qdd[j]) / lim.accel[j]);
      const T rj = math::max(rv, ra);
      if (rj > worst) {
        worst = rj;
        if (rj > 1) r.limiting_input = static_cast<u8>(j + 1);
      }
    }
  }
  const T margin = static_cast<T>(0.999);
  if (worst > 1) k = margin / worst;
  for (int attempt = 0; attempt < 4; ++attempt) {
    detail::rotate_profile(rq, k, tr.path);
    r.check = check(m, sampler, lim, step_s, tip);
    r.speed_scale = k;
    const bool rate =
        r.check.quantity == Quantity::Velocity || r.check.quantity == Quantity::Acceleration;
    if (r.check.status == Status::Ok || !rate) break;
    // Over by the ratio found: scale down by it (the acceleration by its square root).
    const T ratio = math::fabs(r.check.value) / r.check.max;
    const T f = r.check.quantity == Quantity::Velocity ? ratio : math::sqrt(ratio);
    k *= margin / f;
    r.limiting_input = r.check.input;
  }
  if (!(k < 1)) r.limiting_input = 0;
  r.status = r.check.status;
  return r;
}

}  // namespace lingxtend
}  // namespace tendril
