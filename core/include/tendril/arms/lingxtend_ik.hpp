// Closed-form inverse kinematics of the LingXtend hybrid arm: the whole solution family.
//
// What the six inputs control. The platform only translates, so the tool's orientation is set
// by the serial joints alone: heading psi = theta1 + theta2 (about the vertical), pitch theta3,
// roll theta4. A target gives the tool tip P, the pitch and the roll, as the paper's solver
// takes them (theta3 is an input of its eqs. 13 and 15); the heading is left free. Five
// constraints on six inputs leave one degree of redundancy, along the rail:
//   - the pitch fixes C's height, Z_C = z - d4 sin(theta3), and with it the split: every member
//     of a family has the same pivot distance s2 - s1;
//   - the serial part reaches the horizontal offset (x', y') = P - C with two planar links, d2
//     and d3 + d4 cos(theta3) (eqs. 12-14), on either elbow branch (theta2 >= 0 or < 0);
//   - sliding both carriages by the same amount moves C along the rail and changes x' only: the
//     family is a set of intervals of slider 1's position s1, on each branch, and the heading
//     turns as s1 moves (the paper's "rotating around a point").
// Each interval's ends come from a limit: the serial part's reach (circles), the joint ranges
// of theta2 (circles) and theta1 (the intersections of the line y = y' with circles about the
// limit positions of the elbow), and the rail. They are found as roots, not by sampling; between
// consecutive roots a single test decides membership. A target with a heading too (a full
// pose) has at most two members: members_at_heading().
//
// Fixed capacity, no heap: a family has at most kMaxIntervals intervals (four per branch: the
// reach band gives at most two pieces, each of the two theta1 limits cuts it at most twice).
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

// A task for the arm: where the tool tip goes and how the tool axis is pitched and rolled.
template <typename T>
struct Target {
  Vec3<T> p_m;  // tool tip in {A}
  T pitch_rad;  // theta3: the tool axis above the horizontal
  T roll_rad;   // theta4: about the tool axis
};

// Elbow branch of the planar two-link solution (eq. 12's two cases, the paper's right- and
// left-handed systems of Fig. 8).
enum class Elbow : u8 {
  Positive = 0,  // theta2 >= 0: link d3 turned counter-clockwise from d2, seen from above
  Negative = 1,  // theta2 < 0
};

constexpr const char* elbow_name(Elbow e) {
  return e == Elbow::Positive ? "positive" : "negative";
}

// One interval of the family: every s1 in [s1_min, s1_max] on this branch is a solution.
template <typename T>
struct SliderInterval {
  T s1_min_m;
  T s1_max_m;
  Elbow elbow;
};

constexpr usize kMaxIntervals = 8;

// The solution family of one target.
template <typename T>
struct IkFamily {
  Status status;            // Ok (count > 0), OutOfReach, JointLimit or InvalidArgument
  LimitViolation<T> limit;  // why there is no solution (status OutOfReach or JointLimit)
  usize count;
  SliderInterval<T> interval[kMaxIntervals];  // sorted by s1_min_m; one branch's are disjoint
  // Shared by every member:
  Target<T> target;  // pitch and roll clamped into their ranges
  T span_m;          // s2 - s1
  T spread_m;        // w, each link's run along the rail
  T apex_z_m;        // height of C
  T run_m;           // d3 + d4 cos(theta3): the second planar link
  T lateral_m;       // y' = y - e4: the tool tip's offset from C across the rail
  T x0_m;            // the tool tip's offset from C along the rail is x' = x0 - s1
};

namespace detail {

template <typename T>
inline T acos_clamped(T c) {
  c = math::clamp(c, static_cast<T>(-1), static_cast<T>(1));
  return math::atan2(math::sqrt(static_cast<T>(1) - c * c), c);
}

template <typename T>
constexpr T sign_of(Elbow e) {
  return e == Elbow::Positive ? static_cast<T>(1) : static_cast<T>(-1);
}

// Distance of an angle from a range (0 inside), over every turn of the angle.
template <typename T>
inline T range_distance(T a, const Range<T>& r) {
  const T two_pi = static_cast<T>(2) * math::pi<T>();
  T best = static_cast<T>(1e30f);
  for (int k = -1; k <= 1; ++k) {
    const T v = a + static_cast<T>(k) * two_pi;
    const T d = v < r.min ? r.min - v : (v > r.max ? v - r.max : static_cast<T>(0));
    best = math::min(best, d);
  }
  return best;
}

// The angle atan2 returns, moved by a turn into the range when that brings it inside.
template <typename T>
inline T into_range(T a, const Range<T>& r) {
  const T two_pi = static_cast<T>(2) * math::pi<T>();
  const T tol = limit_tolerance<T>();
  if (a < r.min - tol && a + two_pi <= r.max + tol) return a + two_pi;
  if (a > r.max + tol && a - two_pi >= r.min - tol) return a - two_pi;
  return a;
}

// Whether a direction (x, y) lies in an angular range, by cross products with the range's end
// directions (no trigonometry per test).
template <typename T>
struct Arc {
  bool full;  // the range covers every direction
  bool wide;  // wider than half a turn
  T c_lo, s_lo, c_hi, s_hi;
};

template <typename T>
inline Arc<T> make_arc(const Range<T>& r) {
  const T width = r.max - r.min;
  return Arc<T>{width >= static_cast<T>(2) * math::pi<T>(),
                width > math::pi<T>(),
                math::cos(r.min),
                math::sin(r.min),
                math::cos(r.max),
                math::sin(r.max)};
}

template <typename T>
inline bool in_arc(const Arc<T>& a, T x, T y) {
  if (a.full) return true;
  const T from_lo = a.c_lo * y - a.s_lo * x;  // > 0: counter-clockwise of the low end
  const T from_hi = a.c_hi * y - a.s_hi * x;  // < 0: clockwise of the high end
  if (!a.wide) return from_lo >= 0 && from_hi <= 0;
  return !(from_hi > 0 && from_lo < 0);  // outside means inside the (narrow) complement
}

// A closed interval of x' (the tool tip's along-rail offset from C).
template <typename T>
struct Span {
  T lo;
  T hi;
};

// {x : a <= |x| <= b} intersected with [r0, r1], as at most two intervals.
template <typename T>
inline usize abs_band(T a, T b, T r0, T r1, Span<T> (&out)[2]) {
  Span<T> c[2];
  usize nc = 0;
  if (a <= 0) {
    c[nc++] = Span<T>{-b, b};
  } else {
    c[nc++] = Span<T>{-b, -a};
    c[nc++] = Span<T>{a, b};
  }
  usize n = 0;
  for (usize i = 0; i < nc; ++i) {
    const T lo = math::max(c[i].lo, r0), hi = math::min(c[i].hi, r1);
    if (lo <= hi) out[n++] = Span<T>{lo, hi};
  }
  return n;
}

// The planar two-link solution at offset x' on a branch: cos theta2 and the (unnormalised)
// direction of link d2, i.e. of theta1.
template <typename T>
struct Planar {
  T c2;
  T s2;
  T dir_x;
  T dir_y;
};

template <typename T>
inline Planar<T> planar(const Model<T>& m, const IkFamily<T>& f, T x, T sign) {
  const T y = f.lateral_m;
  const T a = m.d2_m * m.d2_m + f.run_m * f.run_m, b = static_cast<T>(2) * m.d2_m * f.run_m;
  Planar<T> p{};
  p.c2 = math::clamp((x * x + y * y - a) / b, static_cast<T>(-1), static_cast<T>(1));
  p.s2 = sign * math::sqrt(static_cast<T>(1) - p.c2 * p.c2);
  // [x; y] = R(theta1) [d2 + run c2; run s2]  =>  R(theta1) ~ (k1 x + k2 y, k1 y - k2 x).
  const T k1 = m.d2_m + f.run_m * p.c2, k2 = f.run_m * p.s2;
  p.dir_x = k1 * x + k2 * y;
  p.dir_y = k1 * y - k2 * x;
  return p;
}

// The inputs of the member at s1 on a branch, without checking any limit.
template <typename T>
inline Inputs<T> member_inputs(const Model<T>& m, const IkFamily<T>& f, T s1_m, Elbow elbow) {
  const Planar<T> p = planar(m, f, f.x0_m - s1_m, sign_of<T>(elbow));
  const T theta1 = into_range(math::atan2(p.dir_y, p.dir_x), m.joint_rad[0]);
  const T theta2 = math::atan2(p.s2, p.c2);
  return Inputs<T>{{s1_m, s1_m + f.span_m, theta1, theta2, f.target.pitch_rad, f.target.roll_rad}};
}

// A failed branch: how far it got and its diagnostic.
template <typename T>
struct BranchFailure {
  int stage;  // 0: theta2 range, 1: theta1 range
  T distance;
  LimitViolation<T> limit;
};

// Sorts a few values in place (insertion sort).
template <typename T>
inline void sort_small(T* v, usize n) {
  for (usize i = 1; i < n; ++i) {
    const T x = v[i];
    usize j = i;
    while (j > 0 && x < v[j - 1]) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = x;
  }
}

// The intervals of x' of one branch, given the rail's and the reach's pieces. Returns how many
// were written to `out`, or fills `fail` when there are none.
template <typename T>
inline usize branch_intervals(const Model<T>& m, const IkFamily<T>& f, Elbow elbow, T rail_lo,
                              T rail_hi, const Span<T> (&reach)[2], usize n_reach,
                              Span<T> (&out)[4], BranchFailure<T>& fail) {
  const T sign = sign_of<T>(elbow);
  const T y = f.lateral_m, y2 = y * y;
  const T a = m.d2_m * m.d2_m + f.run_m * f.run_m, b = static_cast<T>(2) * m.d2_m * f.run_m;
  const T pi = math::pi<T>();

  // The ranges widened by limit_tolerance(), within which enforce_limits() accepts an angle
  // (and clamps it): the family holds exactly the configurations the limit check accepts. Near
  // a tangency (the line y = y' grazing a limit's circle) that tolerance covers a stretch of s1.
  const T tol = limit_tolerance<T>();
  const Range<T> r2 = m.joint_rad[1];
  const Range<T> r2w{r2.min - tol, r2.max + tol};
  // theta2's range on this branch as a range of |theta2| in [0, pi], then of |x'|.
  const T mag_lo = elbow == Elbow::Positive ? math::max(r2w.min, static_cast<T>(0))
                                            : math::max(-r2w.max, static_cast<T>(0));
  const T mag_hi = elbow == Elbow::Positive ? math::min(r2w.max, pi) : math::min(-r2w.min, pi);
  Span<T> band[2];
  usize n_band = 0;
  if (mag_lo <= mag_hi) {
    const T outer2 = a + b * math::cos(mag_lo) - y2;
    if (outer2 >= 0) {
      const T inner2 = a + b * math::cos(mag_hi) - y2;
      n_band = abs_band(math::sqrt(math::max(inner2, static_cast<T>(0))), math::sqrt(outer2),
                        rail_lo, rail_hi, band);
    }
  }
  if (n_band == 0) {
    // Report theta2 at the reachable, on-rail offset closest to its range.
    fail.stage = 0;
    fail.distance = static_cast<T>(1e30f);
    for (usize i = 0; i < n_reach; ++i) {
      const T ends[2] = {reach[i].lo, reach[i].hi};
      for (usize k = 0; k < 2; ++k) {
        const Planar<T> p = planar(m, f, ends[k], sign);
        const T theta2 = math::atan2(p.s2, p.c2);
        const T d = range_distance(theta2, r2);
        if (d < fail.distance) {
          fail.distance = d;
          fail.limit = violation<T>(Constraint::JointRange, 4, theta2, r2.min, r2.max);
        }
      }
    }
    return 0;
  }

  // theta1's limits: where the elbow sits at a limit direction, the tool tip lies on a circle
  // of radius run about it; its intersections with the line y = y' on this branch cut the band.
  const Range<T> r1 = m.joint_rad[0];
  const Arc<T> arc = make_arc(Range<T>{r1.min - tol, r1.max + tol});
  T cut[8];
  usize n_cut = 0;
  if (!arc.full) {
    const T lim_c[2] = {arc.c_lo, arc.c_hi}, lim_s[2] = {arc.s_lo, arc.s_hi};
    const T cross_tol = static_cast<T>(1024) * math::epsilon<T>() * (m.d2_m + f.run_m);
    for (usize k = 0; k < 2; ++k) {
      const T ey = y - m.d2_m * lim_s[k];
      const T disc = f.run_m * f.run_m - ey * ey;
      if (disc < 0) continue;
      const T root = math::sqrt(disc);
      const T xs[2] = {m.d2_m * lim_c[k] - root, m.d2_m * lim_c[k] + root};
      for (usize r = 0; r < 2; ++r) {
        // sin(theta2) has the sign of cross(e(theta1), P - elbow) = cos(L) y' - sin(L) x'.
        const T cross = lim_c[k] * y - lim_s[k] * xs[r];
        if (cross * sign >= -cross_tol) cut[n_cut++] = xs[r];
      }
    }
    sort_small(cut, n_cut);
  }

  usize n = 0;
  for (usize i = 0; i < n_band; ++i) {
    const T lo = band[i].lo, hi = band[i].hi;
    // Sub-interval boundaries: the band's ends and the cuts strictly inside it.
    T pts[10];
    usize np = 0;
    pts[np++] = lo;
    for (usize c = 0; c < n_cut; ++c)
      if (cut[c] > lo && cut[c] < hi) pts[np++] = cut[c];
    pts[np++] = hi;
    bool open = false;
    T open_lo = lo;
    for (usize s = 0; s + 1 < np; ++s) {
      const T a0 = pts[s], a1 = pts[s + 1];
      const bool point = hi - lo <= tol;  // a band of one point: test the point itself
      if (a1 - a0 <= 0 && !point) continue;
      const T mid = (a0 + a1) / static_cast<T>(2);
      const Planar<T> p = planar(m, f, mid, sign);
      const bool in = in_arc(arc, p.dir_x, p.dir_y);
      if (in) {
        if (!open) {
          open = true;
          open_lo = a0;
        }
      } else if (open) {
        out[n++] = Span<T>{open_lo, a0};
        open = false;
      }
      if (n == 4) break;
    }
    if (open && n < 4) out[n++] = Span<T>{open_lo, hi};
  }
  if (n == 0) {
    // Report theta1 where the band comes closest to its range (ends and middles).
    fail.stage = 1;
    fail.distance = static_cast<T>(1e30f);
    for (usize i = 0; i < n_band; ++i) {
      const T at[3] = {band[i].lo, (band[i].lo + band[i].hi) / static_cast<T>(2), band[i].hi};
      for (usize k = 0; k < 3; ++k) {
        const Planar<T> p = planar(m, f, at[k], sign);
        const T theta1 = math::atan2(p.dir_y, p.dir_x);
        const T d = range_distance(theta1, r1);
        if (d < fail.distance) {
          fail.distance = d;
          fail.limit = violation<T>(Constraint::JointRange, 3, theta1, r1.min, r1.max);
        }
      }
    }
  }
  return n;
}

}  // namespace detail

// The whole solution family of a target: every (s1, elbow) that reaches it within every limit,
// as intervals of s1. Returns Ok with count > 0; otherwise no interval and `limit` names the
// constraint that rules the target out, with the value it would need and the allowed range:
//   InvalidArgument  a non-finite target;
//   JointLimit       pitch or roll outside theta3's or theta4's range (input 5 or 6); C's height
//                    needs a gap below the minimum (SliderGap) or links flatter than the margin
//                    (LinkageMargin); the serial part reaches only with slider 1 before the
//                    start of the rail or slider 2 past its end (RailStart, RailEnd: value is the
//                    nearest position needed); or only with theta2 or theta1 outside its range
//                    (JointRange, input 4 or 3, on the branch that came closest);
//   OutOfReach       (Reach) C would have to be higher than the links reach or below their
//                    pivots (value: C's height, range: [h + e1, h + e1 + d1]), or the tool tip
//                    is farther across the rail than the serial part reaches (value: |y'|,
//                    range: [0, d2 + d3 + d4 cos(theta3)]).
template <typename T>
inline IkFamily<T> solve(const Model<T>& m, const Target<T>& t) {
  IkFamily<T> f{};
  f.target = t;
  f.limit = no_violation<T>();
  if (!all_finite(t.p_m) || !math::isfinite(t.pitch_rad) || !math::isfinite(t.roll_rad)) {
    f.status = Status::InvalidArgument;
    return f;
  }
  const T tol = limit_tolerance<T>();
  const T angles[2] = {t.pitch_rad, t.roll_rad};
  for (usize i = 0; i < 2; ++i) {
    const Range<T> r = m.joint_rad[2 + i];
    if (!(angles[i] >= r.min - tol && angles[i] <= r.max + tol)) {
      f.status = Status::JointLimit;
      f.limit =
          violation<T>(Constraint::JointRange, static_cast<u8>(5 + i), angles[i], r.min, r.max);
      return f;
    }
  }
  f.target.pitch_rad = math::clamp(t.pitch_rad, m.joint_rad[2].min, m.joint_rad[2].max);
  f.target.roll_rad = math::clamp(t.roll_rad, m.joint_rad[3].min, m.joint_rad[3].max);

  // The pitch fixes C's height (eq. 15, with sin: theta3 is measured from the horizontal), and
  // the height the split.
  const T c3 = math::cos(f.target.pitch_rad), s3 = math::sin(f.target.pitch_rad);
  f.run_m = m.d3_m + m.d4_m * c3;
  f.apex_z_m = t.p_m[2] - m.d4_m * s3;
  const T base = m.pivot_height_m + m.apex_height_m;
  T rise = f.apex_z_m - base;
  if (!(rise <= m.link_m + tol && rise >= -tol)) {
    f.status = Status::OutOfReach;
    f.limit = violation<T>(Constraint::Reach, 0, f.apex_z_m, base, base + m.link_m);
    return f;
  }
  rise = math::clamp(rise, static_cast<T>(0), m.link_m);
  f.spread_m = math::sqrt(math::max(m.link_m * m.link_m - rise * rise, static_cast<T>(0)));
  f.span_m = m.gear_distance_m + static_cast<T>(2) * f.spread_m;
  const T gap = f.span_m - m.slider_length_m;
  const T span_hi = max_span(m);
  if (!(f.span_m >= min_span(m) - tol)) {
    f.status = Status::JointLimit;
    f.limit = violation<T>(Constraint::SliderGap, 0, gap, m.min_gap_m, span_hi - m.slider_length_m);
    return f;
  }
  if (!(f.span_m <= span_hi + tol)) {
    f.status = Status::JointLimit;
    const T rail_span = m.rail_length_m - m.slider_length_m;
    if (span_hi < rail_span) {
      const Range<T> e = link_elevation_range(m);
      f.limit =
          violation<T>(Constraint::LinkageMargin, 0, math::atan2(rise, f.spread_m), e.min, e.max);
    } else {
      f.limit = violation<T>(Constraint::RailEnd, 2, f.span_m, min_span(m), rail_span);
    }
    return f;
  }
  f.span_m = math::clamp(f.span_m, min_span(m), span_hi);
  const T s1_max = math::max(m.rail_length_m - m.slider_length_m - f.span_m, static_cast<T>(0));

  // Along the rail: C = s1 + e3/2 + w (eq. 1), so x' = x0 - s1.
  f.x0_m = t.p_m[0] - m.slider_length_m / static_cast<T>(2) - f.spread_m;
  f.lateral_m = t.p_m[1] - m.apex_lateral_m;
  const T y2 = f.lateral_m * f.lateral_m;
  const T reach = m.d2_m + f.run_m;
  if (!(y2 <= reach * reach * (static_cast<T>(1) + tol))) {
    f.status = Status::OutOfReach;
    f.limit = violation<T>(Constraint::Reach, 0, math::fabs(f.lateral_m), static_cast<T>(0), reach);
    return f;
  }
  const T inner = m.d2_m - f.run_m;
  const T rho_out = math::sqrt(math::max(reach * reach - y2, static_cast<T>(0)));
  const T rho_in = math::sqrt(math::max(inner * inner - y2, static_cast<T>(0)));
  const T rail_lo = f.x0_m - s1_max, rail_hi = f.x0_m;
  detail::Span<T> reach_pieces[2];
  const usize n_reach = detail::abs_band(rho_in, rho_out, rail_lo, rail_hi, reach_pieces);
  if (n_reach == 0) {
    // Reachable only with the carriages off the rail: name the nearest position needed.
    const T ends[4] = {-rho_out, -rho_in, rho_in, rho_out};
    T best_x = ends[0], best_d = static_cast<T>(1e30f);
    for (usize k = 0; k < 4; ++k) {
      const T d = ends[k] > rail_hi ? ends[k] - rail_hi
                                    : (ends[k] < rail_lo ? rail_lo - ends[k] : static_cast<T>(0));
      if (d < best_d) {
        best_d = d;
        best_x = ends[k];
      }
    }
    const T s1_needed = f.x0_m - best_x;
    f.status = Status::JointLimit;
    if (s1_needed < 0) {
      f.limit = violation<T>(Constraint::RailStart, 1, s1_needed, static_cast<T>(0), s1_max);
    } else {
      f.limit = violation<T>(Constraint::RailEnd, 2, s1_needed + f.span_m, f.span_m,
                             m.rail_length_m - m.slider_length_m);
    }
    return f;
  }

  // Each branch's intervals of x', then s1 = x0 - x'.
  const Elbow elbows[2] = {Elbow::Positive, Elbow::Negative};
  detail::BranchFailure<T> fails[2] = {};
  for (usize e = 0; e < 2; ++e) {
    detail::Span<T> xs[4];
    const usize n = detail::branch_intervals(m, f, elbows[e], rail_lo, rail_hi, reach_pieces,
                                             n_reach, xs, fails[e]);
    for (usize i = 0; i < n; ++i) {
      f.interval[f.count++] = SliderInterval<T>{math::max(f.x0_m - xs[i].hi, static_cast<T>(0)),
                                                math::min(f.x0_m - xs[i].lo, s1_max), elbows[e]};
    }
  }
  if (f.count == 0) {
    // The branch that came closest: the later stage, then the smaller violation.
    const bool second = fails[1].stage > fails[0].stage ||
                        (fails[1].stage == fails[0].stage && fails[1].distance < fails[0].distance);
    f.status = Status::JointLimit;
    f.limit = fails[second ? 1 : 0].limit;
    return f;
  }
  for (usize i = 1; i < f.count; ++i) {
    const SliderInterval<T> v = f.interval[i];
    usize j = i;
    while (j > 0 && v.s1_min_m < f.interval[j - 1].s1_min_m) {
      f.interval[j] = f.interval[j - 1];
      --j;
    }
    f.interval[j] = v;
  }
  f.status = Status::Ok;
  return f;
}

// A configuration of a family.
template <typename T>
struct Member {
  Status status;  // Ok, or JointLimit / OutOfReach when s1 is not a solution on that branch
  Inputs<T> q;    // set when Ok (values within limit_tolerance() of a bound clamped onto it)
  LimitViolation<T> limit;
};

// The member of a family at slider-1 position s1 on a branch. Checks every limit itself, so
// it also tells whether s1 belongs to the family (the intervals are its closed form).
template <typename T>
inline Member<T> member(const Model<T>& m, const IkFamily<T>& f, T s1_m, Elbow elbow) {
  Member<T> r{};
  r.limit = no_violation<T>();
  if (f.status != Status::Ok || !math::isfinite(s1_m)) {
    r.status = f.status != Status::Ok ? f.status : Status::InvalidArgument;
    r.limit = f.limit;
    return r;
  }
  const T x = f.x0_m - s1_m, y = f.lateral_m;
  const T a = m.d2_m * m.d2_m + f.run_m * f.run_m, b = static_cast<T>(2) * m.d2_m * f.run_m;
  const T c2 = (x * x + y * y - a) / b;
  const T reach_tol = static_cast<T>(16) * limit_tolerance<T>();
  if (!(c2 <= static_cast<T>(1) + reach_tol && c2 >= static_cast<T>(-1) - reach_tol)) {
    r.status = Status::OutOfReach;
    r.limit = violation<T>(Constraint::Reach, 0, math::sqrt(x * x + y * y),
                           math::fabs(m.d2_m - f.run_m), m.d2_m + f.run_m);
    return r;
  }
  // The intervals hold what enforce_limits() accepts; their ends, computed as roots, may land a
  // rounding error past that tolerance: twice it here.
  const T tol2 = static_cast<T>(2) * limit_tolerance<T>();
  r.q = detail::member_inputs(m, f, s1_m, elbow);
  r.limit = enforce_limits(m, r.q, tol2);
  if (r.limit.violated && r.limit.constraint == Constraint::JointRange && r.limit.input == 3) {
    // Near theta2 = 0 theta1 is ill-conditioned in s1 (d theta1 / d x' = cos psi / (d2 sin
    // theta2)), so an interval's end, exact in s1, can give theta1 a hair outside its range.
    // Put theta1 on the limit and re-aim link d3 at the tool tip; keep it only if the tip is
    // still reached, i.e. the excess was rounding, not a real violation. (theta2 moves by
    // rounding only, so it stays on its branch except within rounding of 0, where the two
    // branches are one configuration.)
    const Range<T> r1 = m.joint_rad[0];
    const T excess = detail::range_distance(r.q[2], r1);
    const T theta1 = r.q[2] < r1.min ? r1.min : r1.max;
    const T ex = x - m.d2_m * math::cos(theta1), ey = y - m.d2_m * math::sin(theta1);
    const T miss = math::fabs(math::sqrt(ex * ex + ey * ey) - f.run_m);
    if (excess < static_cast<T>(1e-3) && miss <= limit_tolerance<T>() * (m.d2_m + f.run_m)) {
      r.q[2] = theta1;
      r.q[3] = math::wrap_angle(math::atan2(ey, ex) - theta1);
      r.limit = enforce_limits(m, r.q, tol2);
    }
  }
  r.status = r.limit.violated ? Status::JointLimit : Status::Ok;
  return r;
}

// The members of a family with a given heading psi = theta1 + theta2 (a full pose: position,
// heading, pitch, roll): at most two, one per sign of cos(theta1). Returns how many were
// written to `out` (each inside every limit).
template <typename T>
inline usize members_at_heading(const Model<T>& m, const IkFamily<T>& f, T heading_rad,
                                Inputs<T> (&out)[2]) {
  if (f.status != Status::Ok || !math::isfinite(heading_rad)) return 0;
  // Elbow = tool tip - run e(psi) must sit at d2 from C: sin(theta1) from the y component.
  const T cp = math::cos(heading_rad), sp = math::sin(heading_rad);
  const T ey = f.lateral_m - f.run_m * sp;
  const T s1 = ey / m.d2_m;
  if (!(math::fabs(s1) <= static_cast<T>(1) + limit_tolerance<T>())) return 0;
  const T c1_abs = math::sqrt(math::max(static_cast<T>(1) - s1 * s1, static_cast<T>(0)));
  usize n = 0;
  const T signs[2] = {static_cast<T>(1), static_cast<T>(-1)};
  for (usize k = 0; k < 2; ++k) {
    if (k == 1 && c1_abs == 0) break;  // one solution when link d2 is across the rail
    const T c1 = signs[k] * c1_abs;
    const T x = m.d2_m * c1 + f.run_m * cp;
    const T theta1 = detail::into_range(math::atan2(s1, c1), m.joint_rad[0]);
    Inputs<T> q{{f.x0_m - x, f.x0_m - x + f.span_m, theta1, math::wrap_angle(heading_rad - theta1),
                 f.target.pitch_rad, f.target.roll_rad}};
    if (!enforce_limits(m, q).violated) out[n++] = q;
  }
  return n;
}

}  // namespace lingxtend
}  // namespace tendril
