// Fixed-size linear algebra of the core against hand-worked results.
#include <gtest/gtest.h>

#include <random>

#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"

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
