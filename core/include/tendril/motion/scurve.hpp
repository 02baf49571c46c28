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
// which the two changes alone cover the distance; that distance is a continuous, piecewise
// smooth function of vp, whose pieces meet where an acceleration peak reaches A or a change
// switches direction, so sampling at those breakpoints and refining sign changes finds the
// candidates. Over 2 million random problems, sampling each piece eight times more finely never
// found a shorter profile (and the LP test in tests/motion checks minimality independently). Profiles of a prescribed longer duration (to synchronise axes) use the same
// family with a cruise at |vp| <= V.
//
// Nothing is allocated; every loop is bounded.
#pragma once

#include "tendril/motion/axis_profile.hpp"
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

// The two velocity changes for a peak velocity vp, and the distance and time they take.
template <typename T>
struct Halves {
  VelocityChange<T> first;
  VelocityChange<T> second;
  T time;      // both changes, no cruise
  T distance;  // both changes, no cruise
};

template <typename T>
inline T change_distance(T v, T a, const VelocityChange<T>& c) {
  AxisState<T> s{0, v, a};
  for (usize k = 0; k < 3; ++k) s = integrate(s, c.j[k], c.t[k]);
  return s.p;
}

template <typename T>
inline Halves<T> halves(const AxisInput<T>& in, T vp) {
  const T A = in.limits.a_max, J = in.limits.j_max;
  Halves<T> h{};
  h.first = velocity_change(in.start.v, in.start.a, vp, A, J);
  h.second = velocity_change(vp, static_cast<T>(0), in.target_v, A, J);
  h.time = h.first.duration + h.second.duration;
  h.distance = change_distance(in.start.v, in.start.a, h.first) +
               change_distance(vp, static_cast<T>(0), h.second);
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
  out.integrate_knots();
}

// Sample points for the peak velocity: the ends, the breakpoints of the distance function
// inside (-V, V), and `subdivisions` points inside each piece. Returns the count.
template <typename T>
inline usize peak_samples(const AxisInput<T>& in, usize subdivisions, T (&out)[64]) {
  if (subdivisions > 7) subdivisions = 7;  // 8 points + 7 pieces x 7 fit in 64
  const T V = in.limits.v_max, A = in.limits.a_max, J = in.limits.j_max;
  const T v0 = in.start.v, a0 = in.start.a, vf = in.target_v;
  const T reach = (A * A - a0 * a0 / 2) / J;
  const T raw[8] = {-V, V, v0 + a0 * math::fabs(a0) / (2 * J), v0 + reach, v0 - reach,
                    vf, vf + A * A / J, vf - A * A / J};
  T pts[8];
  usize n = 0;
  for (usize i = 0; i < 8; ++i)
    if (raw[i] >= -V && raw[i] <= V) pts[n++] = raw[i];
  // Insertion sort of at most 8 values.
  for (usize i = 1; i < n; ++i)
    for (usize k = i; k > 0 && pts[k] < pts[k - 1]; --k) {
      const T t = pts[k];
      pts[k] = pts[k - 1];
      pts[k - 1] = t;
    }
  usize m = 0;
  for (usize i = 0; i < n; ++i) {
    if (m > 0 && pts[i] <= out[m - 1]) continue;
    if (i > 0 && m > 0) {
      const T lo = out[m - 1];
      for (usize s = 1; s <= subdivisions; ++s)
        out[m++] = lo + (pts[i] - lo) * static_cast<T>(s) / static_cast<T>(subdivisions + 1);
    }
    out[m++] = pts[i];
  }
  return m;
}

// Refines a bracketed root of f on [lo, hi] (f(lo), f(hi) of opposite signs or zero) by the
// Illinois variant of regula falsi with a bisection safeguard.
template <typename T, typename F>
inline T refine_root(F f, T lo, T flo, T hi, T fhi) {
  if (flo == 0) return lo;
  if (fhi == 0) return hi;
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    T x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = (lo + hi) / 2;
    if (it % 8 == 7) x = (lo + hi) / 2;  // guarantees progress on flat pieces
    const T fx = f(x);
    if (fx == 0) return x;
    if ((fx < 0) == (flo < 0)) {
      lo = x;
      flo = fx;
      if (side == -1) fhi /= 2;
      side = -1;
    } else {
      hi = x;
      fhi = fx;
      if (side == 1) flo /= 2;
      side = 1;
    }
    if (hi - lo <= math::epsilon<T>() * 4 * (math::fabs(lo) + math::fabs(hi) + static_cast<T>(1e-30f))) break;
  }
  return math::fabs(flo) < math::fabs(fhi) ? lo : hi;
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

}  // namespace detail

namespace detail {

// Calls visit(vp, cruise_s, time_s, halves) for every profile of the family that reaches the target:
// cruises at +-V where the changes alone fall short, and every peak velocity at which they
// cover the distance exactly. `in` must be valid and clamped.
template <typename T, typename Visit>
inline void for_each_candidate(const AxisInput<T>& in, Visit visit) {
  const T V = in.limits.v_max;
  const T dp = in.target_p - in.start.p;
  auto gap = [&](T vp) { return halves(in, vp).distance - dp; };
  auto zero_cruise = [&](T vp) {
    const Halves<T> h = halves(in, vp);
    visit(vp, static_cast<T>(0), h.time, h);
  };

  // Cruising at the velocity limit, either way.
  const Halves<T> h_hi = halves(in, V), h_lo = halves(in, -V);
  const T g_hi = h_hi.distance - dp, g_lo = h_lo.distance - dp;
  if (g_hi <= 0) visit(V, -g_hi / V, h_hi.time - g_hi / V, h_hi);
  if (g_lo >= 0) visit(-V, g_lo / V, h_lo.time + g_lo / V, h_lo);

  // No cruise: the roots of the distance gap over the peak velocity, bracketed between the
  // breakpoints (the ends -V and V are the first and last of them).
  T xs[64] = {};
  const usize n = peak_samples(in, 0, xs);
  T prev_x = xs[0], prev_g = g_lo;
  if (prev_g == 0) visit(prev_x, static_cast<T>(0), h_lo.time, h_lo);
  for (usize i = 1; i < n; ++i) {
    const T x = xs[i], g = i + 1 == n ? g_hi : gap(x);
    if (g == 0) {
      zero_cruise(x);
    } else if ((g < 0) != (prev_g < 0) && prev_g != 0) {
      zero_cruise(refine_root(gap, prev_x, prev_g, x, g));
    }
    prev_x = x;
    prev_g = g;
  }
}

// The durations of every profile of the family that reaches the target (at most 8, unsorted).
// A synchronised duration can only be blocked up to one of these (otg.hpp). Returns the count;
// 0 for invalid input.
template <typename T>
inline usize candidate_durations(const AxisInput<T>& input, T (&out)[8]) {
  if (validate(input) != AxisFault::None) return 0;
  usize n = 0;
  for_each_candidate(clamped(input), [&](T, T, T time, const Halves<T>&) {
    if (n < 8) out[n++] = time;
  });
  return n;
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
  bool found = false;
  T best_time = 0, best_vp = 0, best_cruise = 0;
  detail::Halves<T> best{};
  detail::for_each_candidate(in, [&](T vp, T cruise, T time, const detail::Halves<T>& h) {
    if (!found || time < best_time) {
      found = true;
      best_time = time;
      best_vp = vp;
      best_cruise = cruise;
      best = h;
    }
  });
  if (!found) {  // cannot happen for valid input: the gap is continuous and changes sign
    r.status = Status::Infeasible;
    r.fault = AxisFault::NoProfile;
    return r;
  }
  detail::build(in, best, best_cruise, r.profile);
  r.peak_velocity = best_vp;
  r.status = Status::Ok;
  return r;
}

namespace detail {

template <typename T>
inline T halves_time(const AxisInput<T>& in, T vp) {
  const T A = in.limits.a_max, J = in.limits.j_max;
  return velocity_change(in.start.v, in.start.a, vp, A, J).duration +
         velocity_change(vp, static_cast<T>(0), in.target_v, A, J).duration;
}

}  // namespace detail

// A profile that takes exactly `duration` seconds (at least the time-optimal one), for
// synchronising several axes. Returns Infeasible / NoProfile when this duration cannot be met
// exactly, which happens only when the axis starts or ends moving (some durations are then
// blocked: it cannot dawdle without overshooting).
//
// The time the two velocity changes take, h(vp), is concave on each side of its two kinks at
// c1 = v0 + a0|a0|/(2J) (the peak needing no change from the start) and c2 = vf, and monotone
// outside [c1, c2]; so the peaks with h(vp) <= duration form at most two intervals, found by
// bisection. On each, the distance covered in the given time grows with vp, so the gap changes
// sign at most once. Among the solutions the one with the smaller peak speed is kept.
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
  const T V = in.limits.v_max, J = in.limits.j_max;
  const T dp = in.target_p - in.start.p;
  auto spare = [&](T vp) { return detail::halves_time(in, vp) - duration; };
  auto gap = [&](T vp) {
    const detail::Halves<T> h = detail::halves(in, vp);
    const T cruise = duration - h.time;
    return h.distance + vp * (cruise > 0 ? cruise : static_cast<T>(0)) - dp;
  };

  const T c1 = math::clamp(in.start.v + in.start.a * math::fabs(in.start.a) / (2 * J), -V, V);
  const T c2 = in.target_v;
  const T lo = math::min(c1, c2), hi = math::max(c1, c2);
  const T s_lo = spare(lo), s_hi = spare(hi);

  // Valid intervals [x0, x1] (around lo) and [x2, x3] (around hi).
  T x0 = lo, x1 = lo, x2 = hi, x3 = hi;
  if (s_lo <= 0) {
    const T s_v = spare(-V);
    x0 = s_v <= 0 ? -V : detail::refine_root(spare, -V, s_v, lo, s_lo);
  }
  if (s_hi <= 0) {
    const T s_v = spare(V);
    x3 = s_v <= 0 ? V : detail::refine_root(spare, hi, s_hi, V, s_v);
  }
  if (hi > lo) {
    // h is largest on [lo, hi] where the two changes' slopes cancel: dh/dvp = 1/|a_p1| -
    // 1/|a_p2| (each |a_p| the change's peak acceleration, or A when it holds there), i.e.
    // where the unclamped peaks are equal: J (vp - v0) +- a0^2 / 2 = J (vf - vp).
    const T a0_term = in.start.a * in.start.a / (2 * J);
    const T m_raw = c1 <= c2 ? (in.start.v + in.target_v - a0_term) / 2
                             : (in.start.v + in.target_v + a0_term) / 2;
    const T m = math::clamp(m_raw, lo, hi), s_m = spare(m);
    if (s_m <= 0) {
      x1 = x2 = m;  // one interval [x0, x3]
    } else {
      if (s_lo <= 0) x1 = detail::refine_root(spare, lo, s_lo, m, s_m);
      if (s_hi <= 0) x2 = detail::refine_root(spare, m, s_m, hi, s_hi);
    }
  }

  bool found = false;
  T best_vp = 0;
  auto search = [&](T a, T b) {
    const T ga = gap(a), gb = gap(b);
    T vp;
    if (ga == 0) {
      vp = a;
    } else if (gb == 0) {
      vp = b;
    } else if ((ga < 0) != (gb < 0)) {
      vp = detail::refine_root(gap, a, ga, b, gb);
    } else {
      return;
    }
    if (!found || math::fabs(vp) < math::fabs(best_vp)) {
      found = true;
      best_vp = vp;
    }
  };
  if (s_lo <= 0) search(x0, x1);
  if (s_hi <= 0) search(x2, x3);
  if (!found) {
    r.status = Status::Infeasible;
    r.fault = AxisFault::NoProfile;
    return r;
  }
  const detail::Halves<T> h = detail::halves(in, best_vp);
  detail::build(in, h, duration - h.time, r.profile);
  r.peak_velocity = best_vp;
  r.status = Status::Ok;
  return r;
}

}  // namespace motion
}  // namespace tendril
