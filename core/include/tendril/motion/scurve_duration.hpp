// An S-curve of one axis that takes a prescribed duration, for synchronising several axes.
//
// The peaks whose two changes fit into the duration T form at most two intervals, one around
// each kink of the changes' time h (c1 and vf); on each, the distance covered with the rest of
// T spent cruising, D + vp (T - h), grows with vp, with slope (a_p1 + a_p2) / (2J) + T - h.
// Its value at a kink tells on which side the crossing is; that side's interval end is solved
// for on h and then the crossing, both by Newton's method (math/roots.hpp). Nothing is
// allocated; every loop is bounded.
#pragma once

#include "tendril/math/roots.hpp"
#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/scurve_family.hpp"
#include "tendril/motion/scurve_input.hpp"
#include "tendril/port/math.hpp"

namespace tendril {
namespace motion {
namespace detail {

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
  build(in.start, h, duration - h.time, out);
  return true;
}
}  // namespace detail
}  // namespace motion
}  // namespace tendril
