// Jerk-limited (seven-phase, "S-curve") profiles for one axis.
//
// From any start state (p0, v0, a0) to a target position and velocity (pf, vf) with zero
// target acceleration, under |v| <= V, |a| <= A, |j| <= J. Every such profile is
//
//   velocity change (v0, a0) -> (vp, 0)  |  cruise at vp  |  velocity change (vp, 0) -> (vf, 0)
//
// with each velocity change the time-optimal one (velocity_change.hpp): jerk +-J ramps with an
// acceleration hold at +-A when the change is large. The free parameter is the peak velocity
// vp. The time-optimal profile either cruises at +-V, or has no cruise and a vp in [-V, V] at
// which the two changes alone cover the distance. That distance D(vp) and the changes' time
// h(vp) are known in closed form (scurve_family.hpp): continuous, and smooth between the
// breakpoints where a peak acceleration reaches A or a change switches direction. So:
//
// - when the changes alone fall short of the distance even at vp = V (or -V), cruising at the
//   limit is the fastest profile: no other can be ahead of it at any time;
// - otherwise D is evaluated at the breakpoints, and on every piece where it crosses the
//   distance the crossing is found by Newton's method (math/roots.hpp), in the square root of
//   the distance from a breakpoint where the slope is infinite. h is concave on each piece, so
//   a piece whose two ends take longer than the best profile found so far is skipped.
//
// Profiles of a prescribed longer duration (to synchronise axes) use the same family with a
// cruise at |vp| <= V: on each interval of peaks whose changes fit into the duration, found by
// Newton on h, the distance covered grows with vp, and its crossing is found by Newton again.
// tests/motion checks both against an independent solver that samples every piece finely and
// keeps every candidate, and minimality against a linear program.
//
// Nothing is allocated; every loop is bounded.
#pragma once

#include "tendril/math/roots.hpp"
#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/scurve_family.hpp"
#include "tendril/motion/velocity_change.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace motion {

// What is wrong with an axis's input, in more detail than the Status.
enum class AxisFault : u8 {
  None = 0,
  NotFinite = 1,                // a state, target or limit is NaN or infinite
  LimitNotPositive = 2,         // v_max, a_max or j_max <= 0
  StartVelocityAboveLimit = 3,  // |v0| > v_max
  StartAccelerationAboveLimit = 4,  // |a0| > a_max
  TargetVelocityAboveLimit = 5,     // |vf| > v_max
  StartOvershoots = 6,  // even braking at once, v0 + a0|a0|/(2 j_max) passes +-v_max
  NoProfile = 7,        // no profile of the requested duration exists
};

constexpr const char* axis_fault_text(AxisFault f) {
  return f == AxisFault::None                          ? "none"
         : f == AxisFault::NotFinite                   ? "a value is not finite"
         : f == AxisFault::LimitNotPositive            ? "a limit is not positive"
         : f == AxisFault::StartVelocityAboveLimit     ? "start velocity above its limit"
         : f == AxisFault::StartAccelerationAboveLimit ? "start acceleration above its limit"
         : f == AxisFault::TargetVelocityAboveLimit    ? "target velocity above its limit"
         : f == AxisFault::StartOvershoots ? "start state passes the velocity limit while braking"
         : f == AxisFault::NoProfile       ? "no profile of that duration"
                                           : "unknown";
}

template <typename T>
struct AxisInput {
  AxisState<T> start;
  T target_p;
  T target_v;
  AxisLimits<T> limits;
};

template <typename T>
struct AxisResult {
  Status status;
  AxisFault fault;
  AxisProfile<T> profile;  // valid when status == Ok
  T peak_velocity;         // vp
};


namespace detail {

// Relative tolerance for limit checks on the input (rounding of states fed back each cycle).
template <typename T>
constexpr T input_tolerance() {
  return static_cast<T>(64) * math::epsilon<T>();
}

// The two velocity changes for a peak velocity vp, and the time they take.
template <typename T>
struct Halves {
  VelocityChange<T> first;
  VelocityChange<T> second;
  T time;  // both changes, no cruise
};

template <typename T>
inline Halves<T> halves(const Family<T>& f, T vp) {
  Halves<T> h;
  h.first = first_change(f, vp);
  h.second = second_change(f, vp);
  h.time = h.first.duration + h.second.duration;
  return h;
}

template <typename T>
inline void build(const AxisInput<T>& in, const Halves<T>& h, T cruise, AxisProfile<T>& out) {
  for (usize k = 0; k < 3; ++k) {
    out.t[k] = h.first.t[k];
    out.j[k] = h.first.j[k];
    out.t[4 + k] = h.second.t[k];
    out.j[4 + k] = h.second.j[k];
  }
  out.t[3] = cruise > 0 ? cruise : static_cast<T>(0);
  out.j[3] = 0;
  out.knot[0] = in.start;
  out.duration = 0;
  for (usize k = 0; k < AxisProfile<T>::k_phases; ++k) {
    out.knot[k + 1] = integrate(out.knot[k], out.j[k], out.t[k]);
    out.duration += out.t[k];
    // The first change ends at zero acceleration; its rounding would grow over a long cruise.
    if (k == 2) out.knot[3].a = 0;
  }
}

template <typename T>
inline AxisFault validate(const AxisInput<T>& in) {
  const AxisLimits<T>& l = in.limits;
  const T vals[8] = {in.start.p, in.start.v, in.start.a, in.target_p,
                     in.target_v, l.v_max,   l.a_max,    l.j_max};
  for (usize i = 0; i < 8; ++i)
    if (!math::isfinite(vals[i])) return AxisFault::NotFinite;
  if (!(l.v_max > 0 && l.a_max > 0 && l.j_max > 0)) return AxisFault::LimitNotPositive;
  const T tol = input_tolerance<T>();
  if (math::fabs(in.start.v) > l.v_max * (1 + tol)) return AxisFault::StartVelocityAboveLimit;
  if (math::fabs(in.start.a) > l.a_max * (1 + tol)) return AxisFault::StartAccelerationAboveLimit;
  if (math::fabs(in.target_v) > l.v_max * (1 + tol)) return AxisFault::TargetVelocityAboveLimit;
  const T coast = in.start.v + in.start.a * math::fabs(in.start.a) / (2 * l.j_max);
  if (math::fabs(coast) > l.v_max * (1 + tol)) return AxisFault::StartOvershoots;
  return AxisFault::None;
}

// The input with start velocity and acceleration clamped onto their limits (they may exceed
// them by the input tolerance).
template <typename T>
inline AxisInput<T> clamped(AxisInput<T> in) {
  in.start.v = math::clamp(in.start.v, -in.limits.v_max, in.limits.v_max);
  in.start.a = math::clamp(in.start.a, -in.limits.a_max, in.limits.a_max);
  in.target_v = math::clamp(in.target_v, -in.limits.v_max, in.limits.v_max);
  return in;
}

template <typename T>
inline Family<T> family_of(const AxisInput<T>& in) {
  return family(in.start, in.target_p, in.target_v, in.limits);
}

// Relative width at which root solves stop (Newton's last step is far more precise).
template <typename T>
constexpr T root_tolerance() {
  return static_cast<T>(2) * math::epsilon<T>();
}

// Absolute floor of a root solve's tolerance along `map`, against y = 0: a tiny fraction of
// the velocity limit, or of its square root.
template <typename T>
inline T root_floor(const Family<T>& f, const EndMap<T>& map) {
  const T eps = math::epsilon<T>();
  return map.root ? eps * math::sqrt(eps * f.V) : eps * eps * f.V;
}

// One profile of the family.
template <typename T>
struct Candidate {
  T vp;      // peak velocity
  T cruise;  // s at vp
  T time;    // s in all
};

// Whether the family has a square-root end at breakpoint x on side dir (+1: right of x): a
// peak acceleration is zero there. At vf on both sides; at c1 on the side where the first
// change starts by undoing a0 (both when a0 = 0).
template <typename T>
inline bool root_end(const Family<T>& f, T x, T dir) {
  if (x == f.vf) return true;
  if (x == f.c1) return dir > 0 ? !(f.a0 > 0) : !(f.a0 < 0);
  return false;
}

// The peak velocity in the piece [a, b] at which the changes cover the distance, given the
// gaps D - dp at its ends (of opposite signs).
template <typename T>
inline T distance_root(const Family<T>& f, T a, T ga, T b, T gb) {
  bool ra = root_end(f, a, static_cast<T>(1)), rb = root_end(f, b, static_cast<T>(-1));
  if (ra && rb) {  // both ends singular: keep the half with the crossing
    const T m = a + (b - a) / 2, gm = at(f, m).dist - f.dp;
    if (gm == 0) return m;
    if ((gm < 0) == (ga < 0)) {
      a = m;
      ga = gm;
      ra = false;
    } else {
      b = m;
      gb = gm;
      rb = false;
    }
  }
  const EndMap<T> map = rb ? EndMap<T>{b, static_cast<T>(-1), true, a}
                           : EndMap<T>{a, static_cast<T>(1), ra, b};
  auto gap = [&](T y, T& slope) {
    const T x = map.x_of(y);
    const FamilyPoint<T> p = at(f, x);
    slope = (x * p.slope + p.peaks) * map.dx_dy(y);
    return p.dist - f.dp;
  };
  const T y_far = map.y_of(map.x_far);
  return map.x_of(math::newton_bracketed(gap, static_cast<T>(0), rb ? gb : ga, y_far,
                                         rb ? ga : gb, root_tolerance<T>(),
                                         root_floor(f, map)));
}

// Near a square-root end the distance can jump by more than rounding from one representable
// peak velocity to the next, so the root of D - dp may lie between two of them. Then the
// nearest peak (on the way to the end of the piece [a, b] whose gap has that sign) at which
// the changes fall short is taken instead, and a short cruise there covers the rest. `x` and
// `p` are the root and the family there; returns the cruise (s).
template <typename T>
inline T polish(const Family<T>& f, T a, T ga, T b, T& x, FamilyPoint<T>& p) {
  const T eps = math::epsilon<T>();
  const T g = p.dist - f.dp;
  if (math::fabs(g) <= 64 * eps * (f.p_scale + math::fabs(f.dp) + f.V * p.time)) return 0;
  const bool want_neg = x > 0;  // the cruise -g / x must not be negative
  if (x != 0 && (g < 0) == want_neg) return -g / x;
  const T dir = (ga < 0) == want_neg ? static_cast<T>(-1) : static_cast<T>(1);
  T step = eps * (math::fabs(x) + eps * f.V);
  for (int k = 0; k < 48; ++k, step *= 2) {
    const T xn = math::clamp(x + dir * step, a, b);
    const FamilyPoint<T> pn = at(f, xn);
    const T gn = pn.dist - f.dp;
    if (gn == 0 || (xn != 0 && (gn < 0) == (xn > 0))) {
      x = xn;
      p = pn;
      return gn == 0 ? static_cast<T>(0) : -gn / xn;
    }
    if (xn == a || xn == b) break;
  }
  return 0;
}

// The family sampled at -V, V and every breakpoint between, in ascending order.
template <typename T>
struct Scan {
  T x[8];
  T gap[8];   // D(x) - dp
  T time[8];  // h(x)
  usize n;
};

template <typename T>
inline void scan(const Family<T>& f, const FamilyPoint<T>& at_lo, const FamilyPoint<T>& at_hi,
                 Scan<T>& s) {
  const T V = f.V, reach = f.hold_dv - f.ramp_dv;
  const T raw[6] = {f.c1, f.v0 + reach, f.v0 - reach, f.vf, f.vf + f.hold_dv, f.vf - f.hold_dv};
  T pts[6];
  usize n = 0;
  for (usize i = 0; i < 6; ++i)
    if (raw[i] > -V && raw[i] < V) pts[n++] = raw[i];
  for (usize i = 1; i < n; ++i)  // insertion sort of at most 6 values
    for (usize k = i; k > 0 && pts[k] < pts[k - 1]; --k) {
      const T t = pts[k];
      pts[k] = pts[k - 1];
      pts[k - 1] = t;
    }
  s.x[0] = -V;
  s.gap[0] = at_lo.dist - f.dp;
  s.time[0] = at_lo.time;
  s.n = 1;
  for (usize i = 0; i < n; ++i) {
    if (pts[i] <= s.x[s.n - 1]) continue;
    const FamilyPoint<T> p = at(f, pts[i]);
    s.x[s.n] = pts[i];
    s.gap[s.n] = p.dist - f.dp;
    s.time[s.n] = p.time;
    ++s.n;
  }
  s.x[s.n] = V;
  s.gap[s.n] = at_hi.dist - f.dp;
  s.time[s.n] = at_hi.time;
  ++s.n;
}

// Whether the gap changes sign strictly between samples i and i + 1.
template <typename T>
inline bool crosses(const Scan<T>& s, usize i) {
  return s.gap[i] != 0 && s.gap[i + 1] != 0 && (s.gap[i] < 0) != (s.gap[i + 1] < 0);
}

// The fastest profile of the family for a valid, clamped input; false only if the family's
// numbers are not finite (limits so far apart that they overflow).
template <typename T>
inline bool fastest(const Family<T>& f, Candidate<T>& best) {
  const T V = f.V;
  const FamilyPoint<T> p_hi = at(f, V), p_lo = at(f, -V);
  const T g_hi = p_hi.dist - f.dp, g_lo = p_lo.dist - f.dp;
  best = Candidate<T>{0, 0, 0};
  bool found = false;
  auto offer = [&](T vp, T cruise, T time) {
    if (!found || time < best.time) best = Candidate<T>{vp, cruise, time};
    found = true;
  };
  // Where the changes alone fall short even at the limit, cruising there is fastest: the
  // profile is as far ahead as any motion can be at every instant.
  if (g_hi <= 0) offer(V, -g_hi / V, p_hi.time - g_hi / V);
  if (g_lo >= 0) offer(-V, g_lo / V, p_lo.time + g_lo / V);
  if (found) return true;

  // Otherwise D crosses dp between -V and V (g_lo < 0 < g_hi): every piece where it does, in
  // ascending order of the least time its ends take (h is concave on a piece).
  Scan<T> s;
  scan(f, p_lo, p_hi, s);
  usize order[7];
  T bound[7];
  usize np = 0;
  for (usize i = 0; i + 1 < s.n; ++i) {
    if (s.gap[i] == 0) offer(s.x[i], static_cast<T>(0), s.time[i]);
    if (!crosses(s, i)) continue;
    const T b = math::min(s.time[i], s.time[i + 1]);
    usize k = np++;
    for (; k > 0 && bound[k - 1] > b; --k) {
      bound[k] = bound[k - 1];
      order[k] = order[k - 1];
    }
    bound[k] = b;
    order[k] = i;
  }
  for (usize k = 0; k < np; ++k) {
    if (found && bound[k] >= best.time) break;
    const usize i = order[k];
    T x = distance_root(f, s.x[i], s.gap[i], s.x[i + 1], s.gap[i + 1]);
    FamilyPoint<T> p = at(f, x);
    const T cruise = polish(f, s.x[i], s.gap[i], s.x[i + 1], x, p);
    offer(x, cruise, p.time + cruise);
  }
  return found;
}

// Most candidate durations an axis reports.
constexpr usize k_max_candidates = 12;

// The durations of the profiles of the family that reach the target (unsorted). A
// synchronised duration can only be blocked up to one of these (otg.hpp). Unlike fastest(),
// which needs only the crossings at the breakpoints, this also looks inside every piece: the
// distance can dip across dp and back within a piece, and the profiles there are the ones
// that end blocked intervals. Each piece is sampled at `k_subdivisions` points; between two
// samples on the same side of dp where the slope of D turns towards dp, the turning point is
// bisected and, if it lies beyond dp, the two crossings on either side of it are solved.
// Returns the count; 0 for invalid input.
template <typename T>
inline usize candidate_durations(const AxisInput<T>& input, T (&out)[k_max_candidates]) {
  constexpr usize k_subdivisions = 7;
  if (validate(input) != AxisFault::None) return 0;
  const Family<T> f = family_of(clamped(input));
  const T V = f.V;
  const FamilyPoint<T> p_hi = at(f, V), p_lo = at(f, -V);
  const T g_hi = p_hi.dist - f.dp, g_lo = p_lo.dist - f.dp;
  usize n = 0;
  auto add = [&](T x) {
    T slope;
    if (n < k_max_candidates) out[n++] = time_at(f, x, slope);
  };
  if (g_hi <= 0 && n < k_max_candidates) out[n++] = p_hi.time - g_hi / V;
  if (g_lo >= 0 && n < k_max_candidates) out[n++] = p_lo.time + g_lo / V;
  // D' at x, taken a little inside the piece [a, b] where x is a square-root end (only its
  // sign is used).
  auto d_slope = [&](T x, T a, T b) {
    if (root_end(f, x, x == a ? static_cast<T>(1) : static_cast<T>(-1)))
      x = x == a ? a + (b - a) / 1048576 : b - (b - a) / 1048576;
    const FamilyPoint<T> p = at(f, x);
    return x * p.slope + p.peaks;
  };
  Scan<T> s;
  scan(f, p_lo, p_hi, s);
  for (usize i = 0; i + 1 < s.n; ++i) {
    const T a = s.x[i], b = s.x[i + 1];
    T x = a, g = s.gap[i], d = d_slope(a, a, b);
    if (g == 0) add(a);
    for (usize k = 1; k <= k_subdivisions + 1; ++k) {
      const bool last = k == k_subdivisions + 1;
      const T xn = last ? b
                        : a + (b - a) * static_cast<T>(k) / static_cast<T>(k_subdivisions + 1);
      T gn, dn;
      if (last) {
        gn = s.gap[i + 1];
        dn = d_slope(b, a, b);
      } else {
        const FamilyPoint<T> p = at(f, xn);
        gn = p.dist - f.dp;
        dn = xn * p.slope + p.peaks;
      }
      if (!last && gn == 0) add(xn);
      if (g != 0 && gn != 0 && (g < 0) != (gn < 0)) {
        add(distance_root(f, x, g, xn, gn));
      } else if (g != 0 && gn != 0 && (g > 0 ? d < 0 && dn > 0 : d > 0 && dn < 0)) {
        // D turns back towards dp between x and xn: bisect the turning point, to a millionth
        // of the interval (D is flat there, so its value is then known far more closely).
        T lo = x, hi = xn;
        for (int it = 0; it < 20; ++it) {
          const T mid = lo + (hi - lo) / 2;
          if (!(mid > lo && mid < hi)) break;
          const FamilyPoint<T> p = at(f, mid);
          if ((mid * p.slope + p.peaks < 0) == (d < 0))
            lo = mid;
          else
            hi = mid;
        }
        const T xm = lo + (hi - lo) / 2, gm = at(f, xm).dist - f.dp;
        if (gm == 0) {
          add(xm);
        } else if ((gm < 0) != (g < 0)) {
          add(distance_root(f, x, g, xm, gm));
          add(distance_root(f, xm, gm, xn, gn));
        }
      }
      x = xn;
      g = gn;
      d = dn;
    }
  }
  return n;
}

// The peak velocity of a profile that takes exactly `duration` (see with_duration()), the
// one of smaller |vp| where there are two; false if there is none.
template <typename T>
inline bool fit_duration(const Family<T>& f, T duration, T& vp) {
  const T V = f.V, one = 1, eps = math::epsilon<T>();
  // What fits is decided a few units of rounding generously, so that an axis's own
  // time-optimal duration (summed from its phases) always fits.
  const T roomy = duration * (1 + 16 * eps);
  const T c1 = math::clamp(f.c1, -V, V);
  const T lo = math::min(c1, f.vf), hi = math::max(c1, f.vf);
  // The distance covered with the time the changes leave spent cruising at x, less dp. Where
  // the changes take longer than the duration the "cruise" is negative: that continues the
  // gap smoothly (D - x h is well conditioned where h is not), so a crossing at an interval's
  // end, where h grows like a square root, is still bracketed right.
  auto gap_at = [&](T x, const FamilyPoint<T>& p) {
    return p.dist + x * (duration - p.time) - f.dp;
  };
  const FamilyPoint<T> p_lo = at(f, lo);
  const FamilyPoint<T> p_hi = hi > lo ? at(f, hi) : p_lo;
  const bool fit_lo = p_lo.time <= roomy, fit_hi = p_hi.time <= roomy;
  if (!fit_lo && !fit_hi) return false;
  // Where the changes' time is largest between the kinks: their peaks are equal there.
  const T top = math::clamp(c1 <= f.vf ? (f.v0 + f.vf - f.ramp_dv) / 2
                                       : (f.v0 + f.vf + f.ramp_dv) / 2, lo, hi);
  T top_slope;
  const bool merged = !(hi > lo) || time_at(f, top, top_slope) <= roomy;
  const T g_lo = gap_at(lo, p_lo), g_hi = gap_at(hi, p_hi);

  // A peak is taken only if the profile built on it (its cruise never negative) ends within
  // rounding of the target.
  const T tol = 64 * eps * (f.p_scale + math::fabs(f.dp) + V * duration);
  bool found = false;
  auto offer = [&](T x) {
    const FamilyPoint<T> p = at(f, x);
    const T cruise = duration - p.time;
    const T miss = p.dist + x * (cruise > 0 ? cruise : static_cast<T>(0)) - f.dp;
    if (!(math::fabs(miss) <= tol)) return false;
    if (!found || math::fabs(x) < math::fabs(vp)) vp = x;
    found = true;
    return true;
  };
  // The end of the interval of fitting peaks, from e (which fits) towards far (dir = sign of
  // far - e), on a side of e where h is monotone, and the family there. Next to a square-root
  // end h can jump by more than rounding from one representable peak to the next; the end
  // returned is one that fits.
  auto edge = [&](T e, T h_e, T dir, T far, FamilyPoint<T>& p) {
    p = at(f, far);
    if (p.time <= roomy) return far;
    const EndMap<T> map{e, dir, root_end(f, e, dir), far};
    auto spare = [&](T y, T& d) {
      T s;
      const T t = time_at(f, map.x_of(y), s);
      d = s * map.dx_dy(y);
      return t - roomy;
    };
    T x = map.x_of(math::newton_bracketed(spare, static_cast<T>(0), h_e - roomy, map.y_of(far),
                                          p.time - roomy, root_tolerance<T>(),
                                          root_floor(f, map)));
    T step = eps * (math::fabs(x) + eps * V);
    for (int k = 0; k < 24; ++k, step *= 2) {
      p = at(f, x);
      if (p.time <= roomy) return x;
      x -= dir * step;
      if (dir * (x - e) <= 0) break;
    }
    p = at(f, e);
    return e;
  };
  // The crossing of the gap on [a, b], where it grows from ga <= 0 to gb >= 0.
  auto crossing = [&](T a, T ga, T b, T gb) {
    auto gap = [&](T x, T& d) {
      const FamilyPoint<T> p = at(f, x);
      d = p.peaks + (duration - p.time);
      return gap_at(x, p);
    };
    return math::newton_bracketed(gap, a, ga, b, gb, root_tolerance<T>(), eps * eps * V);
  };
  // The crossing between e (gap g_e) and the interval's end towards far, if there is one.
  // Where the interval shrinks to next to nothing the crossing can fall just outside it, the
  // changes alone taking longer than the duration; then its end, or e, is the profile.
  auto towards = [&](T e, T h_e, T g_e, T dir, T far) {
    FamilyPoint<T> p;
    const T x = edge(e, h_e, dir, far, p);
    const T g = gap_at(x, p);
    if (dir * g >= 0 && offer(dir > 0 ? crossing(e, g_e, x, g) : crossing(x, g, e, g_e))) return;
    if (!offer(x)) offer(e);
  };
  if (merged) {  // one interval around [lo, hi]; the gap grows along it
    if (g_lo > 0)
      towards(lo, p_lo.time, g_lo, -one, -V);
    else if (g_hi < 0)
      towards(hi, p_hi.time, g_hi, one, V);
    else
      offer(crossing(lo, g_lo, hi, g_hi));
  } else {  // an interval around lo and one around hi, apart
    if (fit_lo) towards(lo, p_lo.time, g_lo, g_lo > 0 ? -one : one, g_lo > 0 ? -V : top);
    if (fit_hi) towards(hi, p_hi.time, g_hi, g_hi < 0 ? one : -one, g_hi < 0 ? V : top);
  }
  return found;
}

// The profile of a valid, clamped input `in` (family f) that takes `duration`; false if
// there is none.
template <typename T>
inline bool fit_profile(const AxisInput<T>& in, const Family<T>& f, T duration,
                        AxisProfile<T>& out, T& vp) {
  if (!fit_duration(f, duration, vp)) return false;
  const Halves<T> h = halves(f, vp);
  build(in, h, duration - h.time, out);
  return true;
}

}  // namespace detail

// The time-optimal profile for one axis.
template <typename T>
inline AxisResult<T> time_optimal(const AxisInput<T>& input) {
  AxisResult<T> r{};
  r.fault = detail::validate(input);
  if (r.fault != AxisFault::None) {
    r.status = Status::InvalidArgument;
    return r;
  }
  const AxisInput<T> in = detail::clamped(input);
  const detail::Family<T> f = detail::family_of(in);
  detail::Candidate<T> c;
  if (!detail::fastest(f, c)) {
    r.status = Status::Infeasible;
    r.fault = AxisFault::NoProfile;
    return r;
  }
  detail::build(in, detail::halves(f, c.vp), c.cruise, r.profile);
  r.peak_velocity = c.vp;
  r.status = Status::Ok;
  return r;
}

// A profile that takes exactly `duration` seconds (at least the time-optimal one), for
// synchronising several axes. Returns Infeasible / NoProfile when this duration cannot be met
// exactly, which happens only when the axis starts or ends moving (some durations are then
// blocked: it cannot dawdle without overshooting).
//
// The time the two velocity changes take, h(vp), is concave on each side of its two kinks at
// c1 = v0 + a0|a0|/(2J) (the peak needing no change from the start) and c2 = vf, and monotone
// outside [c1, c2]; so the peaks with h(vp) <= duration form at most two intervals, one around
// each kink. On each, the distance covered in the given time, D + vp (duration - h), grows
// with vp (its slope is (a_p1 + a_p2) / (2J) plus the cruise time), so it crosses the
// distance at most once, on the side of the kink its value there points to; only that side's
// end is solved for. Among the solutions the one with the smaller peak speed is kept.
template <typename T>
inline AxisResult<T> with_duration(const AxisInput<T>& input, T duration) {
  AxisResult<T> r{};
  r.fault = detail::validate(input);
  if (r.fault == AxisFault::None && !(math::isfinite(duration) && duration >= 0))
    r.fault = AxisFault::NotFinite;
  if (r.fault != AxisFault::None) {
    r.status = Status::InvalidArgument;
    return r;
  }
  const AxisInput<T> in = detail::clamped(input);
  if (!detail::fit_profile(in, detail::family_of(in), duration, r.profile, r.peak_velocity)) {
    r.status = Status::Infeasible;
    r.fault = AxisFault::NoProfile;
    return r;
  }
  r.status = Status::Ok;
  return r;
}

}  // namespace motion
}  // namespace tendril
