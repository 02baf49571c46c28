// The time-optimal S-curve of one axis: the search over the family's peak velocities.
//
// The family (scurve_family.hpp) is evaluated at -V, V and its breakpoints. Where the changes
// fall short of the distance even at +-V, cruising at the limit is fastest; otherwise every
// piece between breakpoints across which the distance D - dp changes sign holds a candidate,
// found by Newton's method in the piece's own variable (math/roots.hpp), and pieces whose ends
// already take longer than the best found are skipped (the changes' time is concave on a
// piece). candidate_durations() lists every profile of the family, including crossings that
// dip inside a piece, for synchronisation (otg.hpp). Nothing is allocated; every loop is
// bounded.
#pragma once

#include "tendril/math/roots.hpp"
#include "tendril/motion/scurve_family.hpp"
#include "tendril/motion/scurve_input.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace motion {
namespace detail {

// One profile of the family.
template <typename T>
struct Candidate {
  T vp;      // peak velocity
  T cruise;  // s at vp
  T time;    // s in all
};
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
}  // namespace detail
}  // namespace motion
}  // namespace tendril
