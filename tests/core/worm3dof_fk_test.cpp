// Forward kinematics of the worm-drive arm: canonical posture, the closed-form pose against
// the generic DH chain, eq. 7 against eq. 5.
#include <gtest/gtest.h>

#include <random>

#include "support/sweep.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "worm3dof_testing.hpp"

namespace tendril::worm3dof {
namespace {

using test::deg;

TEST(Worm3dofFk, CanonicalPostureIsAt475_0_600mm) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, 0.0, deg<double>(90), deg<double>(-90));
  EXPECT_NEAR(q[3], 0.0, 1e-15);
  const Endpoint<double> e = forward(m, q);
  EXPECT_NEAR(e.p_m[0], 0.475, 1e-12);
  EXPECT_NEAR(e.p_m[1], 0.0, 1e-12);
  EXPECT_NEAR(e.p_m[2], 0.600, 1e-12);
  EXPECT_NEAR(e.theta_end_rad, 0.0, 1e-15);
}

TEST(Worm3dofFk, CanonicalPostureInFloat) {
  const auto m = default_model<float>();
  const Endpoint<float> e = forward(m, complete(m, 0.0f, deg<float>(90), deg<float>(-90)));
  EXPECT_NEAR(e.p_m[0], 0.475f, 1e-6f);
  EXPECT_NEAR(e.p_m[1], 0.0f, 1e-6f);
  EXPECT_NEAR(e.p_m[2], 0.600f, 1e-6f);
}

TEST(Worm3dofFk, BaseRotationTurnsTheEndpointAboutZ) {
  const auto m = default_model<double>();
  const Endpoint<double> e = forward(m, complete(m, deg<double>(30), deg<double>(90), deg<double>(-90)));
  EXPECT_NEAR(e.p_m[0], 0.475 * std::cos(deg<double>(30)), 1e-12);
  EXPECT_NEAR(e.p_m[1], 0.475 * std::sin(deg<double>(30)), 1e-12);
  EXPECT_NEAR(e.p_m[2], 0.600, 1e-12);
}

TEST(Worm3dofFk, DhTableMatchesThePaperWithAlpha1Corrected) {
  const auto m = default_model<double>();
  const auto chain = dh_chain(m);
  EXPECT_DOUBLE_EQ(chain.link[0].d_m, 0.300);
  EXPECT_DOUBLE_EQ(chain.link[0].alpha_rad, M_PI / 2);
  EXPECT_DOUBLE_EQ(chain.link[1].a_m, 0.300);
  EXPECT_DOUBLE_EQ(chain.link[2].a_m, 0.300);
  EXPECT_DOUBLE_EQ(chain.link[3].a_m, 0.175);
  for (int i = 1; i < 4; ++i) EXPECT_DOUBLE_EQ(chain.link[i].alpha_rad, 0.0);
}

// The closed-form pose (eq. 5, corrected) equals the product of the DH transforms (eq. 4),
// including for theta4 off the parallelogram constraint.
TEST(Worm3dofFk, ClosedFormPoseEqualsDhProduct) {
  const auto m = default_model<double>();
  const auto chain = dh_chain(m);
  std::mt19937_64 rng(test::sweep_seed());
  std::uniform_real_distribution<double> any(-M_PI, M_PI);
  for (int n = 0; n < 20000; ++n) {
    const Joints<double> q{{any(rng), any(rng), any(rng), any(rng)}};
    const Mat4<double> a = pose(m, q);
    const Mat4<double> b = chain.forward(q);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) ASSERT_NEAR(a(i, j), b(i, j), 1e-14) << "element " << i << j;
  }
}

// The printed eq. 5 has +s234 s1 at (2,2); the product of the DH matrices gives -s234 s1.
TEST(Worm3dofFk, PaperEq5SignAtRow2Col2IsWrong) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, deg<double>(30), deg<double>(100), deg<double>(-60));
  const double s1 = std::sin(q[0]);
  Joints<double> tilted = q;  // with theta_end = 0 the element vanishes: tilt the end link
  tilted[3] += deg<double>(20);
  const double st = std::sin(tilted[1] + tilted[2] + tilted[3]);
  const Mat4<double> h = dh_chain(m).forward(tilted);
  EXPECT_NEAR(h(1, 1), -st * s1, 1e-14);
  EXPECT_GT(std::fabs(h(1, 1) - st * s1), 0.1);
}

TEST(Worm3dofFk, EndpointFormEqualsPoseTranslation) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed());
  for (int n = 0; n < 20000; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    const Endpoint<double> e = forward(m, q);
    const Mat4<double> h = pose(m, q);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(e.p_m[i], h(i, 3), 1e-15);
    ASSERT_NEAR(e.theta_end_rad, m.theta_end_rad, 1e-15);
    // The parallelogram keeps the end link horizontal: its x axis has no z component.
    ASSERT_NEAR(h(2, 0), 0.0, 1e-15);
  }
}

}  // namespace
}  // namespace tendril::worm3dof
