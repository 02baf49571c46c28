// Picking one member of a LingXtend IK family by a stated policy, and the one-call inverse().
//
// A family (lingxtend_ik.hpp) is a set of intervals of slider 1's position s1 on two elbow
// branches; every member has the same split, so the same heights. The policies:
//   Nearest            closest to the current configuration: the least weighted distance
//                      sqrt(ds1^2 + ds2^2 + (r1 dtheta1)^2 + (r2 dtheta2)^2 + (r3 dtheta3)^2),
//                      each angle weighted by the longest lever it swings (r1 = d2 + d3 + d4,
//                      r2 = d3 + d4, r3 = d4; the roll moves no point of the tool axis);
//   LeastSliderTravel  the least max(|ds1|, |ds2|): the sliders are the long, slow axes;
//   MostClearance      the most clearance() of the tool tip above the rail and the parallel
//                      mechanism under it (the heights are fixed; what s1 changes is which part
//                      of the mechanism stands under the tip);
//   Preferred          s1 nearest a value the caller gives (e.g. to keep room along the rail).
// Ties (both branches at the same s1) go to the branch of the current configuration.
// LeastSliderTravel, MostClearance and Preferred are piecewise linear in s1 and solved exactly
// (interval ends and breakpoints). Nearest has no closed form: each interval is sampled at
// kChooseSamples points and the best sample refined by golden-section search down to the
// scalar's resolution; an optimum narrower than the sample spacing can be missed.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

enum class Policy : u8 {
  Nearest = 0,
  LeastSliderTravel = 1,
  MostClearance = 2,
  Preferred = 3,
};

constexpr const char* policy_name(Policy p) {
  return p == Policy::Nearest             ? "nearest"
         : p == Policy::LeastSliderTravel ? "least_slider_travel"
         : p == Policy::MostClearance     ? "most_clearance"
         : p == Policy::Preferred         ? "preferred"
                                          : "unknown";
}

template <typename T>
struct ChooseOptions {
  Policy policy;
  Inputs<T> current;  // where the arm is: Nearest, LeastSliderTravel, and every tie-break
  T preferred_s1_m;   // Preferred only
};

template <typename T>
struct Choice {
  Status status;            // the family's status; Ok with q set
  LimitViolation<T> limit;  // the family's diagnostic when it is empty
  Inputs<T> q;
  Elbow elbow;
  usize interval;  // index into the family's intervals
  T cost;          // the policy's measure (m; for MostClearance, minus the clearance)
};

constexpr usize kChooseSamples = 32;

// Height of the side-view outline of the rail and the parallel mechanism at x along the rail
// (m): the carriages (up to the pivot height h), the links (straight from pivot to gear) and
// the platform between the gears; the rail's top surface (z = 0) elsewhere.
template <typename T>
inline T mechanism_outline(const Model<T>& m, const Linkage<T>& l, T s1_m, T s2_m, T x_m) {
  const T half = m.slider_length_m / static_cast<T>(2);
  const T p1 = s1_m + half, g1 = p1 + l.spread_m, g2 = g1 + m.gear_distance_m;
  const T p2 = s2_m + half;
  T below = 0;
  if ((x_m >= s1_m && x_m <= s1_m + m.slider_length_m) ||
      (x_m >= s2_m && x_m <= s2_m + m.slider_length_m))
    below = m.pivot_height_m;
  if (x_m >= g1 && x_m <= g2) {
    below = m.pivot_height_m + l.rise_m;
  } else if (x_m > p1 && x_m < g1 && l.spread_m > 0) {
    below = math::max(below, m.pivot_height_m + l.rise_m * (x_m - p1) / l.spread_m);
  } else if (x_m > g2 && x_m < p2 && l.spread_m > 0) {
    below = math::max(below, m.pivot_height_m + l.rise_m * (p2 - x_m) / l.spread_m);
  }
  return below;
}

// Clearance of a configuration (m): the tool tip's height above the rail or the part of the
// parallel mechanism directly under it, seen from the side (y ignored, which errs on the safe
// side). The tip is the serial part's lowest point whenever the tool pitches down; links d2
// and d3 stay e1 above the platform at least. Negative when the tip is below the outline.
template <typename T>
inline T clearance(const Model<T>& m, const Inputs<T>& q) {
  const Endpoint<T> e = forward(m, q);
  if (e.status != Status::Ok) return static_cast<T>(-1e30f);
  return e.p_m[2] - mechanism_outline(m, linkage(m, q[0], q[1]), q[0], q[1], e.p_m[0]);
}

namespace detail {

template <typename T>
inline Elbow elbow_of(const Inputs<T>& q) {
  return q[3] >= 0 ? Elbow::Positive : Elbow::Negative;
}

// The policy's cost of the member at s1 on a branch.
template <typename T>
struct PolicyCost {
  const Model<T>& m;
  const IkFamily<T>& f;
  const ChooseOptions<T>& opt;

  T operator()(T s1, Elbow elbow) const {
    const Inputs<T>& c = opt.current;
    switch (opt.policy) {
      case Policy::LeastSliderTravel:
        return math::max(math::fabs(s1 - c[0]), math::fabs(s1 + f.span_m - c[1]));
      case Policy::Preferred:
        return math::fabs(s1 - opt.preferred_s1_m);
      case Policy::MostClearance: {
        // The tip is fixed; the mechanism moves with s1 under it.
        const Linkage<T> l = linkage(m, s1, s1 + f.span_m);
        return mechanism_outline(m, l, s1, s1 + f.span_m, f.target.p_m[0]) - f.target.p_m[2];
      }
      case Policy::Nearest:
      default: {
        const Inputs<T> q = member_inputs(m, f, s1, elbow);
        const T r1 = m.d2_m + m.d3_m + m.d4_m, r2 = m.d3_m + m.d4_m, r3 = m.d4_m;
        return math::sqrt(math::square(q[0] - c[0]) + math::square(q[1] - c[1]) +
                          math::square(r1 * (q[2] - c[2])) + math::square(r2 * (q[3] - c[3])) +
                          math::square(r3 * (q[4] - c[4])));
      }
    }
  }
};

template <typename T>
struct Best {
  T s1;
  T cost;
};

// The least cost on [lo, hi]: closed form for the piecewise-linear policies (slider travel and
// preference are convex, clearance has its breakpoints), sampling and golden-section search
// for Nearest.
template <typename T>
inline Best<T> minimise(const PolicyCost<T>& cost, Elbow elbow, T lo, T hi) {
  const ChooseOptions<T>& opt = cost.opt;
  if (opt.policy == Policy::Preferred || opt.policy == Policy::LeastSliderTravel) {
    // Preferred: |s1 - p|. Slider travel: max(|s1 - c1|, |s1 + span - c2|), least where both
    // sliders move by the same amount in opposite senses of the split change.
    const T aim = opt.policy == Policy::Preferred
                      ? opt.preferred_s1_m
                      : (opt.current[0] + opt.current[1] - cost.f.span_m) / static_cast<T>(2);
    const T s1 = math::clamp(aim, lo, hi);
    return Best<T>{s1, cost(s1, elbow)};
  }
  if (!(hi > lo)) return Best<T>{lo, cost(lo, elbow)};
  if (opt.policy == Policy::MostClearance) {
    // The outline is piecewise linear in x, and the tip's offset from slider 1's carriage is
    // u = x - s1: the best s1 is an interval end or a breakpoint of the outline (either side
    // of the carriages' edges, where it steps).
    const Model<T>& m = cost.m;
    const T half = m.slider_length_m / static_cast<T>(2), span = cost.f.span_m;
    const T u[8] = {0,
                    m.slider_length_m,
                    half,
                    half + cost.f.spread_m,
                    half + cost.f.spread_m + m.gear_distance_m,
                    span + half,
                    span,
                    span + m.slider_length_m};
    const T step = static_cast<T>(1e-6);
    Best<T> best{lo, cost(lo, elbow)};
    const T c_hi = cost(hi, elbow);
    if (c_hi < best.cost) best = Best<T>{hi, c_hi};
    for (usize k = 0; k < 8; ++k) {
      const T at = cost.f.target.p_m[0] - u[k];
      for (int side = -1; side <= 1; ++side) {
        const T s1 = math::clamp(at + static_cast<T>(side) * step, lo, hi);
        const T c = cost(s1, elbow);
        if (c < best.cost) best = Best<T>{s1, c};
      }
    }
    return best;
  }
  const usize n = kChooseSamples;
  const T step = (hi - lo) / static_cast<T>(n - 1);
  usize best_i = 0;
  T best_c = cost(lo, elbow);
  for (usize i = 1; i < n; ++i) {
    const T s = i + 1 == n ? hi : lo + step * static_cast<T>(i);
    const T c = cost(s, elbow);
    if (c < best_c) {
      best_c = c;
      best_i = i;
    }
  }
  T a = best_i == 0 ? lo : lo + step * static_cast<T>(best_i - 1);
  T b = best_i + 1 >= n ? hi : lo + step * static_cast<T>(best_i + 1);
  const T g = static_cast<T>(0.6180339887498949);
  T x1 = b - g * (b - a), x2 = a + g * (b - a);
  T f1 = cost(x1, elbow), f2 = cost(x2, elbow);
  // Down to the scalar's resolution: near theta2 = 0 theta1 turns fast with s1, so the last
  // digits of s1 matter for how close the configuration comes to the current one.
  const T resolution = static_cast<T>(4) * math::epsilon<T>() * (math::fabs(a) + math::fabs(b));
  for (int it = 0; it < 80 && b - a > resolution; ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = cost(x1, elbow);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = cost(x2, elbow);
    }
  }
  Best<T> r{best_i + 1 == n ? hi : lo + step * static_cast<T>(best_i), best_c};
  const T xm = f1 < f2 ? x1 : x2, fm = f1 < f2 ? f1 : f2;
  if (fm < r.cost) r = Best<T>{xm, fm};
  return r;
}

}  // namespace detail

// The member of a family the policy prefers. Returns the family's status (and diagnostic)
// when it is empty; otherwise Ok with q inside every limit.
template <typename T>
inline Choice<T> choose(const Model<T>& m, const IkFamily<T>& f, const ChooseOptions<T>& opt) {
  Choice<T> c{};
  c.status = f.status;
  c.limit = f.limit;
  if (f.status != Status::Ok || f.count == 0) return c;
  if (!all_finite(opt.current) ||
      (opt.policy == Policy::Preferred && !math::isfinite(opt.preferred_s1_m))) {
    c.status = Status::InvalidArgument;
    return c;
  }
  const detail::PolicyCost<T> cost{m, f, opt};
  const Elbow current = detail::elbow_of(opt.current);
  const T tie = static_cast<T>(64) * math::epsilon<T>() * (m.rail_length_m + m.d2_m);
  bool have = false;
  T best_cost = 0, best_s1 = 0;
  usize best_i = 0;
  for (usize i = 0; i < f.count; ++i) {
    const SliderInterval<T>& iv = f.interval[i];
    const detail::Best<T> b = detail::minimise(cost, iv.elbow, iv.s1_min_m, iv.s1_max_m);
    const bool better =
        !have || b.cost < best_cost - tie ||
        (b.cost <= best_cost + tie && iv.elbow == current && f.interval[best_i].elbow != current);
    if (better) {
      have = true;
      best_cost = b.cost;
      best_s1 = b.s1;
      best_i = i;
    }
  }
  const Member<T> mem = member(m, f, best_s1, f.interval[best_i].elbow);
  c.status = mem.status;
  c.limit = mem.limit;
  c.q = mem.q;
  c.elbow = f.interval[best_i].elbow;
  c.interval = best_i;
  c.cost = best_cost;
  return c;
}

// Inverse kinematics in one call: the family of the target, then the policy's member.
template <typename T>
inline Choice<T> inverse(const Model<T>& m, const Target<T>& t, const ChooseOptions<T>& opt) {
  return choose(m, solve(m, t), opt);
}

}  // namespace lingxtend
}  // namespace tendril
