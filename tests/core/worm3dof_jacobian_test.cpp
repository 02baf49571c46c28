// Differential kinematics and statics of the worm-drive arm: the Jacobian against finite
// differences, its determinant, singularities, J^-1 velocities and J^T statics.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <random>

#include "support/sweep.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "worm3dof_testing.hpp"

namespace tendril::worm3dof {
namespace {

using test::deg;

// Central differences of (x, y, z, theta_end) with respect to each joint, theta4 free.
Mat4<double> numeric_jacobian(const Model<double>& m, const Joints<double>& q, double h) {
  Mat4<double> j{};
  for (usize c = 0; c < 4; ++c) {
    Joints<double> a = q, b = q;
    a[c] += h;
    b[c] -= h;
    const Endpoint<double> ea = forward(m, a), eb = forward(m, b);
    for (usize r = 0; r < 3; ++r) j(r, c) = (ea.p_m[r] - eb.p_m[r]) / (2 * h);
    j(3, c) = (ea.theta_end_rad - eb.theta_end_rad) / (2 * h);
  }
  return j;
}

TEST(Worm3dofJacobian, MatchesCentralDifferences) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed());
  for (long n = 0; n < test::sweep_count(100000) / 10; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    const Mat4<double> ja = jacobian(m, q);
    const Mat4<double> jn = numeric_jacobian(m, q, 1e-6);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(ja(r, c), jn(r, c), 1e-8) << r << "," << c;
  }
}

TEST(Worm3dofJacobian, LinearRowsEqualTheDhChainsGeometricJacobian) {
  const auto m = default_model<double>();
  const auto chain = dh_chain(m);
  std::mt19937_64 rng(test::sweep_seed() + 1);
  for (int n = 0; n < 10000; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    const Mat4<double> ja = jacobian(m, q);
    const Mat<double, 6, 4> jg = chain.geometric_jacobian(q);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(ja(r, c), jg(r, c), 1e-14);
  }
}

TEST(Worm3dofJacobian, ClosedFormDeterminantEqualsNumeric) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  std::uniform_real_distribution<double> any(-M_PI, M_PI);
  for (int n = 0; n < 20000; ++n) {
    // Any configuration, theta4 off the constraint too: the closed form holds everywhere.
    const Joints<double> q{{any(rng), any(rng), any(rng), any(rng)}};
    ASSERT_NEAR(jacobian_determinant(m, q), determinant(jacobian(m, q)), 1e-14);
  }
}

TEST(Worm3dofJacobian, PaperEq14IsTheThetaEndZeroCase) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, 0.0, deg<double>(70), deg<double>(-100));
  const double s3 = std::sin(q[2]);
  const double paper = -m.l2_m * m.l3_m * s3 *
                       (m.l4_m + m.l3_m * std::cos(q[1] + q[2]) + m.l2_m * std::cos(q[1]));
  EXPECT_NEAR(jacobian_determinant(m, q), paper, 1e-15);
}

TEST(Worm3dofJacobian, SingularWhenTheElbowIsStraight) {
  auto m = default_model<double>();
  const Joints<double> q = complete(m, 0.0, deg<double>(60), 0.0);
  const SingularityReport<double> s = singularity(m, q);
  EXPECT_TRUE(s.singular);
  EXPECT_TRUE(s.elbow_straight);
  EXPECT_FALSE(s.on_base_axis);
  EXPECT_NEAR(s.determinant, 0.0, 1e-15);
  Joints<double> qd{};
  EXPECT_EQ(joint_velocities(m, q, Vec3<double>{{0.1, 0, 0}}, 0.0, qd), Status::Singular);
}

// The paper states the arm has no singularity in its range; the endpoint over the base axis
// is one, and it lies inside the ranges (theta1 is undetermined there).
TEST(Worm3dofJacobian, SingularOverTheBaseAxisInsideTheRanges) {
  const auto m = default_model<double>();
  const double t2 = deg<double>(140);
  const double t23 = std::acos(-(m.l2_m * std::cos(t2) + m.l4_m) / m.l3_m);
  const Joints<double> q = complete(m, 0.0, t2, t23 - t2);
  ASSERT_FALSE(check_limits(m, q).violated);
  const SingularityReport<double> s = singularity(m, q);
  EXPECT_TRUE(s.singular);
  EXPECT_TRUE(s.on_base_axis);
  EXPECT_FALSE(s.elbow_straight);
  Joints<double> qd{};
  EXPECT_EQ(joint_velocities(m, q, Vec3<double>{{0.0, 0.1, 0}}, 0.0, qd), Status::Singular);
}

TEST(Worm3dofJacobian, CanonicalPostureIsRegular) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, 0.0, deg<double>(90), deg<double>(-90));
  const SingularityReport<double> s = singularity(m, q);
  EXPECT_FALSE(s.singular);
  EXPECT_NEAR(s.determinant, -0.3 * 0.3 * -1.0 * 0.475, 1e-15);
}

// J^-1 (eq. 15): the joint velocities reproduce the endpoint velocity through J, and they
// agree with finite differences of IK along a short straight move.
RC_GTEST_PROP(Worm3dofJacobian, JointVelocitiesInvertTheJacobian, ()) {
  const auto m = default_model<double>();
  const double t1 = *rc::gen::inRange(-45000, 45000) * 1e-3;
  const double t2 = *rc::gen::inRange(35000, 145000) * 1e-3;
  const double t3 = *rc::gen::inRange(-145000, -35000) * 1e-3;
  const Joints<double> q = complete(m, deg<double>(t1), deg<double>(t2), deg<double>(t3));
  RC_PRE(!singularity(m, q, 1e-2, 1e-2).singular);
  const Vec3<double> v{{*rc::gen::inRange(-500, 500) * 1e-3, *rc::gen::inRange(-500, 500) * 1e-3,
                        *rc::gen::inRange(-500, 500) * 1e-3}};
  Joints<double> qd{};
  RC_ASSERT(joint_velocities(m, q, v, 0.0, qd) == Status::Ok);
  const Vec4<double> back = jacobian(m, q) * qd;
  for (int i = 0; i < 3; ++i) RC_ASSERT(std::fabs(back[i] - v[i]) < 1e-12);
  RC_ASSERT(std::fabs(back[3]) < 1e-12);
  // theta_end stays put: theta4's rate cancels the others'.
  RC_ASSERT(std::fabs(qd[1] + qd[2] + qd[3]) < 1e-12);

  // Finite differences through IK.
  const double h = 1e-6;
  const Vec3<double> p = forward(m, q).p_m;
  const IkResult<double> a = inverse(m, p + h * v);
  const IkResult<double> b = inverse(m, p - static_cast<double>(h) * v);
  RC_PRE(a.status == Status::Ok && b.status == Status::Ok);
  for (int i = 0; i < 4; ++i) RC_ASSERT(std::fabs((a.q[i] - b.q[i]) / (2 * h) - qd[i]) < 1e-5);
}

// J^T statics (eq. 16) by virtual work: tau . dq = f . dp for any small joint motion.
RC_GTEST_PROP(Worm3dofJacobian, TorquesSatisfyVirtualWork, ()) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, deg<double>(*rc::gen::inRange(-45, 45)),
                                    deg<double>(*rc::gen::inRange(35, 145)),
                                    deg<double>(*rc::gen::inRange(-145, -35)));
  const Vec3<double> f{{*rc::gen::inRange(-100, 100) * 0.1, *rc::gen::inRange(-100, 100) * 0.1,
                        *rc::gen::inRange(-100, 100) * 0.1}};
  const Vec4<double> tau = joint_torques(m, q, f);
  for (usize c = 0; c < 4; ++c) {
    const double h = 1e-6;
    Joints<double> a = q, b = q;
    a[c] += h;
    b[c] -= h;
    const Vec3<double> dp = forward(m, a).p_m - forward(m, b).p_m;
    RC_ASSERT(std::fabs(tau[c] * 2 * h - dot(f, dp)) < 1e-10);
  }
}

TEST(Worm3dofJacobian, GravityOnTheCanonicalEndpoint) {
  // Holding 1 kg at the endpoint in the canonical posture: the arm pushes up with M g, and
  // the shoulder and elbow carry it at the 475 mm lever.
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, 0.0, deg<double>(90), deg<double>(-90));
  const Vec4<double> tau = joint_torques(m, q, Vec3<double>{{0.0, 0.0, 9.80665}});
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
  EXPECT_NEAR(tau[1], 9.80665 * 0.475, 1e-12);
  EXPECT_NEAR(tau[2], 9.80665 * 0.475, 1e-12);
  EXPECT_NEAR(tau[3], 9.80665 * 0.175, 1e-12);
}

}  // namespace
}  // namespace tendril::worm3dof
