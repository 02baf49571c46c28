// Differential kinematics of the LingXtend arm: the 6 x 6 Jacobian against central differences
// and against the DH chain, its closed-form determinant, the singularities and J^-1 rates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lingxtend_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/lingxtend.hpp"

namespace tendril::lingxtend {
namespace {

// Central differences: the tool tip's velocity and the angular velocity from dR/dq R^T.
Mat6<double> numeric_jacobian(const Model<double>& m, const Inputs<double>& q, double h) {
  Mat6<double> j{};
  Mat4<double> r0{};
  EXPECT_EQ(pose(m, q, r0), Status::Ok);
  for (int c = 0; c < 6; ++c) {
    Inputs<double> a = q, b = q;
    a[c] += h;
    b[c] -= h;
    Mat4<double> ha{}, hb{};
    EXPECT_EQ(pose(m, a, ha), Status::Ok);
    EXPECT_EQ(pose(m, b, hb), Status::Ok);
    for (int r = 0; r < 3; ++r) j(r, c) = (ha(r, 3) - hb(r, 3)) / (2 * h);
    double w[3][3] = {};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) w[r][k] += (ha(r, l) - hb(r, l)) / (2 * h) * r0(k, l);
    j(3, c) = w[2][1];
    j(4, c) = w[0][2];
    j(5, c) = w[1][0];
  }
  return j;
}

TEST(LingxtendJacobian, MatchesCentralDifferences) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed());
  for (long n = 0; n < test::sweep_count(100000) / 10; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    Mat6<double> ja{};
    ASSERT_EQ(jacobian(m, q, ja), Status::Ok);
    const Mat6<double> jn = numeric_jacobian(m, q, 1e-6);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) ASSERT_NEAR(ja(r, c), jn(r, c), 1e-8) << r << "," << c;
  }
}

TEST(LingxtendJacobian, SerialColumnsEqualTheDhChainsGeometricJacobian) {
  const auto m = default_model<double>();
  const auto chain = dh_chain(m);
  std::mt19937_64 rng(test::sweep_seed() + 1);
  for (int n = 0; n < 10000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    Mat6<double> ja{};
    ASSERT_EQ(jacobian(m, q, ja), Status::Ok);
    const Mat<double, 6, 4> jg = chain.geometric_jacobian(Vec4<double>{{q[2], q[3], q[4], q[5]}});
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(ja(r, 2 + c), jg(r, c), 1e-14) << r << "," << c;
  }
}

TEST(LingxtendJacobian, ClosedFormDeterminantEqualsNumeric) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  std::uniform_real_distribution<double> any(-M_PI, M_PI);
  for (int n = 0; n < 20000; ++n) {
    Inputs<double> q = random_inputs(m, rng);
    for (int i = 2; i < 6; ++i) q[i] = any(rng);  // any joint angles: the formula holds anywhere
    Mat6<double> j{};
    ASSERT_EQ(jacobian(m, q, j), Status::Ok);
    ASSERT_NEAR(jacobian_determinant(m, q), determinant(j), 1e-14);
  }
}

TEST(LingxtendJacobian, SingularWithLinkD2AcrossTheRail) {
  const auto m = default_model<double>();
  // theta1 = 90 degrees is inside its range: theta1 then moves the tool along the rail, as
  // sliding both carriages does.
  const Inputs<double> q{{0.3, 0.3 + 0.4, deg(90), deg(-40), deg(20), 0}};
  const SingularityReport<double> s = singularity(m, q);
  EXPECT_TRUE(s.singular);
  EXPECT_TRUE(s.theta1_across_rail);
  EXPECT_FALSE(s.tool_vertical);
  EXPECT_NEAR(s.determinant, 0.0, 1e-15);
  Mat6<double> j{};
  ASSERT_EQ(jacobian(m, q, j), Status::Ok);
  EXPECT_NEAR(determinant(j), 0.0, 1e-15);
  Inputs<double> qd{};
  EXPECT_EQ(input_rates(m, q, Vec3<double>{{0.1, 0, 0}}, Vec3<double>{{0, 0, 0}}, qd),
            Status::Singular);
}

TEST(LingxtendJacobian, SingularWithTheToolVertical) {
  const auto m = default_model<double>();
  const Inputs<double> q{{0.3, 0.3 + 0.4, deg(20), deg(-40), deg(90), 0}};
  const SingularityReport<double> s = singularity(m, q);
  EXPECT_TRUE(s.tool_vertical);
  EXPECT_NEAR(s.cos_theta3, 0.0, 1e-15);
}

TEST(LingxtendJacobian, LinkageSingularitiesLieOutsideTheLimits) {
  const auto m = default_model<double>();
  // Flat links: the straight pose, beyond the margin.
  const Inputs<double> flat{{0.0, m.gear_distance_m + 2 * m.link_m, 0, 0, 0, 0}};
  Mat6<double> j{};
  EXPECT_EQ(jacobian(m, flat, j), Status::Singular);
  EXPECT_TRUE(singularity(m, flat).linkage_flat);
  EXPECT_TRUE(check_limits(m, flat).violated);
  // Upright links (w = 0) need the pivots e2 apart, closer than the carriages allow.
  const Inputs<double> upright{{0.2, 0.2 + m.gear_distance_m, 0.3, 0.3, 0.1, 0}};
  EXPECT_TRUE(singularity(m, upright).linkage_upright);
  EXPECT_NEAR(jacobian_determinant(m, upright), 0.0, 1e-15);
  EXPECT_TRUE(check_limits(m, upright).violated);
  // Within the limits the links keep at least 17.2 degrees and w >= 78 mm.
  std::mt19937_64 rng(test::sweep_seed() + 3);
  for (int n = 0; n < 20000; ++n) {
    const SingularityReport<double> s = singularity(m, random_inputs(m, rng));
    ASSERT_FALSE(s.linkage_flat);
    ASSERT_FALSE(s.linkage_upright);
    ASSERT_GE(s.link_elevation_rad, deg(17.2) - 1e-12);
    ASSERT_GE(s.spread_m, 0.078 - 1e-12);
  }
}

TEST(LingxtendJacobian, InputRatesInvertTheJacobian) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 4);
  int solved = 0;
  for (int n = 0; n < 20000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    const Vec3<double> v{{0.1, -0.05, 0.02}}, w{{0.2, 0.1, -0.3}};
    Inputs<double> qd{};
    const Status st = input_rates(m, q, v, w, qd);
    if (singularity(m, q).singular) {
      ASSERT_EQ(st, Status::Singular);
      continue;
    }
    ASSERT_EQ(st, Status::Ok);
    Mat6<double> j{};
    ASSERT_EQ(jacobian(m, q, j), Status::Ok);
    const Inputs<double> twist = j * qd;
    for (int r = 0; r < 3; ++r) {
      ASSERT_NEAR(twist[r], v[r], 1e-9);
      ASSERT_NEAR(twist[3 + r], w[r], 1e-9);
    }
    ++solved;
  }
  EXPECT_GT(solved, 19000);
}

}  // namespace
}  // namespace tendril::lingxtend
