// Ducking under an obstacle (the paper's Fig. 14): from a start configuration on one side of a
// horizontal bar to a goal on the other, the arm splits its linkage low enough before the bar,
// passes under it along the rail, and rises again after it.
//
// The obstacle is a bar across the rail (it spans every y, which errs on the safe side): its
// underside is `underside_m` above frame {A} and it covers [x_start, x_end] along the rail. The
// zone is that extent widened by the clearance on both sides; whatever part of the arm is
// within the zone must be at or below the ceiling, underside - clearance. The clearance stands
// for the thickness of the parts (the model's links are lines) and the margin the user wants.
//
// The arm seen from the side, as lines: the carriages [s1, s1 + e3] and [s2, s2 + e3] at the
// pivot height h, the links from the pivots to the gears, the platform between the gears
// (mechanism_outline() of lingxtend_ik_choose.hpp, which the chooser uses for clearance), the
// post from slider 1's gear up to C, the serial part's links d2 and d3 in the horizontal plane
// through C (C, elbow, wrist), and the tool from the wrist to the tip. highest_within() is the
// highest point of those lines over an interval of x; outline() the whole arm's top and extent.
// With the tool level or pitched down the arm's top is C, whose lowest height is at the linkage
// margin: h + e1 + d1 sin(margin), 206.2 mm for the paper's arm. A bar whose ceiling is below it
// cannot be passed: every part of the arm, C too, goes under it on the way to the other side.
//
// Why only the part within the zone counts, not the whole arm's top: a split low enough to pass
// under a bar is long (C at 330 mm needs the carriages to span 878 mm), and on a 1212 mm rail an
// arm that long cannot be clear of the zone on both sides. Only what is over the rail under the
// bar can touch it.
//
// The plan, three synchronised joint moves (lingxtend_trajectory.hpp), each from rest to rest:
//   1. lower: at the start, the slider farther from the bar moves away from the other until C
//      is at the ceiling (C moves down and away from the bar), or stays where it is if already
//      below; a tool pitched up is levelled;
//   2. pass: along the rail to the goal's ducked configuration (the goal's joint angles, the
//      same split rule), every input moving together;
//   3. rise: to the goal.
// During the pass the top stays at or below the ceiling (the split and the pitch move
// monotonically between two configurations that are both below it). Lowering and rising happen
// where the arm stands, so the start and the goal must be clear of the bar's zone while the arm
// is above the ceiling: the check reports the first time it is not, with the arm's extent.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik_choose.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/motion/otg.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

template <typename T>
struct Bar {
  T underside_m;  // height of the bar's underside above {A}
  T x_start_m;    // its extent along the rail
  T x_end_m;
};

template <typename T>
struct ArmOutline {
  T top_m;    // the arm's highest point
  T x_min_m;  // its extent along the rail
  T x_max_m;
};

// The arm's top and extent along the rail, from its lines (see above).
template <typename T>
inline ArmOutline<T> outline(const Model<T>& m, const Inputs<T>& q) {
  const Linkage<T> l = linkage(m, q[0], q[1]);
  const detail::SerialPoints<T> s = detail::serial_points(m, l.apex_m, q);
  ArmOutline<T> o{};
  o.top_m = math::max(l.apex_m[2], s.tip_m[2]);
  o.x_min_m = math::min(math::min(q[0], l.apex_m[0]), math::min(s.elbow_m[0], s.wrist_m[0]));
  o.x_min_m = math::min(o.x_min_m, s.tip_m[0]);
  o.x_max_m = math::max(math::max(q[1] + m.slider_length_m, l.apex_m[0]),
                        math::max(s.elbow_m[0], s.wrist_m[0]));
  o.x_max_m = math::max(o.x_max_m, s.tip_m[0]);
  return o;
}

// The highest point of the arm's lines over x in [lo, hi] (lo <= hi). `any` is false when no
// part of the arm is there.
template <typename T>
struct HeightWithin {
  bool any;
  T top_m;
};

namespace detail {

// The highest point of the segment (x0, z0)-(x1, z1) over x in [lo, hi].
template <typename T>
inline void segment_within(T x0, T z0, T x1, T z1, T lo, T hi, HeightWithin<T>& h) {
  if (x1 < x0) {
    const T tx = x0, tz = z0;
    x0 = x1;
    z0 = z1;
    x1 = tx;
    z1 = tz;
  }
  if (x1 < lo || x0 > hi) return;
  T top;
  if (!(x1 > x0)) {
    top = math::max(z0, z1);
  } else {
    // Linear in x: the highest point is at an end of the clipped segment.
    const T a = math::max(x0, lo), b = math::min(x1, hi);
    const T za = z0 + (z1 - z0) * (a - x0) / (x1 - x0), zb = z0 + (z1 - z0) * (b - x0) / (x1 - x0);
    top = math::max(za, zb);
  }
  h.top_m = h.any ? math::max(h.top_m, top) : top;
  h.any = true;
}

}  // namespace detail

template <typename T>
inline HeightWithin<T> highest_within(const Model<T>& m, const Inputs<T>& q, T lo, T hi) {
  HeightWithin<T> h{false, 0};
  const Linkage<T> l = linkage(m, q[0], q[1]);
  const detail::SerialPoints<T> s = detail::serial_points(m, l.apex_m, q);
  // The mechanism: its side-view outline is piecewise linear between these breakpoints (and
  // steps at the carriages' ends), so its highest point over [lo, hi] is at one of them or at
  // an end of the interval.
  const T half = m.slider_length_m / static_cast<T>(2);
  const T g1 = q[0] + half + l.spread_m;
  const T xs[10] = {lo,
                    hi,
                    q[0],
                    q[0] + m.slider_length_m,
                    q[0] + half,
                    g1,
                    g1 + m.gear_distance_m,
                    q[1] + half,
                    q[1],
                    q[1] + m.slider_length_m};
  for (usize i = 0; i < 10; ++i) {
    if (xs[i] < lo || xs[i] > hi) continue;
    const T mech = mechanism_outline(m, l, q[0], q[1], xs[i]);
    const bool on_arm = (xs[i] >= q[0] && xs[i] <= q[1] + m.slider_length_m);
    if (!on_arm) continue;
    h.top_m = h.any ? math::max(h.top_m, mech) : mech;
    h.any = true;
  }
  // C's post, the serial links at C's height and the tool.
  const T zc = l.apex_m[2];
  detail::segment_within(g1, m.pivot_height_m + l.rise_m, g1, zc, lo, hi, h);
  detail::segment_within(l.apex_m[0], zc, s.elbow_m[0], zc, lo, hi, h);
  detail::segment_within(s.elbow_m[0], zc, s.wrist_m[0], zc, lo, hi, h);
  detail::segment_within(s.wrist_m[0], zc, s.tip_m[0], s.tip_m[2], lo, hi, h);
  return h;
}

// The lowest the arm's top can be: C at the linkage margin, the tool level or pitched down.
template <typename T>
inline T lowest_top(const Model<T>& m) {
  return apex_height_range(m).min;
}

template <typename T>
struct DuckRequest {
  Inputs<T> start;
  Inputs<T> goal;
  Bar<T> bar;
  T clearance_m;  // >= 0
};

enum class DuckPhase : u8 {
  Lower = 0,
  Pass = 1,
  Rise = 2,
};

constexpr const char* duck_phase_name(DuckPhase p) {
  return p == DuckPhase::Lower ? "lower" : p == DuckPhase::Pass ? "pass" : "rise";
}

template <typename T>
struct DuckTrajectory {
  motion::Trajectory<T, 6> phase[3];  // lower, pass, rise: each from its own start at 0 s
  T start_s[3];                       // when each phase starts
  T duration_s;

  T duration() const { return duration_s; }

  DuckPhase phase_at(T t) const {
    return t >= start_s[2] && phase[2].duration > 0   ? DuckPhase::Rise
           : t >= start_s[1] && phase[1].duration > 0 ? DuckPhase::Pass
                                                      : DuckPhase::Lower;
  }

  Sample<T> sample(T t) const {
    const usize p = static_cast<usize>(phase_at(t));
    return joint_move_sample(phase[p], t - start_s[p]);
  }
};

// The property: what is within the zone is under the ceiling. Remembers the sample it refuses.
template <typename T>
struct UnderTheBar {
  const Model<T>& m;
  T ceiling_m;
  T zone_lo_m;
  T zone_hi_m;
  ArmOutline<T> refused;

  bool operator()(T, const Sample<T>& s, MotionCheck<T>& r) {
    const HeightWithin<T> h = highest_within(m, s.q, zone_lo_m, zone_hi_m);
    if (!h.any || h.top_m <= ceiling_m + limit_tolerance<T>()) return false;
    refused = outline(m, s.q);
    r.status = Status::Infeasible;
    r.quantity = Quantity::Clearance;
    r.input = 0;
    r.value = h.top_m;
    r.min = 0;
    r.max = ceiling_m;
    return true;
  }
};

template <typename T>
struct DuckPlan {
  Status status;  // Ok; InvalidArgument; JointLimit / OutOfReach (start or goal outside
                  // the limits: check.input, .constraint); Infeasible (the bar is too
                  // low: quantity Clearance, constraint LinkageMargin, value = lowest_top,
                  // max = ceiling; or the check failed: see `check` and `phase`)
  MotionCheck<T> check;
  DuckTrajectory<T> trajectory;   // valid when Ok
  Inputs<T> ducked_start;         // the configuration after lowering
  Inputs<T> ducked_goal;          // before rising
  T ceiling_m;                    // underside - clearance
  T lowest_top_m;                 // the lowest the arm's top can be
  T duck_apex_m;                  // C's height while passing (the higher of the two ends)
  DuckPhase phase;                // refused by the check: the phase of the offending sample
  ArmOutline<T> refused_outline;  // refused for clearance: the arm's top and extent there
};

namespace detail {

// q lowered so that C is at most at `apex_max_m`, with a raised tool levelled. The split moves
// the slider farther from the bar and keeps the nearer one in place (`ahead`: the bar is ahead,
// along +x), so that lowering never brings the arm closer to the bar: C moves away from it by
// the change of w; a rail end moves the other slider as well.
template <typename T>
inline Inputs<T> ducked(const Model<T>& m, const Inputs<T>& q, T apex_max_m, bool ahead) {
  const Linkage<T> l = linkage(m, q[0], q[1]);
  Inputs<T> d = q;
  d[4] = math::min(q[4], static_cast<T>(0));
  if (l.apex_m[2] <= apex_max_m) return d;
  const T rise = apex_max_m - m.pivot_height_m - m.apex_height_m;
  const T spread = math::sqrt(math::max(m.link_m * m.link_m - rise * rise, static_cast<T>(0)));
  const T span = math::min(m.gear_distance_m + static_cast<T>(2) * spread, max_span(m));
  T s1 = ahead ? q[1] - span : q[0];
  s1 = math::clamp(s1, static_cast<T>(0), m.rail_length_m - m.slider_length_m - span);
  d[0] = s1;
  d[1] = s1 + span;
  return d;
}

template <typename T>
inline void refuse_limits(DuckPlan<T>& r, const LimitViolation<T>& v) {
  r.status = v.constraint == Constraint::Reach ? Status::OutOfReach : Status::JointLimit;
  r.check.status = r.status;
  r.check.quantity = Quantity::Position;
  r.check.constraint = v.constraint;
  r.check.input = v.input;
  r.check.value = v.value;
  r.check.min = v.min;
  r.check.max = v.max;
}

}  // namespace detail

// Plans the pass under the bar. Refuses, before timing anything, a start or goal outside the
// limits (`phase` Lower for the start, Rise for the goal) and a bar too low for the arm; the
// trajectory is then checked at `step_s` against every limit and the bar, and refused at its
// first offending sample.
template <typename T>
inline DuckPlan<T> plan_duck(const Model<T>& m, const DuckRequest<T>& rq, const InputLimits<T>& lim,
                             T step_s) {
  DuckPlan<T> r{};
  r.lowest_top_m = lowest_top(m);
  const Bar<T>& b = rq.bar;
  if (!all_finite(rq.start) || !all_finite(rq.goal) || !math::isfinite(b.underside_m) ||
      !math::isfinite(b.x_start_m) || !math::isfinite(b.x_end_m) ||
      !math::isfinite(rq.clearance_m) || !(rq.clearance_m >= 0) || !(b.x_start_m <= b.x_end_m) ||
      !valid_limits(lim) || !(step_s > 0)) {
    r.status = Status::InvalidArgument;
    r.check.status = r.status;
    return r;
  }
  r.ceiling_m = b.underside_m - rq.clearance_m;
  Inputs<T> start = rq.start, goal = rq.goal;
  const LimitViolation<T> vs = enforce_limits(m, start);
  if (vs.violated) {
    detail::refuse_limits(r, vs);
    return r;
  }
  const LimitViolation<T> vg = enforce_limits(m, goal);
  if (vg.violated) {
    detail::refuse_limits(r, vg);
    r.check.time_s = 0;
    r.phase = DuckPhase::Rise;
    return r;
  }
  if (r.ceiling_m < r.lowest_top_m) {
    r.status = Status::Infeasible;
    r.check.status = r.status;
    r.check.quantity = Quantity::Clearance;
    r.check.constraint = Constraint::LinkageMargin;
    r.check.value = r.lowest_top_m;
    r.check.min = 0;
    r.check.max = r.ceiling_m;
    return r;
  }

  const T middle = (b.x_start_m + b.x_end_m) / static_cast<T>(2);
  r.ducked_start =
      detail::ducked(m, start, r.ceiling_m, linkage(m, start[0], start[1]).apex_m[0] < middle);
  r.ducked_goal =
      detail::ducked(m, goal, r.ceiling_m, linkage(m, goal[0], goal[1]).apex_m[0] < middle);
  r.duck_apex_m = math::max(linkage(m, r.ducked_start[0], r.ducked_start[1]).apex_m[2],
                            linkage(m, r.ducked_goal[0], r.ducked_goal[1]).apex_m[2]);
  DuckTrajectory<T>& tr = r.trajectory;
  const Inputs<T>* ends[4] = {&start, &r.ducked_start, &r.ducked_goal, &goal};
  T t0 = 0;
  for (usize p = 0; p < 3; ++p) {
    const motion::CalculationError ce = joint_move(*ends[p], *ends[p + 1], lim, tr.phase[p]);
    if (ce.status != Status::Ok) {
      r.status = ce.status;
      r.check.status = ce.status;
      r.check.input = static_cast<u8>(ce.axis + 1);
      r.phase = static_cast<DuckPhase>(p);
      return r;
    }
    tr.start_s[p] = t0;
    t0 += tr.phase[p].duration;
  }
  tr.duration_s = t0;

  UnderTheBar<T> bar{m, r.ceiling_m, b.x_start_m - rq.clearance_m, b.x_end_m + rq.clearance_m, {}};
  r.check = check(m, tr, lim, step_s, bar);
  r.status = r.check.status;
  if (r.status != Status::Ok) {
    r.phase = tr.phase_at(r.check.time_s);
    r.refused_outline = bar.refused;
  }
  return r;
}

}  // namespace lingxtend
}  // namespace tendril
