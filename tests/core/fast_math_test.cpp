// The table-based sine/cosine and arctangent of math/fast_math.hpp against libm in double
// precision: seeded sweeps over the angles the kinematics use and beyond, the quadrant and
// octant boundaries, special values, and the double overloads being libm exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "support/sweep.hpp"
#include "tendril/math/fast_math.hpp"

namespace tendril {
namespace {

constexpr double k_sincos_tol = 1.5e-7;  // absolute
constexpr double k_atan2_tol = 3.5e-7;   // rad

void expect_sincos(float x) {
  const math::SinCos<float> r = math::fast_sincos(x);
  const double xd = static_cast<double>(x);
  EXPECT_NEAR(r.s, std::sin(xd), k_sincos_tol) << "sin of " << x;
  EXPECT_NEAR(r.c, std::cos(xd), k_sincos_tol) << "cos of " << x;
}

void expect_atan2(float y, float x) {
  const double want = std::atan2(static_cast<double>(y), static_cast<double>(x));
  const double got = math::fast_atan2(y, x);
  // +pi and -pi are the same direction: compare on the circle.
  const double d = std::remainder(got - want, 2 * M_PI);
  EXPECT_NEAR(d, 0.0, k_atan2_tol)
      << "atan2(" << y << ", " << x << ") = " << got << ", libm " << want;
}

TEST(FastMath, TableEntriesAreTheRoundedSines) {
  for (int k = 0; k <= 128; ++k) {
    const float want = static_cast<float>(std::sin(M_PI * k / 256));
    EXPECT_EQ(math::detail::table_float(&math::detail::sin_table().v[k]), want) << "entry " << k;
  }
  for (int k = 0; k <= 64; ++k) {
    const double t = k / 64.0;
    const math::detail::AtanPoint& p = math::detail::atan_table().p[k];
    EXPECT_EQ(p.a, static_cast<float>(std::atan(t))) << "atan entry " << k;
    EXPECT_NEAR(p.d, 1 / (1 + t * t), 1e-7) << "derivative " << k;
    EXPECT_NEAR(p.e, -t / ((1 + t * t) * (1 + t * t)), 1e-7) << "half second derivative " << k;
  }
}

TEST(FastMath, SinCosSweepWithinFloatAccuracy) {
  std::mt19937 rng(test::sweep_seed());
  std::uniform_real_distribution<float> joint(-4.0f, 4.0f), wide(-50.0f, 50.0f);
  const long n = test::sweep_count(200000);
  double worst = 0;
  for (long i = 0; i < n; ++i) {
    const float x = i % 4 == 0 ? wide(rng) : joint(rng);
    const math::SinCos<float> r = math::fast_sincos(x);
    worst = std::max({worst, std::fabs(r.s - std::sin(static_cast<double>(x))),
                      std::fabs(r.c - std::cos(static_cast<double>(x)))});
  }
  EXPECT_LT(worst, k_sincos_tol);
  // The error is that of float rounding, not far from libm's own float sin and cos.
  EXPECT_GT(worst, 1e-8);
}

TEST(FastMath, SinCosAtQuadrantAndTableBoundaries) {
  for (int k = -1024; k <= 1024; ++k) {
    const double a = M_PI * k / 256;
    for (const double d : {-M_PI / 512, -1e-6, 0.0, 1e-6, M_PI / 512}) {
      expect_sincos(static_cast<float>(a + d));
    }
  }
  const math::SinCos<float> zero = math::fast_sincos(0.0f);
  EXPECT_EQ(zero.s, 0.0f);
  EXPECT_EQ(zero.c, 1.0f);
  const math::SinCos<float> half = math::fast_sincos(static_cast<float>(M_PI / 2));
  EXPECT_NEAR(half.s, 1.0, 1e-7);
  EXPECT_NEAR(half.c, 0.0, 1e-7);
}

TEST(FastMath, SinCosOfNonFiniteIsNan) {
  for (const float x :
       {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
        std::numeric_limits<float>::quiet_NaN()}) {
    const math::SinCos<float> r = math::fast_sincos(x);
    EXPECT_TRUE(std::isnan(r.s)) << x;
    EXPECT_TRUE(std::isnan(r.c)) << x;
  }
}

TEST(FastMath, Atan2SweepWithinFloatAccuracy) {
  std::mt19937 rng(test::sweep_seed() + 1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<float> scale(-6.0f, 3.0f);  // 1e-6 ... 1e3
  const long n = test::sweep_count(200000);
  double worst = 0;
  for (long i = 0; i < n; ++i) {
    const float s = std::pow(10.0f, scale(rng));
    const float y = u(rng) * s, x = u(rng) * s;
    const double d = std::remainder(
        math::fast_atan2(y, x) - std::atan2(static_cast<double>(y), static_cast<double>(x)),
        2 * M_PI);
    worst = std::max(worst, std::fabs(d));
  }
  EXPECT_LT(worst, k_atan2_tol);
  EXPECT_GT(worst, 1e-8);
}

TEST(FastMath, Atan2OnAxesDiagonalsAndOctantEdges) {
  for (int k = 0; k < 16; ++k) {
    const double a = -M_PI + M_PI * k / 8;  // axes, diagonals and the octant edges between
    for (const double d : {-1e-4, 0.0, 1e-4}) {
      expect_atan2(static_cast<float>(std::sin(a + d)), static_cast<float>(std::cos(a + d)));
      expect_atan2(static_cast<float>(3e-3 * std::sin(a + d)),
                   static_cast<float>(3e-3 * std::cos(a + d)));
    }
  }
  EXPECT_EQ(math::fast_atan2(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(math::fast_atan2(0.0f, 2.0f), 0.0f);
  EXPECT_NEAR(math::fast_atan2(0.0f, -2.0f), M_PI, 1e-7);
  EXPECT_NEAR(math::fast_atan2(2.0f, 0.0f), M_PI / 2, 1e-7);
  EXPECT_NEAR(math::fast_atan2(-2.0f, 0.0f), -M_PI / 2, 1e-7);
  EXPECT_NEAR(math::fast_atan2(1.0f, 1.0f), M_PI / 4, 1e-7);
  EXPECT_TRUE(std::isnan(math::fast_atan2(std::numeric_limits<float>::quiet_NaN(), 1.0f)));
  EXPECT_TRUE(std::isnan(math::fast_atan2(1.0f, std::numeric_limits<float>::quiet_NaN())));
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
