// The core's only door to floating-point math.
//
// avr-g++ 5.4 has no <cmath>; the host has one, but the core must not depend on it. Every
// elementary function the core uses is declared here once, for float and for double, on top of
// the compiler builtins (which resolve to libm on both targets: avr-libc's libm on the Mega,
// glibc's on the PC). On the AVR `double` is 32 bits wide, so both overloads are single
// precision there. Faster approximations, where a target needs them, replace the bodies here and
// nowhere else.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace math {

template <typename T>
constexpr T pi() {
  return static_cast<T>(3.14159265358979323846264338327950288);
}

template <typename T>
constexpr T deg_to_rad(T deg) {
  return deg * (pi<T>() / static_cast<T>(180));
}

template <typename T>
constexpr T rad_to_deg(T rad) {
  return rad * (static_cast<T>(180) / pi<T>());
}

#if defined(__AVR__)
// avr-libc implements the single-precision functions under their double names (double is
// 32 bits there); the f-suffixed symbols the builtins would call do not exist.
inline float sqrt(float x) { return __builtin_sqrt(x); }
inline float sin(float x) { return __builtin_sin(x); }
inline float cos(float x) { return __builtin_cos(x); }
inline float atan2(float y, float x) { return __builtin_atan2(y, x); }
inline float fabs(float x) { return __builtin_fabs(x); }
inline float cbrt(float x) { return __builtin_cbrt(x); }
inline float fmod(float x, float y) { return __builtin_fmod(x, y); }
#else
inline float sqrt(float x) { return __builtin_sqrtf(x); }
inline float sin(float x) { return __builtin_sinf(x); }
inline float cos(float x) { return __builtin_cosf(x); }
inline float atan2(float y, float x) { return __builtin_atan2f(y, x); }
inline float fabs(float x) { return __builtin_fabsf(x); }
inline float cbrt(float x) { return __builtin_cbrtf(x); }
inline float fmod(float x, float y) { return __builtin_fmodf(x, y); }
#endif
inline double sqrt(double x) { return __builtin_sqrt(x); }
inline double sin(double x) { return __builtin_sin(x); }
inline double cos(double x) { return __builtin_cos(x); }
inline double atan2(double y, double x) { return __builtin_atan2(y, x); }
inline double fabs(double x) { return __builtin_fabs(x); }
inline double cbrt(double x) { return __builtin_cbrt(x); }
inline double fmod(double x, double y) { return __builtin_fmod(x, y); }

// A float is finite unless its exponent bits are all ones (infinity, NaN). Tested on the bits:
// on the AVR the builtin costs two soft-float comparisons (some 90 MCU cycles).
static_assert(sizeof(float) == 4, "IEEE-754 single precision");
inline bool isfinite(float x) {
  u32 bits;
  __builtin_memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7F800000u) != 0x7F800000u;
}
inline bool isfinite(double x) { return __builtin_isfinite(x); }

template <typename T>
constexpr T square(T x) {
  return x * x;
}

template <typename T>
constexpr const T& min(const T& a, const T& b) {
  return b < a ? b : a;
}

template <typename T>
constexpr const T& max(const T& a, const T& b) {
  return a < b ? b : a;
}

template <typename T>
constexpr T clamp(T x, T lo, T hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}

// Hypotenuse without the overflow guard of std::hypot: the core's lengths are metres.
template <typename T>
inline T hypot(T a, T b) {
  return sqrt(a * a + b * b);
}

// Wraps an angle to (-pi, pi] in constant time, whatever its size; NaN for a non-finite
// angle. (A loop subtracting 2 pi never ends once 2 pi is below the angle's rounding step.)
template <typename T>
inline T wrap_angle(T a) {
  const T two_pi = static_cast<T>(2) * pi<T>();
  if (!(fabs(a) <= two_pi)) a = fmod(a, two_pi);  // now within [-2 pi, 2 pi], or NaN
  if (a > pi<T>()) {
    a -= two_pi;
  } else if (a <= -pi<T>()) {
    a += two_pi;
  }
  return a;
}

// Machine epsilon of the scalar, for tolerances that must scale with the precision in use.
template <typename T>
constexpr T epsilon();
template <>
constexpr float epsilon<float>() {
  return __FLT_EPSILON__;
}
template <>
constexpr double epsilon<double>() {
  return __DBL_EPSILON__;  // equals __FLT_EPSILON__ on the AVR, where double is 32 bits
}

}  // namespace math
}  // namespace tendril
