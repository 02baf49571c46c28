// Second-order jets: a value with its first and second derivatives along one parameter.
//
// A motion that maps a timed parameter (an S-curve's position, velocity and acceleration)
// through a closed-form function gets the exact rates and accelerations of every output by
// evaluating that function on jets instead of numbers: forward-mode differentiation, carried
// through each operation by the chain rule. No finite differences, so no step to choose and
// nothing lost to cancellation in float. Only the operations the core's kinematics use.
#pragma once

#include "tendril/port/math.hpp"

namespace tendril {

template <typename T>
struct Jet {
  T v;   // value
  T d;   // first derivative (e.g. per second)
  T dd;  // second derivative
};

// A quantity that does not change.
template <typename T>
constexpr Jet<T> constant(T v) {
  return Jet<T>{v, 0, 0};
}

template <typename T>
constexpr Jet<T> operator+(const Jet<T>& a, const Jet<T>& b) {
  return Jet<T>{a.v + b.v, a.d + b.d, a.dd + b.dd};
}

template <typename T>
constexpr Jet<T> operator-(const Jet<T>& a, const Jet<T>& b) {
  return Jet<T>{a.v - b.v, a.d - b.d, a.dd - b.dd};
}

template <typename T>
constexpr Jet<T> operator-(const Jet<T>& a) {
  return Jet<T>{-a.v, -a.d, -a.dd};
}

template <typename T>
constexpr Jet<T> operator*(T s, const Jet<T>& a) {
  return Jet<T>{s * a.v, s * a.d, s * a.dd};
}

// (ab)' = a'b + ab',  (ab)'' = a''b + 2a'b' + ab''.
template <typename T>
constexpr Jet<T> operator*(const Jet<T>& a, const Jet<T>& b) {
  return Jet<T>{a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2 * a.d * b.d + a.v * b.dd};
}

// q = a / b:  q' = (a' - q b') / b,  q'' = (a'' - 2 q' b' - q b'') / b.
template <typename T>
inline Jet<T> operator/(const Jet<T>& a, const Jet<T>& b) {
  const T q = a.v / b.v;
  const T qd = (a.d - q * b.d) / b.v;
  return Jet<T>{q, qd, (a.dd - 2 * qd * b.d - q * b.dd) / b.v};
}

namespace math {

// s = sqrt(a):  s' = a' / (2s),  s'' = (a'' - 2 s'^2) / (2s). Undefined at a = 0 unless a does
// not change there.
template <typename T>
inline Jet<T> sqrt(const Jet<T>& a) {
  const T s = sqrt(a.v);
  if (!(s > 0)) return Jet<T>{s, 0, 0};
  const T sd = a.d / (2 * s);
  return Jet<T>{s, sd, (a.dd - 2 * sd * sd) / (2 * s)};
}

template <typename T>
inline Jet<T> sin(const Jet<T>& a) {
  const T s = sin(a.v), c = cos(a.v);
  return Jet<T>{s, c * a.d, c * a.dd - s * a.d * a.d};
}

template <typename T>
inline Jet<T> cos(const Jet<T>& a) {
  const T s = sin(a.v), c = cos(a.v);
  return Jet<T>{c, -s * a.d, -s * a.dd - c * a.d * a.d};
}

// theta = atan2(y, x):  theta' = (x y' - y x') / r2,  theta'' = (x y'' - y x'' - theta' r2') /
// r2 with r2 = x^2 + y^2 (the x'y' terms of the numerator's derivative cancel).
template <typename T>
inline Jet<T> atan2(const Jet<T>& y, const Jet<T>& x) {
  const T r2 = x.v * x.v + y.v * y.v;
  const T a = atan2(y.v, x.v);
  if (!(r2 > 0)) return Jet<T>{a, 0, 0};
  const T ad = (x.v * y.d - y.v * x.d) / r2;
  const T r2d = 2 * (x.v * x.d + y.v * y.d);
  return Jet<T>{a, ad, (x.v * y.dd - y.v * x.dd - ad * r2d) / r2};
}

}  // namespace math
}  // namespace tendril
