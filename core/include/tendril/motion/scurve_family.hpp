// The S-curve family of one axis in closed form: the time and distance of its two velocity
// changes as functions of the peak velocity vp, with their derivatives.
//
// The first change goes from (v0, a0) to (vp, 0) and the second from (vp, 0) to (vf, 0)
// (velocity_change.hpp). Each is the tail of a change that starts at rest acceleration: the
// first one, continued back (or forward) in time to where its acceleration is zero, starts at
// vv = v0 - s a0^2 / (2J) with s the sign of its peak, and such a change from rest
// acceleration by dv is symmetric in time, so it covers (v_start + v_end) / 2 times its
// duration. With d = |dv| (the first change: d = s (vp - v0) + a0^2 / (2J)),
//
//   duration  T(d) = 2 sqrt(d / J)       peak acceleration sqrt(J d)   if d <= A^2 / J,
//                    d / A + A / J       A (held)                      otherwise,
//
// and the first change is T(d) less the part before the start, tau = s a0 / J, whose distance
// is vv tau + a0^3 / (6 J^2). So on each piece between the breakpoints (where a change starts
// holding at A, or switches direction at c1 = v0 + a0|a0|/(2J) or at vf) the time h(vp) and
// distance D(vp) are polynomials in vp and in the square roots of the d's. Their slopes are
// h' = s / a_p1 + s2 / a_p2 (a_p the changes' peak accelerations, s2 the sign of vp - vf) and
// D' = vp h' + (a_p1 + a_p2) / (2J): infinite only where a peak acceleration is zero, at c1
// (on one side, both when a0 = 0) and at vf. Units are the axis's own.
#pragma once

#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/velocity_change.hpp"
#include "tendril/port/math.hpp"

namespace tendril {
namespace motion {
namespace detail {

template <typename T>
struct Family {
  T v0, a0, vf;  // start velocity and acceleration, target velocity
  T dp;          // distance to go
  T p_scale;     // |p0| + |pf|: the positions' own rounding is eps times this
  T V, A, J;     // limits
  T inv_a, inv_j;  // 1 / A, 1 / J (s^2 / m, s^3 / m per unit)
  T hold_dv;       // A^2 / J: a change from rest acceleration by more than this holds at A
  T ramp_dv;       // a0^2 / (2J): velocity gained ramping a0 to zero
  T c1;            // v0 + a0|a0| / (2J): the peak that needs no first change
  T tail;          // a0^3 / (6 J^2): distance term of the part before the start
  T a_over_j;      // A / J: ramp time from zero to A (s)

  // Start velocity of the first change, continued back to zero acceleration, and the time
  // before the start at which it is there, for a first change of sign s.
  T rest_velocity(T s) const { return v0 - s * ramp_dv; }
};

// Both changes at one peak velocity.
template <typename T>
struct FamilyPoint {
  T time;   // h: both changes, no cruise (s)
  T dist;   // D: distance both changes cover
  T slope;  // h' = dh/dvp (s per unit of velocity)
  T peaks;  // (a_p1 + a_p2) / (2J), so that D' = vp h' + peaks and, with a cruise filling a
            // duration T, d/dvp [D + vp (T - h)] = peaks + T - h
};

// The family of a valid, clamped input (scurve.hpp): start (p0, v0, a0), target (pf, vf),
// limits V, A, J.
template <typename T>
inline Family<T> family(const AxisState<T>& start, T pf, T vf, const AxisLimits<T>& l) {
  Family<T> f{};
  const T v0 = start.v, a0 = start.a;
  f.v0 = v0;
  f.a0 = a0;
  f.vf = vf;
  f.dp = pf - start.p;
  f.p_scale = math::fabs(start.p) + math::fabs(pf);
  f.V = l.v_max;
  f.A = l.a_max;
  f.J = l.j_max;
  f.inv_a = 1 / f.A;
  f.inv_j = 1 / f.J;
  f.hold_dv = f.A * f.A * f.inv_j;
  f.ramp_dv = a0 * a0 * f.inv_j / 2;
  f.c1 = v0 + (a0 < 0 ? -f.ramp_dv : f.ramp_dv);
  f.tail = a0 * f.ramp_dv * f.inv_j / 3;
  f.a_over_j = f.A * f.inv_j;
  return f;
}

// One change from rest acceleration by d >= 0: its duration and peak acceleration.
template <typename T>
inline void rest_change(const Family<T>& f, T d, T& duration, T& peak) {
  if (d <= f.hold_dv) {
    peak = math::sqrt(f.J * d);
    duration = 2 * peak * f.inv_j;
  } else {
    peak = f.A;
    duration = d * f.inv_a + f.a_over_j;
  }
}

// The first change's d at peak velocity x, for its sign s1 (that of x - c1). It is at least
// what ramping a0 to zero takes when that is on the way (s1 a0 > 0), a0^2 / J, and at least
// zero: below that only by rounding of x - v0 next to c1, which would put the peak below a0.
template <typename T>
inline T first_dv(const Family<T>& f, T x, T s1) {
  const T d = s1 * (x - f.v0) + f.ramp_dv;
  const T least = s1 * f.a0 > 0 ? 2 * f.ramp_dv : static_cast<T>(0);
  return d > least ? d : least;
}

// Time and distance of both changes at peak velocity x, with the slopes.
template <typename T>
inline FamilyPoint<T> at(const Family<T>& f, T x) {
  const T s1 = x >= f.c1 ? static_cast<T>(1) : static_cast<T>(-1);
  T t1, p1;
  rest_change(f, first_dv(f, x, s1), t1, p1);
  const T s2 = x >= f.vf ? static_cast<T>(1) : static_cast<T>(-1);
  T t2, p2;
  rest_change(f, s2 * (x - f.vf), t2, p2);
  const T tau = s1 * f.a0 * f.inv_j;
  const T vv = f.rest_velocity(s1);
  FamilyPoint<T> r;
  r.time = t1 - tau + t2;
  r.dist = (vv + x) / 2 * t1 - vv * tau - f.tail + (x + f.vf) / 2 * t2;
  r.slope = s1 / p1 + s2 / p2;
  r.peaks = (p1 + p2) * f.inv_j / 2;
  return r;
}

// Time of both changes at peak velocity x, and its slope.
template <typename T>
inline T time_at(const Family<T>& f, T x, T& slope) {
  const T s1 = x >= f.c1 ? static_cast<T>(1) : static_cast<T>(-1);
  T t1, p1;
  rest_change(f, first_dv(f, x, s1), t1, p1);
  const T s2 = x >= f.vf ? static_cast<T>(1) : static_cast<T>(-1);
  T t2, p2;
  rest_change(f, s2 * (x - f.vf), t2, p2);
  slope = s1 / p1 + s2 / p2;
  return t1 - s1 * f.a0 * f.inv_j + t2;
}

// The phases of a change from acceleration a_s by d (in the frame of its peak's sign s, from
// rest acceleration), as velocity_change() gives them but with the pattern decided here, so
// that a profile built from them covers exactly the distance at() computes.
template <typename T>
inline VelocityChange<T> phases(const Family<T>& f, T d, T s, T a_s) {
  VelocityChange<T> c;
  T peak = f.A, hold = 0;
  if (d <= f.hold_dv)
    peak = math::sqrt(f.J * d);
  else
    hold = (d - f.hold_dv) * f.inv_a;
  T up = (peak - s * a_s) * f.inv_j;
  if (up < 0) {  // rounding where a_s is the peak: ramp down from a_s itself, to end at zero
    up = 0;
    peak = s * a_s;
  }
  c.t[0] = up;
  c.t[1] = hold;
  c.t[2] = peak * f.inv_j;
  c.j[0] = s * f.J;
  c.j[1] = 0;
  c.j[2] = -s * f.J;
  c.duration = c.t[0] + c.t[1] + c.t[2];
  return c;
}

// The first change, (v0, a0) -> (x, 0), and the second, (x, 0) -> (vf, 0).
template <typename T>
inline VelocityChange<T> first_change(const Family<T>& f, T x) {
  const T s1 = x >= f.c1 ? static_cast<T>(1) : static_cast<T>(-1);
  return phases(f, first_dv(f, x, s1), s1, f.a0);
}
template <typename T>
inline VelocityChange<T> second_change(const Family<T>& f, T x) {
  const T s2 = x >= f.vf ? static_cast<T>(1) : static_cast<T>(-1);
  return phases(f, s2 * (x - f.vf), -s2, static_cast<T>(0));
}

// A change of variable x = e + dir * y^2 (or x = e + dir * y where the end e is smooth) that
// makes a function with a square-root end at e smooth in y: near such an end a peak
// acceleration grows like the square root of the distance from it.
template <typename T>
struct EndMap {
  T e;
  T dir;      // +1: x >= e, -1: x <= e
  bool root;  // x = e + dir y^2
  T x_far;    // the other end of the piece, to clamp onto

  T y_of(T x) const {
    const T d = dir * (x - e);
    return root ? math::sqrt(d > 0 ? d : static_cast<T>(0)) : d;
  }
  T x_of(T y) const {
    T x = e + dir * (root ? y * y : y);
    if (dir > 0 ? x > x_far : x < x_far) x = x_far;
    return x;
  }
  T dx_dy(T y) const { return dir * (root ? 2 * y : static_cast<T>(1)); }
};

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
// Whether the family has a square-root end at breakpoint x on side dir (+1: right of x): a
// peak acceleration is zero there. At vf on both sides; at c1 on the side where the first
// change starts by undoing a0 (both when a0 = 0).
template <typename T>
inline bool root_end(const Family<T>& f, T x, T dir) {
  if (x == f.vf) return true;
  if (x == f.c1) return dir > 0 ? !(f.a0 > 0) : !(f.a0 < 0);
  return false;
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
inline void build(const AxisState<T>& start, const Halves<T>& h, T cruise, AxisProfile<T>& out) {
  for (usize k = 0; k < 3; ++k) {
    out.t[k] = h.first.t[k];
    out.j[k] = h.first.j[k];
    out.t[4 + k] = h.second.t[k];
    out.j[4 + k] = h.second.j[k];
  }
  out.t[3] = cruise > 0 ? cruise : static_cast<T>(0);
  out.j[3] = 0;
  out.knot[0] = start;
  out.duration = 0;
  for (usize k = 0; k < AxisProfile<T>::k_phases; ++k) {
    out.knot[k + 1] = integrate(out.knot[k], out.j[k], out.t[k]);
    out.duration += out.t[k];
    // The first change ends at zero acceleration; its rounding would grow over a long cruise.
    if (k == 2) out.knot[3].a = 0;
  }
}
}  // namespace detail
}  // namespace motion
}  // namespace tendril
