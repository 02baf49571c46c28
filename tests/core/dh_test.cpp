// The generic classic-DH chain.
#include <gtest/gtest.h>

#include <cmath>

#include "tendril/kin/dh.hpp"

namespace tendril::kin {
namespace {

TEST(Dh, SingleLinkTransform) {
  const DhLink<double> l{0.2, M_PI / 2, 0.1, 0.0};
  const Mat4<double> h = dh_transform(l, M_PI / 2);
  // Rot_z(90) Trans_z(0.1) Trans_x(0.2) Rot_x(90)
  EXPECT_NEAR(h(0, 3), 0.0, 1e-15);
  EXPECT_NEAR(h(1, 3), 0.2, 1e-15);
  EXPECT_NEAR(h(2, 3), 0.1, 1e-15);
  EXPECT_NEAR(h(0, 2), 1.0, 1e-15);  // z1 = x0 after both rotations
  EXPECT_NEAR(h(2, 1), 1.0, 1e-15);
}

TEST(Dh, PlanarTwoLinkChain) {
  const DhChain<double, 2> c{{{0.3, 0, 0, 0}, {0.2, 0, 0, 0}}};
  const Mat4<double> h = c.forward(Vec<double, 2>{{M_PI / 2, -M_PI / 2}});
  EXPECT_NEAR(h(0, 3), 0.2, 1e-15);
  EXPECT_NEAR(h(1, 3), 0.3, 1e-15);
  const Mat<double, 6, 2> j = c.geometric_jacobian(Vec<double, 2>{{0, 0}});
  EXPECT_NEAR(j(1, 0), 0.5, 1e-15);  // dy/dq1 = total length
  EXPECT_NEAR(j(1, 1), 0.2, 1e-15);
  EXPECT_NEAR(j(5, 0), 1.0, 1e-15);
}

TEST(Dh, ThetaOffsetAddsToTheJoint) {
  const DhLink<double> a{0.1, 0.3, 0.05, 0.4};
  const DhLink<double> b{0.1, 0.3, 0.05, 0.0};
  const Mat4<double> ha = dh_transform(a, 0.2), hb = dh_transform(b, 0.6);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(ha(i, j), hb(i, j), 1e-15);
}

}  // namespace
}  // namespace tendril::kin
