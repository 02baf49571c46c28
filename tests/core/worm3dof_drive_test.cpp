// The worm arm's drive train: angle mappings, encoder counts, and the speed and torque limits
// derived from the motor and belt data (eqs. 1, 2, 8-10).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/sweep.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "worm3dof_testing.hpp"

namespace tendril::worm3dof {
namespace {

using test::deg;

TEST(Worm3dofDrive, CanonicalPostureIsTheZeroOfEveryDriveAngle) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, m.canonical_rad[0], m.canonical_rad[1], m.canonical_rad[2]);
  const Vec3<double> phi = control_angles(q);
  const Vec3<double> a = axis_from_control(phi);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(phi[i], 0.0, 1e-15);
    EXPECT_NEAR(a[i], 0.0, 1e-15);
  }
}

TEST(Worm3dofDrive, Motor3FollowsPhi2PlusPhi3) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, deg<double>(10), deg<double>(100), deg<double>(-70));
  const Vec3<double> phi = control_angles(q);
  EXPECT_NEAR(phi[0], deg<double>(10), 1e-15);
  EXPECT_NEAR(phi[1], deg<double>(10), 1e-15);   // theta2 - 90
  EXPECT_NEAR(phi[2], deg<double>(20), 1e-15);   // theta3 + 90
  const Vec3<double> a = axis_from_control(phi);
  EXPECT_NEAR(a[2], deg<double>(30), 1e-15);     // = theta2 + theta3: the forearm's elevation
}

// joint_sign_of_axis against the mapping itself: turning one drive axis forward, the others
// held, moves each joint (theta4 the passive one) the way the table says, or not at all.
TEST(Worm3dofDrive, WhichWayEachJointTurnsWithEachDriveAxis) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, deg<double>(10), deg<double>(100), deg<double>(-70));
  const Vec3<double> a = axis_from_control(control_angles(q));
  for (usize axis = 0; axis < 3; ++axis) {
    Vec3<double> b = a;
    b[axis] += 1e-3;
    const Joints<double> r = joints_from_control(m, control_from_axis(b));
    for (usize j = 0; j < 4; ++j) {
      const double d = r[j] - q[j];
      const int sign = d > 1e-9 ? 1 : d < -1e-9 ? -1 : 0;
      EXPECT_EQ(sign, joint_sign_of_axis(j, axis)) << "joint " << j + 1 << ", axis " << axis + 1;
    }
  }
}

TEST(Worm3dofDrive, EncoderResolutionFromTheMotorData) {
  auto m = default_model<double>();
  // 11 Hall pulses x 280 worm reduction = 3080 per gearmotor output turn (section 2.5),
  // four times that on every quadrature edge.
  EXPECT_DOUBLE_EQ(counts_per_gearmotor_rev(m), 12320.0);
  m.drive.encoder_edges_per_pulse = 1;
  EXPECT_DOUBLE_EQ(counts_per_gearmotor_rev(m), 3080.0);
  EXPECT_NEAR(counts_per_axis_rev(m), 3080.0 * 40.0 / 24.0, 1e-9);
}

TEST(Worm3dofDrive, SpeedAndTorqueLimitsOfEqs1And2) {
  const auto m = default_model<double>();
  // eq. 1: 28 rpm x 24/40 x 2 pi / 60 = 1.7593 rad/s (the paper rounds to 1.76, and quotes
  // 1.77 in section 8.1).
  EXPECT_NEAR(max_axis_speed_rad_s(m), 28.0 * 24.0 / 40.0 * 2.0 * M_PI / 60.0, 1e-12);
  EXPECT_NEAR(max_axis_speed_rad_s(m), 1.76, 0.005);
  // eq. 2: 5 N m x 40/24 = 8.33 N m.
  EXPECT_NEAR(max_axis_torque_nm(m), 25.0 / 3.0, 1e-12);
}

TEST(Worm3dofDrive, MappingsRoundTrip) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed());
  for (int n = 0; n < 20000; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    const Vec3<double> a = axis_from_control(control_angles(q));
    const Joints<double> back = joints_from_control(m, control_from_axis(a));
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(back[i], q[i], 1e-14);
    // Through integer encoder counts: within half a count.
    const double quantum = 2 * M_PI / counts_per_axis_rev(m);
    for (int i = 0; i < 3; ++i) {
      const i32 c = static_cast<i32>(std::lround(counts_from_axis_angle(m, a[i])));
      ASSERT_LE(std::fabs(axis_angle_from_counts(m, c) - a[i]), 0.5 * quantum + 1e-15);
    }
  }
}

TEST(Worm3dofDrive, AxisRatesFollowTheAngleMap) {
  const Joints<double> qd{{0.1, 0.2, -0.5, 0.3}};
  const Vec3<double> r = axis_rates(qd);
  EXPECT_DOUBLE_EQ(r[0], 0.1);
  EXPECT_DOUBLE_EQ(r[1], 0.2);
  EXPECT_DOUBLE_EQ(r[2], 0.2 - 0.5);
}

// Axis torques by virtual work over the constrained motion: T . dA = tau . dq.
TEST(Worm3dofDrive, AxisTorquesByVirtualWork) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 5);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int n = 0; n < 1000; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    const Vec3<double> f{{u(rng), u(rng), u(rng)}};
    const Vec4<double> tau = joint_torques(m, q, f);
    const Vec3<double> t = axis_torques(tau);
    for (int k = 0; k < 3; ++k) {
      Vec3<double> da{};
      da[k] = 1e-6;
      const Vec3<double> a0 = axis_from_control(control_angles(q));
      const Joints<double> q1 = joints_from_control(m, control_from_axis(a0 + da));
      const Vec3<double> dp = forward(m, q1).p_m - forward(m, q).p_m;
      ASSERT_NEAR(t[k] * 1e-6, dot(f, dp), 1e-10);
    }
  }
}

}  // namespace
}  // namespace tendril::worm3dof
