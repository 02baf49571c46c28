// Faster sine/cosine pairs and arctangents in single precision, for the kinematics the Mega's
// control cycle runs.
//
// avr-libc's sin and cos cost about 1 790 cycles each and atan2 2 930 (measured on the
// simulated ATmega2560; a float multiply is about 150, an add 110, a divide 500). The control
// cycle calls them a dozen times. A polynomial of float-level accuracy written in C costs as
// much as avr-libc's hand-written ones (measured), so these trade flash for operations: a
// table, and two terms of a Taylor series about the nearest entry.
//
//   fast_sincos(x)    x = n pi/256 + h with |h| <= pi/512 (pi/256 split in two, Cody and Waite:
//                     n pi/256 is exact for |n| < 2^12, |x| < 50 rad); sin and cos of n pi/256
//                     from one table of 129 sines (a quarter turn, 516 bytes of flash; the
//                     other quarters by symmetry), then
//                       sin(a + h) = s + h (c - h s / 2),  cos(a + h) = c - h (s + h c / 2)
//                     (error h^3/6 < 4e-8); 2 830 cycles for both, against 3 580.
//   fast_atan2(y, x)  one division, t = min/max of |x| and |y| in [0, 1]; atan t about the
//                     nearest of 65 points t_k = k/64 from a table of atan t_k, its first
//                     derivative and half its second (780 bytes), a + h (d + h e) with
//                     |h| <= 1/128 (error below 1.7e-7); then the octant. 2 320 cycles,
//                     against 2 930.
//
// Against double-precision libm the float results are within 1.5e-7 (sincos, absolute) and
// 3.5e-7 rad (atan2), what float rounding gives (tests/core/fast_math_test.cpp sweeps both).
// The double overloads are libm itself, so double-precision code keeps its results bit for bit;
// on the host the float overloads run the same tables as the Mega, so float tests see what the
// firmware computes. The tables live in program memory on the AVR (read with lpm, as the
// protocol's texts are), in .progmem.data below 64 KiB.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace math {

template <typename T>
struct SinCos {
  T s;
  T c;
};

namespace detail {

// sin(k pi/256), k = 0 ... 128 (float-rounded).
struct SinTable {
  float v[129];
};
inline const SinTable& sin_table() {
  static const SinTable t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_sin_table")))
#endif
      = {{
          0.000000000e+00f, 1.227153838e-02f, 2.454122901e-02f, 3.680722415e-02f, 4.906767607e-02f,
          6.132073700e-02f, 7.356456667e-02f, 8.579730988e-02f, 9.801714122e-02f, 1.102222055e-01f,
          1.224106774e-01f, 1.345807016e-01f, 1.467304677e-01f, 1.588581502e-01f, 1.709618866e-01f,
          1.830398887e-01f, 1.950903237e-01f, 2.071113735e-01f, 2.191012353e-01f, 2.310581058e-01f,
          2.429801822e-01f, 2.548656464e-01f, 2.667127550e-01f, 2.785196900e-01f, 2.902846634e-01f,
          3.020059466e-01f, 3.136817515e-01f, 3.253102899e-01f, 3.368898630e-01f, 3.484186828e-01f,
          3.598950505e-01f, 3.713172078e-01f, 3.826834261e-01f, 3.939920366e-01f, 4.052413106e-01f,
          4.164295495e-01f, 4.275550842e-01f, 4.386162460e-01f, 4.496113360e-01f, 4.605387151e-01f,
          4.713967443e-01f, 4.821837842e-01f, 4.928981960e-01f, 5.035383701e-01f, 5.141027570e-01f,
          5.245896578e-01f, 5.349976420e-01f, 5.453249812e-01f, 5.555702448e-01f, 5.657318234e-01f,
          5.758081675e-01f, 5.857978463e-01f, 5.956993103e-01f, 6.055110693e-01f, 6.152315736e-01f,
          6.248595119e-01f, 6.343932748e-01f, 6.438315511e-01f, 6.531728506e-01f, 6.624158025e-01f,
          6.715589762e-01f, 6.806010008e-01f, 6.895405650e-01f, 6.983762383e-01f, 7.071067691e-01f,
          7.157308459e-01f, 7.242470980e-01f, 7.326542735e-01f, 7.409511209e-01f, 7.491363883e-01f,
          7.572088242e-01f, 7.651672363e-01f, 7.730104327e-01f, 7.807372212e-01f, 7.883464098e-01f,
          7.958369255e-01f, 8.032075167e-01f, 8.104571700e-01f, 8.175848126e-01f, 8.245893121e-01f,
          8.314695954e-01f, 8.382247090e-01f, 8.448535800e-01f, 8.513551950e-01f, 8.577286005e-01f,
          8.639728427e-01f, 8.700869679e-01f, 8.760700822e-01f, 8.819212914e-01f, 8.876396418e-01f,
          8.932242990e-01f, 8.986744881e-01f, 9.039893150e-01f, 9.091680050e-01f, 9.142097831e-01f,
          9.191138744e-01f, 9.238795042e-01f, 9.285060763e-01f, 9.329928160e-01f, 9.373390079e-01f,
          9.415440559e-01f, 9.456073046e-01f, 9.495281577e-01f, 9.533060193e-01f, 9.569403529e-01f,
          9.604305029e-01f, 9.637760520e-01f, 9.669764638e-01f, 9.700312614e-01f, 9.729399681e-01f,
          9.757021070e-01f, 9.783173800e-01f, 9.807852507e-01f, 9.831054807e-01f, 9.852776527e-01f,
          9.873014092e-01f, 9.891765118e-01f, 9.909026623e-01f, 9.924795628e-01f, 9.939069748e-01f,
          9.951847196e-01f, 9.963126183e-01f, 9.972904325e-01f, 9.981181026e-01f, 9.987954497e-01f,
          9.993223548e-01f, 9.996988177e-01f, 9.999247193e-01f, 1.000000000e+00f,
      }};
  return t;
}

// atan t_k, 1/(1 + t_k^2) and -t_k/(1 + t_k^2)^2 (half the second derivative) at t_k = k/64.
struct AtanPoint {
  float a, d, e;
};
struct AtanTable {
  AtanPoint p[65];
};
inline const AtanTable& atan_table() {
  static const AtanTable t
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_atan_table")))
#endif
      = {{
          {0.000000000e+00f, 1.000000000e+00f, -0.000000000e+00f},
          {1.562372874e-02f, 9.997559190e-01f, -1.561737340e-02f},
          {3.123983368e-02f, 9.990243912e-01f, -3.118905425e-02f},
          {4.684071243e-02f, 9.978075624e-01f, -4.666968435e-02f},
          {6.241881102e-02f, 9.961089492e-01f, -6.201456487e-02f},
          {7.796663046e-02f, 9.939334989e-01f, -7.717998326e-02f},
          {9.347677976e-02f, 9.912875295e-01f, -9.212352335e-02f},
          {1.089419574e-01f, 9.881785512e-01f, -1.068043411e-01f},
          {1.243549958e-01f, 9.846153855e-01f, -1.211834326e-01f},
          {1.397088766e-01f, 9.806081057e-01f, -1.352239102e-01f},
          {1.549967378e-01f, 9.761677980e-01f, -1.488911808e-01f},
          {1.702119261e-01f, 9.713066220e-01f, -1.621531546e-01f},
          {1.853479445e-01f, 9.660377502e-01f, -1.749804169e-01f},
          {2.003985494e-01f, 9.603751302e-01f, -1.873463392e-01f},
          {2.153577060e-01f, 9.543336630e-01f, -1.992271543e-01f},
          {2.302195877e-01f, 9.479287267e-01f, -2.106020749e-01f},
          {2.449786663e-01f, 9.411764741e-01f, -2.214532942e-01f},
          {2.596296370e-01f, 9.340934753e-01f, -2.317659557e-01f},
          {2.741674483e-01f, 9.266968369e-01f, -2.415282279e-01f},
          {2.885873616e-01f, 9.190037847e-01f, -2.507311404e-01f},
          {3.028848767e-01f, 9.110320210e-01f, -2.593685389e-01f},
          {3.170557618e-01f, 9.027991891e-01f, -2.674371004e-01f},
          {3.310960829e-01f, 8.943231702e-01f, -2.749360204e-01f},
          {3.450021744e-01f, 8.856216073e-01f, -2.818670273e-01f},
          {3.587706685e-01f, 8.767123222e-01f, -2.882342041e-01f},
          {3.723984361e-01f, 8.676127791e-01f, -2.940437198e-01f},
          {3.858826756e-01f, 8.583403230e-01f, -2.993039191e-01f},
          {3.992207646e-01f, 8.489119411e-01f, -3.040248156e-01f},
          {4.124104381e-01f, 8.393442631e-01f, -3.082182109e-01f},
          {4.254496396e-01f, 8.296536207e-01f, -3.118973374e-01f},
          {4.383365512e-01f, 8.198558688e-01f, -3.150767088e-01f},
          {4.510696530e-01f, 8.099663854e-01f, -3.177720606e-01f},
          {4.636476040e-01f, 8.000000119e-01f, -3.199999928e-01f},
          {4.760693312e-01f, 7.899710536e-01f, -3.217779994e-01f},
          {4.883339405e-01f, 7.798933983e-01f, -3.231241405e-01f},
          {5.004408360e-01f, 7.697800994e-01f, -3.240570426e-01f},
          {5.123894811e-01f, 7.596439123e-01f, -3.245956302e-01f},
          {5.241796374e-01f, 7.494968176e-01f, -3.247590959e-01f},
          {5.358112454e-01f, 7.393501997e-01f, -3.245667219e-01f},
          {5.472843647e-01f, 7.292149067e-01f, -3.240377903e-01f},
          {5.585992932e-01f, 7.191011310e-01f, -3.231915236e-01f},
          {5.697564483e-01f, 7.090185285e-01f, -3.220468462e-01f},
          {5.807563663e-01f, 6.989760995e-01f, -3.206224740e-01f},
          {5.915997028e-01f, 6.889823675e-01f, -3.189368248e-01f},
          {6.022873521e-01f, 6.790450811e-01f, -3.170077801e-01f},
          {6.128202081e-01f, 6.691716909e-01f, -3.148528934e-01f},
          {6.231993437e-01f, 6.593689919e-01f, -3.124890924e-01f},
          {6.334258914e-01f, 6.496431231e-01f, -3.099328279e-01f},
          {6.435011029e-01f, 6.399999857e-01f, -3.072000146e-01f},
          {6.534263492e-01f, 6.304448247e-01f, -3.043058217e-01f},
          {6.632030010e-01f, 6.209824085e-01f, -3.012649715e-01f},
          {6.728325486e-01f, 6.116171479e-01f, -2.980914414e-01f},
          {6.823165417e-01f, 6.023529172e-01f, -2.947986126e-01f},
          {6.916566491e-01f, 5.931933522e-01f, -2.913992405e-01f},
          {7.008544207e-01f, 5.841414928e-01f, -2.879054248e-01f},
          {7.099116445e-01f, 5.752001405e-01f, -2.843286693e-01f},
          {7.188299894e-01f, 5.663716793e-01f, -2.806797624e-01f},
          {7.276113033e-01f, 5.576582551e-01f, -2.769690156e-01f},
          {7.362574339e-01f, 5.490616560e-01f, -2.732060254e-01f},
          {7.447701097e-01f, 5.405833721e-01f, -2.693998516e-01f},
          {7.531512976e-01f, 5.322245359e-01f, -2.655590177e-01f},
          {7.614027858e-01f, 5.239861608e-01f, -2.616914511e-01f},
          {7.695264816e-01f, 5.158690214e-01f, -2.578045726e-01f},
          {7.775242925e-01f, 5.078735352e-01f, -2.539052665e-01f},
          {7.853981853e-01f, 5.000000000e-01f, -2.500000000e-01f},
      }};
  return t;
}

// A float from a table: program memory on the AVR (lpm), a plain load elsewhere.
inline float table_float(const float* p) {
#if defined(__AVR__)
  u32 bits;
  __asm__("lpm %A0, Z+\n\tlpm %B0, Z+\n\tlpm %C0, Z+\n\tlpm %D0, Z" : "=r"(bits), "+z"(p));
  float f;
  __builtin_memcpy(&f, &bits, 4);
  return f;
#else
  return *p;
#endif
}

constexpr float k_256_over_pi = 81.4873308631f;
constexpr float k_pi_256_hi = 0.012271881103515625f;  // 3217 / 2^18
constexpr float k_pi_256_lo = -3.480043050e-08f;      // pi/256 - k_pi_256_hi
constexpr float k_pi_2 = 1.57079632679f;
constexpr float k_pi = 3.14159265359f;

}  // namespace detail

// sin x and cos x together (x in rad; full accuracy for |x| < 50, NaN for a non-finite x).
inline SinCos<float> fast_sincos(float x) {
  if (!isfinite(x)) return SinCos<float>{x - x, x - x};
  const float u = x * detail::k_256_over_pi;
  const i32 n = static_cast<i32>(u < 0 ? u - 0.5f : u + 0.5f);
  const float fn = static_cast<float>(n);
  const float h = (x - fn * detail::k_pi_256_hi) - fn * detail::k_pi_256_lo;
  const u8 i = static_cast<u8>(n & 127);       // within the quarter turn
  const u8 q = static_cast<u8>((n >> 7) & 3);  // the quarter (two's complement keeps n = 128 q + i)
  const float* t = detail::sin_table().v;
  const float s0 = detail::table_float(t + i), c0 = detail::table_float(t + (128 - i));
  const float hh = 0.5f * h;
  const float s = s0 + h * (c0 - hh * s0);
  const float c = c0 - h * (s0 + hh * c0);
  switch (q) {
    case 0:
      return SinCos<float>{s, c};
    case 1:
      return SinCos<float>{c, -s};
    case 2:
      return SinCos<float>{-s, -c};
    default:
      return SinCos<float>{-c, s};
  }
}

inline SinCos<double> fast_sincos(double x) {
  return SinCos<double>{sin(x), cos(x)};
}

// The angle of (x, y) in [-pi, pi] (rad), as atan2; signed zeros are not told apart (y = -0
// counts as +0: (-0, -1) gives pi), (0, 0) gives 0; NaN in, NaN out.
inline float fast_atan2(float y, float x) {
  if (!(y == y) || !(x == x)) return x + y;
  const float ax = fabs(x), ay = fabs(y);
  const bool swap = ay > ax;
  const float hi = swap ? ay : ax, lo = swap ? ax : ay;
  if (hi == 0) return x < 0 ? detail::k_pi : 0.0f;
  const float t = lo / hi;  // [0, 1]
  const u8 k = static_cast<u8>(t * 64.0f + 0.5f);
  const float h = t - static_cast<float>(k) * (1.0f / 64.0f);
  const float* p = &detail::atan_table().p[k].a;
  float a =
      detail::table_float(p) + h * (detail::table_float(p + 1) + h * detail::table_float(p + 2));
  if (swap) a = detail::k_pi_2 - a;  // the angle from the y axis
  if (x < 0) a = detail::k_pi - a;
  return y < 0 ? -a : a;
}

inline double fast_atan2(double y, double x) {
  return atan2(y, x);
}

}  // namespace math
}  // namespace tendril
