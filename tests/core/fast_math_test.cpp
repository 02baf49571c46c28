// The integer-core sine/cosine and arctangent of math/fast_math.hpp against libm in double
// precision: the tables against their definitions, dense and seeded sweeps (sincos over every
// float exponent, atan2 around the circle and over wide scales), the quadrant and octant
// boundaries, symmetry, small arguments, special values, and the double overloads being libm
// exactly. The host runs the same integer code as the ATmega2560, so these are the firmware's
// numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "support/sweep.hpp"
#include "tendril/math/fast_math.hpp"

namespace tendril {
namespace {

// Float rounding of the result alone is up to 3.0e-8 for sin and cos (half an ulp below 1) and
// 1.2e-7 rad for an angle near pi; the fixed-point work adds a few 1e-9.
constexpr double k_sincos_tol = 4e-8;   // absolute
constexpr double k_atan2_tol = 1.3e-7;  // rad

float from_bits(u32 b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
u32 bits_of(float f) {
  u32 b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

double sincos_error(float x) {
  const math::SinCos<float> r = math::fast_sincos(x);
  const double xd = static_cast<double>(x);
  return std::max(std::fabs(r.s - std::sin(xd)), std::fabs(r.c - std::cos(xd)));
}

double atan2_error(float y, float x) {
  const double want = std::atan2(static_cast<double>(y), static_cast<double>(x));
  // +pi and -pi are the same direction: compare on the circle.
  return std::fabs(std::remainder(math::fast_atan2(y, x) - want, 2 * M_PI));
}

void expect_sincos(float x) {
  const math::SinCos<float> r = math::fast_sincos(x);
  const double xd = static_cast<double>(x);
  EXPECT_NEAR(r.s, std::sin(xd), k_sincos_tol) << "sin of " << x;
  EXPECT_NEAR(r.c, std::cos(xd), k_sincos_tol) << "cos of " << x;
}

void expect_atan2(float y, float x) {
  EXPECT_LT(atan2_error(y, x), k_atan2_tol)
      << "atan2(" << y << ", " << x << ") = " << math::fast_atan2(y, x) << ", libm "
      << std::atan2(static_cast<double>(y), static_cast<double>(x));
}

TEST(FastMath, TablesMatchTheirDefinitions) {
  const long double pi = std::acos(-1.0L);
  for (int k = 0; k <= 128; ++k) {
    const i32 v = static_cast<i32>(math::detail::pgm_u32(math::detail::sin_table().v + k));
    EXPECT_EQ(v, std::llround(std::sin(pi * k / 256) * 1073741824.0L)) << "sin entry " << k;
  }
  for (int k = 0; k <= 64; ++k) {
    const long double t = k / 64.0L, w = 1 + t * t;
    const math::detail::AtanPoint* p = math::detail::atan_table().p + k;
    EXPECT_EQ(math::detail::pgm_u32(&p->a), std::llround(std::atan(t) * 4294967296.0L)) << k;
    EXPECT_EQ(math::detail::pgm_u32(&p->d), std::llround(2147483648.0L / w)) << k;
    EXPECT_EQ(math::detail::pgm_u16(&p->e), std::llround(t / (w * w) * 65536)) << k;
    EXPECT_EQ(math::detail::pgm_i16(&p->f), std::llround((3 * t * t - 1) / (3 * w * w * w) * 65536))
        << k;
  }
  for (int j = 0; j <= 128; ++j) {
    const long long want = std::min(65535LL, std::llround(65536.0L / (1 + j / 128.0L)));
    EXPECT_EQ(math::detail::pgm_u16(math::detail::recip_table().v + j), want) << "reciprocal " << j;
  }
  // The copies of 1/pi's bits are one string shifted by 0 to 7 bits ...
  const math::detail::InvPiBits& bits = math::detail::inv_pi_bits();
  for (int r = 1; r < 8; ++r) {
    for (int k = 0; k + 1 < 24; ++k) {
      EXPECT_EQ(bits.b[r][k], static_cast<u8>((bits.b[0][k] << r) | (bits.b[0][k + 1] >> (8 - r))))
          << "copy " << r << " byte " << k;
    }
  }
  // ... whose 56-bit windows are floor(2^(e + 32)/pi) mod 2^56 (checked where long double holds
  // the integer exactly; the sweeps over every exponent below check the rest through sin).
  for (int e = -12; e <= 20; ++e) {
    const int j0 = e + 12;
    const u8* w = math::detail::inv_pi_bits().b[j0 & 7] + (j0 >> 3);
    const u64 window =
        (static_cast<u64>(math::detail::pgm_u24_be(w)) << 32) | math::detail::pgm_u32_be(w + 3);
    const u64 want = static_cast<u64>(std::floor(std::ldexp(1.0L, e + 32) / pi));
    EXPECT_EQ(window, want & ((u64{1} << 56) - 1)) << "window for exponent " << e;
  }
}

TEST(FastMath, SinCosDenseSweepWithinFloatAccuracy) {
  // Every 50th float-spaced step of 1e-6 over [-50, 50] rad, and seeded random angles.
  double worst = 0;
  for (long i = -50000000; i <= 50000000; i += 49) worst = std::max(worst, sincos_error(i * 1e-6f));
  std::mt19937 rng(test::sweep_seed());
  std::uniform_real_distribution<float> joint(-4.0f, 4.0f), wide(-50.0f, 50.0f);
  const long n = test::sweep_count(200000);
  for (long i = 0; i < n; ++i)
    worst = std::max(worst, sincos_error(i % 4 == 0 ? wide(rng) : joint(rng)));
  EXPECT_LT(worst, k_sincos_tol);
  // The error is that of float rounding, not far from libm's own float sin and cos.
  EXPECT_GT(worst, 2.5e-8);
}

TEST(FastMath, SinCosOfEveryExponent) {
  // The reduction is exact for every finite float: random mantissas at every exponent, from the
  // subnormals to 3.4e38 (glibc's double sin and cos reduce huge arguments exactly too).
  std::mt19937 rng(test::sweep_seed() + 3);
  const long per = test::sweep_count(200000) / 100;
  for (u32 ex = 0; ex < 255; ++ex) {
    double worst = 0, norm = 0;
    for (long i = 0; i < per; ++i) {
      const float x = from_bits((rng() & 0x807FFFFFu) | (ex << 23));
      worst = std::max(worst, sincos_error(x));
      const math::SinCos<float> r = math::fast_sincos(x);
      norm = std::max(
          norm, std::fabs(static_cast<double>(r.s) * r.s + static_cast<double>(r.c) * r.c - 1));
    }
    EXPECT_LT(worst, k_sincos_tol) << "biased exponent " << ex;
    EXPECT_LT(norm, 1.3e-7) << "biased exponent " << ex;
  }
}

TEST(FastMath, SinCosAtQuadrantAndTableBoundaries) {
  for (int k = -1024; k <= 1024; ++k) {
    const double a = M_PI * k / 256;
    for (const double d : {-M_PI / 512, -1e-6, 0.0, 1e-6, M_PI / 512}) {
      expect_sincos(static_cast<float>(a + d));
      expect_sincos(std::nextafter(static_cast<float>(a + d), 1e9f));
      expect_sincos(std::nextafter(static_cast<float>(a + d), -1e9f));
    }
  }
  const math::SinCos<float> zero = math::fast_sincos(0.0f);
  EXPECT_EQ(zero.s, 0.0f);
  EXPECT_EQ(zero.c, 1.0f);
  const math::SinCos<float> half = math::fast_sincos(static_cast<float>(M_PI / 2));
  EXPECT_NEAR(half.s, 1.0, 1e-7);
  EXPECT_NEAR(half.c, 0.0, 1e-7);
  const math::SinCos<float> pi = math::fast_sincos(static_cast<float>(M_PI));
  // Away from 0 the reduction's resolution (1.5e-9 rad) bounds the error near a zero of sin.
  EXPECT_NEAR(pi.s, std::sin(static_cast<double>(static_cast<float>(M_PI))), 4e-9);
  EXPECT_EQ(pi.c, -1.0f);
}

TEST(FastMath, SinCosSymmetryAndSmallArguments) {
  std::mt19937 rng(test::sweep_seed() + 4);
  std::uniform_real_distribution<float> u(-60.0f, 60.0f);
  for (int i = 0; i < 20000; ++i) {
    const float x = u(rng);
    const math::SinCos<float> p = math::fast_sincos(x), m = math::fast_sincos(-x);
    EXPECT_EQ(bits_of(m.s), bits_of(-p.s)) << x;  // sin(-x) = -sin x, bit for bit
    EXPECT_EQ(bits_of(m.c), bits_of(p.c)) << x;   // cos(-x) = cos x
  }
  // Below 2^-12, sin x = x and cos x = 1 to float rounding; the result keeps x's precision
  // (and sign) down to the subnormals.
  for (const float x : {0x1.fffffep-13f, 1e-5f, 3e-20f, 1e-40f, -0x1.8p-14f, -1e-30f, -0.0f}) {
    const math::SinCos<float> r = math::fast_sincos(x);
    EXPECT_EQ(bits_of(r.s), bits_of(x)) << x;
    EXPECT_EQ(r.c, 1.0f) << x;
  }
  // Up to 2^-8 (where no reduction is needed) sin x is relative to x: within an ulp.
  for (float x = 0x1p-12f; x < 0x1p-8f; x *= 1.00001f) {
    const math::SinCos<float> r = math::fast_sincos(x), m = math::fast_sincos(-x);
    EXPECT_NEAR(r.s / std::sin(static_cast<double>(x)), 1.0, 1.2e-7) << x;
    EXPECT_EQ(bits_of(m.s), bits_of(-r.s)) << x;
    EXPECT_NEAR(r.c, std::cos(static_cast<double>(x)), 3.5e-8) << x;
  }
}

TEST(FastMath, SinCosOfNonFiniteIsNan) {
  for (const float x :
       {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
        std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN()}) {
    const math::SinCos<float> r = math::fast_sincos(x);
    EXPECT_TRUE(std::isnan(r.s)) << x;
    EXPECT_TRUE(std::isnan(r.c)) << x;
  }
  // The largest finite floats are ordinary arguments.
  expect_sincos(std::numeric_limits<float>::max());
  expect_sincos(-std::numeric_limits<float>::max());
}

TEST(FastMath, Atan2SweepWithinFloatAccuracy) {
  std::mt19937 rng(test::sweep_seed() + 1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<float> scale(-6.0f, 3.0f), wide(-30.0f, 30.0f);
  const long n = test::sweep_count(200000);
  double worst = 0;
  for (long i = 0; i < n; ++i) {
    const float s = std::pow(10.0f, i % 4 == 0 ? wide(rng) : scale(rng));
    const float y = u(rng) * s, x = u(rng) * s;
    worst = std::max(worst, atan2_error(y, x));
  }
  // Independent scales for y and x: ratios far from 1, exponents far apart.
  for (long i = 0; i < n / 4; ++i) {
    worst = std::max(worst, atan2_error(u(rng) * std::pow(10.0f, wide(rng)),
                                        u(rng) * std::pow(10.0f, wide(rng))));
  }
  EXPECT_LT(worst, k_atan2_tol);
  EXPECT_GT(worst, 1e-7);
}

TEST(FastMath, Atan2DenseAroundTheCircle) {
  // Every octant and every table interval at several radii (the ratio's mantissas and the
  // exponent difference both vary).
  double worst = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double a = -M_PI + 2 * M_PI * (i + 0.5) / n;
    for (const double r : {1.0, 3e-3, 7.5e4, 1e-30}) {
      worst = std::max(worst, atan2_error(static_cast<float>(r * std::sin(a)),
                                          static_cast<float>(r * std::cos(a))));
    }
  }
  EXPECT_LT(worst, k_atan2_tol);
}

TEST(FastMath, Atan2OnAxesDiagonalsAndOctantEdges) {
  for (int k = 0; k < 16; ++k) {
    const double a = -M_PI + M_PI * k / 8;  // axes, diagonals and the octant edges between
    for (const double d : {-1e-4, -1e-7, 0.0, 1e-7, 1e-4}) {
      expect_atan2(static_cast<float>(std::sin(a + d)), static_cast<float>(std::cos(a + d)));
      expect_atan2(static_cast<float>(3e-3 * std::sin(a + d)),
                   static_cast<float>(3e-3 * std::cos(a + d)));
    }
  }
  for (const float v : {1.0f, 3e-3f, 5e7f, 1e-40f}) {  // |y| = |x|: exactly the diagonals
    EXPECT_EQ(math::fast_atan2(v, v), static_cast<float>(M_PI / 4)) << v;
    EXPECT_EQ(math::fast_atan2(v, -v), static_cast<float>(3 * M_PI / 4)) << v;
    EXPECT_EQ(math::fast_atan2(-v, -v), static_cast<float>(-3 * M_PI / 4)) << v;
  }
  EXPECT_EQ(math::fast_atan2(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(math::fast_atan2(0.0f, 2.0f), 0.0f);
  EXPECT_EQ(math::fast_atan2(0.0f, -2.0f), static_cast<float>(M_PI));
  EXPECT_EQ(math::fast_atan2(2.0f, 0.0f), static_cast<float>(M_PI / 2));
  EXPECT_EQ(math::fast_atan2(-2.0f, 0.0f), static_cast<float>(-M_PI / 2));
  EXPECT_EQ(math::fast_atan2(1.0f, 1.0f), static_cast<float>(M_PI / 4));
}

TEST(FastMath, Atan2SmallAnglesKeepFloatPrecision) {
  // Below 2^-8 rad (from the +x axis) the angle is computed relative to itself: within about
  // half an ulp of libm, down to where floats end.
  std::mt19937 rng(test::sweep_seed() + 5);
  std::uniform_real_distribution<float> m(1.0f, 2.0f);
  std::uniform_int_distribution<int> e(9, 140), ex(-60, 60);
  double worst = 0;
  for (long i = 0; i < test::sweep_count(200000) / 4; ++i) {
    const float x = std::ldexp(m(rng), ex(rng));
    const float y = x * std::ldexp(m(rng), -e(rng)) * (i % 2 ? 1.0f : -1.0f);  // |y/x| < 2^-8
    const double want = std::atan2(static_cast<double>(y), static_cast<double>(x));
    if (y == 0 || std::fabs(want) < 1e-37) continue;
    worst = std::max(worst, std::fabs(math::fast_atan2(y, x) - want) / std::fabs(want));
  }
  EXPECT_LT(worst, 7e-8);  // half an ulp is up to 6e-8 (relative)
  EXPECT_EQ(math::fast_atan2(1e-20f, 1.0f), 1e-20f);
  EXPECT_EQ(math::fast_atan2(-3e-30f, 2.0f), -1.5e-30f);
}

TEST(FastMath, Atan2SymmetryAndSpecialValues) {
  std::mt19937 rng(test::sweep_seed() + 6);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  for (int i = 0; i < 20000; ++i) {
    const float y = u(rng), x = u(rng);
    if (y == 0) continue;
    EXPECT_EQ(bits_of(math::fast_atan2(-y, x)), bits_of(-math::fast_atan2(y, x))) << y << " " << x;
  }
  // Signed zeros: -0 counts as +0.
  EXPECT_EQ(math::fast_atan2(-0.0f, -1.0f), static_cast<float>(M_PI));
  EXPECT_EQ(math::fast_atan2(0.0f, -0.0f), 0.0f);
  EXPECT_EQ(math::fast_atan2(-0.0f, -0.0f), 0.0f);
  EXPECT_EQ(math::fast_atan2(-0.0f, 1.0f), 0.0f);
  // Infinities as libm.
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(math::fast_atan2(inf, inf), static_cast<float>(M_PI / 4));
  EXPECT_EQ(math::fast_atan2(-inf, -inf), static_cast<float>(-3 * M_PI / 4));
  EXPECT_EQ(math::fast_atan2(1.0f, inf), 0.0f);
  EXPECT_EQ(math::fast_atan2(1.0f, -inf), static_cast<float>(M_PI));
  EXPECT_EQ(math::fast_atan2(inf, 1.0f), static_cast<float>(M_PI / 2));
  EXPECT_EQ(math::fast_atan2(-inf, -1e30f), static_cast<float>(-M_PI / 2));
  // Subnormal arguments, and an angle below the float range flushing to zero.
  expect_atan2(1e-45f, 3e-39f);
  expect_atan2(-2e-41f, -1e-44f);
  EXPECT_EQ(math::fast_atan2(1e-45f, 1e30f), 0.0f);
  // NaN in, NaN out.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(math::fast_atan2(nan, 1.0f)));
  EXPECT_TRUE(std::isnan(math::fast_atan2(1.0f, nan)));
  EXPECT_TRUE(std::isnan(math::fast_atan2(nan, inf)));
  EXPECT_TRUE(std::isnan(math::fast_atan2(0.0f, nan)));
}

TEST(FastMath, DoubleOverloadsAreLibm) {
  std::mt19937 rng(test::sweep_seed() + 2);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int i = 0; i < 1000; ++i) {
    const double x = u(rng), y = u(rng);
    const math::SinCos<double> r = math::fast_sincos(x);
    EXPECT_EQ(r.s, std::sin(x));
    EXPECT_EQ(r.c, std::cos(x));
    EXPECT_EQ(math::fast_atan2(y, x), std::atan2(y, x));
  }
}

}  // namespace
}  // namespace tendril
