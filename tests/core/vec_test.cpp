// Fixed-size linear algebra of the core against hand-worked results.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "support/sweep.hpp"

namespace tendril {
namespace {

TEST(Vec, ProductsAndTranspose) {
  const Mat<double, 2, 3> a{{{1, 2, 3}, {4, 5, 6}}};
  const Mat<double, 3, 2> at = transpose(a);
  const Mat<double, 2, 2> p = a * at;
  EXPECT_DOUBLE_EQ(p(0, 0), 14);
  EXPECT_DOUBLE_EQ(p(0, 1), 32);
  EXPECT_DOUBLE_EQ(p(1, 1), 77);
  const Vec3<double> x{{1, 0, -1}};
  const Vec<double, 2> y = a * x;
  EXPECT_DOUBLE_EQ(y[0], -2);
  EXPECT_DOUBLE_EQ(y[1], -2);
}

TEST(Vec, DeterminantNeedsPivoting) {
  const Mat<double, 3, 3> a{{{0, 2, 1}, {1, 0, 0}, {3, 1, 4}}};
  EXPECT_NEAR(determinant(a), -7.0, 1e-14);
}

TEST(Vec, SolveRandomSystems) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 1000; ++n) {
    Mat4<double> a{};
    Vec4<double> x{};
    for (int i = 0; i < 4; ++i) {
      x[i] = u(rng);
      for (int j = 0; j < 4; ++j) a(i, j) = u(rng) + (i == j ? 3.0 : 0.0);
    }
    const Vec4<double> b = a * x;
    Vec4<double> got{};
    ASSERT_TRUE(solve(a, b, got, 1e-12));
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(got[i], x[i], 1e-12);
  }
}

TEST(Vec, SolveRefusesSingularMatrices) {
  const Mat<double, 2, 2> a{{{1, 2}, {2, 4}}};
  Vec<double, 2> x{{42, 42}};
  EXPECT_FALSE(solve(a, Vec<double, 2>{{1, 1}}, x, 1e-12));
  EXPECT_DOUBLE_EQ(x[0], 42);  // untouched
}

TEST(PortMath, WrapAngle) {
  EXPECT_NEAR(math::wrap_angle(3 * math::pi<double>()), math::pi<double>(), 1e-12);
  EXPECT_NEAR(math::wrap_angle(-math::pi<double>()), math::pi<double>(), 1e-12);
  EXPECT_NEAR(math::wrap_angle(0.5), 0.5, 0);
}

// Any angle, however large, wraps in constant time into (-pi, pi] onto the same direction; a
// non-finite one gives NaN. 1e20 rad once looped for ever (2 pi is below its rounding step).
template <typename T>
void check_wrap_any_size() {
  const T pi = math::pi<T>();
  std::mt19937 rng(test::sweep_seed());
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-3, 38);
  for (long i = 0; i < test::sweep_count(20000); ++i) {
    const T a = static_cast<T>(mantissa(rng) * std::pow(10.0, exponent(rng)));
    const T w = math::wrap_angle(a);
    ASSERT_GT(w, -pi) << "sample " << i << ": " << a;
    ASSERT_LE(w, pi) << "sample " << i << ": " << a;
    // The same direction: a - w is a whole number of turns (to the angle's own rounding).
    const double turns = (static_cast<double>(a) - static_cast<double>(w)) / (2 * M_PI);
    const double tol = 1e-6 + 4 * std::fabs(static_cast<double>(a)) *
                                  static_cast<double>(std::numeric_limits<T>::epsilon()) / (2 * M_PI);
    ASSERT_NEAR(turns, std::round(turns), tol) << "sample " << i << ": " << a;
  }
  EXPECT_TRUE(std::isnan(math::wrap_angle(std::numeric_limits<T>::infinity())));
  EXPECT_TRUE(std::isnan(math::wrap_angle(-std::numeric_limits<T>::infinity())));
  EXPECT_TRUE(std::isnan(math::wrap_angle(std::numeric_limits<T>::quiet_NaN())));
  EXPECT_LE(std::fabs(math::wrap_angle(static_cast<T>(1e20))), pi);
  EXPECT_LE(std::fabs(math::wrap_angle(std::numeric_limits<T>::max())), pi);
}

TEST(PortMath, WrapAngleOfAnySizeEndsAndKeepsTheDirection) {
  check_wrap_any_size<double>();
  check_wrap_any_size<float>();
}

TEST(PortMath, FloatAndDoubleAgree) {
  for (double x = -3; x < 3; x += 0.01) {
    EXPECT_NEAR(math::sin(static_cast<float>(x)), std::sin(x), 1e-6);
    EXPECT_NEAR(math::atan2(static_cast<float>(x), 0.7f), std::atan2(x, 0.7), 1e-6);
  }
  EXPECT_NEAR(math::deg_to_rad(180.0), math::pi<double>(), 0);
  EXPECT_NEAR(math::rad_to_deg(math::pi<float>()), 180.0f, 1e-5f);
}

}  // namespace
}  // namespace tendril
