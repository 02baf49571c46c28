// The worm arm's controller outputs: joint targets to axis setpoints (motor 3 follows
// Phi2 + Phi3), encoder counts to measurements, and three PIDs driving three simulated axes
// through the L298N mapping to a joint target.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "control_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/control/worm_drive_output.hpp"

namespace tendril::control {
namespace {

template <typename T>
class ControlWormDriveOutput : public ::testing::Test {};
TYPED_TEST_SUITE(ControlWormDriveOutput, test::Scalars);

template <typename T>
T deg(double d) {
  return static_cast<T>(d * M_PI / 180);
}

TYPED_TEST(ControlWormDriveOutput, AxisTargetsFollowTheControlAngles) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  const worm3dof::Joints<T> canonical = worm3dof::complete(m, T(0), deg<T>(90), deg<T>(-90));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(worm_axis_targets(canonical)[i], 0, test::tol<T>(1));
  const worm3dof::Joints<T> q = worm3dof::complete(m, deg<T>(10), deg<T>(100), deg<T>(-70));
  const Vec3<T> a = worm_axis_targets(q);
  EXPECT_NEAR(a[0], deg<double>(10), test::tol<T>(1));
  EXPECT_NEAR(a[1], deg<double>(10), test::tol<T>(1));  // Phi2 = theta2 - 90
  EXPECT_NEAR(a[2], deg<double>(30), test::tol<T>(1));  // Phi2 + Phi3 = theta2 + theta3
  const worm3dof::Joints<T> qd{{T(0.1), T(0.2), T(-0.5), T(0.3)}};
  const Vec3<T> ad = worm_axis_rate_targets(qd);
  EXPECT_NEAR(ad[2], -0.3, test::tol<T>(1));  // the forearm axis turns at qd2 + qd3
}

TYPED_TEST(ControlWormDriveOutput, MeasurementsFromCounts) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  const double per_rev = 11.0 * 280 * 4 * 40 / 24;  // 20533 counts per axis turn
  const i32 counts[3] = {0, 20533, -10267};
  const Vec3<T> y = worm_axis_measurements(m, counts);
  EXPECT_EQ(y[0], T(0));
  EXPECT_NEAR(y[1], 2 * M_PI * 20533 / per_rev, test::tol<T>(7));
  EXPECT_NEAR(y[2], -2 * M_PI * 10267 / per_rev, test::tol<T>(7));
}

TYPED_TEST(ControlWormDriveOutput, FeedForwardGainAndBridgeLimits) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  // 24 V gives 28 rpm at the gearbox, 1.759 rad/s at the axis: 13.64 V s/rad.
  EXPECT_NEAR(worm_velocity_feedforward_v_s_per_rad(m), 24 / (28 * 2 * M_PI / 60 * 24 / 40),
              test::tol<T>(14));
  const PidGains<T> g = with_bridge_limits(test::worm_test_gains<T>(), l298n_worm_arm_params<T>());
  EXPECT_EQ(g.out_max, T(22));
  EXPECT_EQ(g.out_min, T(-22));
  EXPECT_EQ(g.kp, T(200));
}

TYPED_TEST(ControlWormDriveOutput, ThreeChannelsAtOnce) {
  using T = TypeParam;
  const HBridgeParams<T> p = l298n_worm_arm_params<T>();
  HBridgeParams<T> ps[3] = {p, p, p};
  ps[2].reversed = true;
  const WormBridgeCommands c = worm_bridge_commands(ps, Vec3<T>{{T(5.5), T(-11), T(0.05)}});
  EXPECT_EQ(c.status, Status::Ok);
  EXPECT_EQ(c.channel[0].command.duty, 200);
  EXPECT_FALSE(c.channel[1].command.forward);
  EXPECT_TRUE(c.channel[2].command.brake);
  const WormBridgeCommands bad =
      worm_bridge_commands(ps, Vec3<T>{{T(1), std::numeric_limits<T>::quiet_NaN(), T(1)}});
  EXPECT_EQ(bad.status, Status::InvalidArgument);
  EXPECT_TRUE(bad.channel[1].command.brake);
  EXPECT_EQ(bad.channel[2].status, Status::Ok);
}

// Three PIDs at 100 Hz drive three simulated axes (each the worm axis plant) through the
// L298N mapping, duty quantisation and deadband included, from the canonical posture to
// random joint targets. The posture the axes reach is read back through the encoders.
TYPED_TEST(ControlWormDriveOutput, ClosedLoopReachesJointTargets) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  const HBridgeParams<T> bridge = l298n_worm_arm_params<T>();
  const HBridgeParams<T> bridges[3] = {bridge, bridge, bridge};
  std::mt19937_64 rng(tendril::test::sweep_seed());
  const long n = tendril::test::sweep_count(5);
  const double dt = 0.01, sub = 1e-4;
  for (long trial = 0; trial < n; ++trial) {
    std::uniform_real_distribution<double> u(0, 1);
    auto draw = [&](const worm3dof::Range<T>& r) {
      return static_cast<T>(static_cast<double>(r.min) +
                            (0.2 + 0.6 * u(rng)) * static_cast<double>(r.max - r.min));
    };
    const worm3dof::Joints<T> q_target =
        worm3dof::complete(m, draw(m.joint_rad[0]), draw(m.joint_rad[1]), draw(m.joint_rad[2]));
    const Vec3<T> target = worm_axis_targets(q_target);
    Pid<T> pid[3] = {Pid<T>(with_bridge_limits(test::worm_test_gains<T>(), bridge)),
                     Pid<T>(with_bridge_limits(test::worm_test_gains<T>(), bridge)),
                     Pid<T>(with_bridge_limits(test::worm_test_gains<T>(), bridge))};
    test::MotorPlant axis[3] = {test::worm_axis_plant(), test::worm_axis_plant(),
                                test::worm_axis_plant()};
    for (int k = 0; k < 400; ++k) {  // 4 s
      i32 counts[3];
      for (int i = 0; i < 3; ++i) {
        counts[i] = static_cast<i32>(std::lround(static_cast<double>(
            worm3dof::counts_from_axis_angle(m, static_cast<T>(axis[i].theta)))));
      }
      const Vec3<T> y = worm_axis_measurements(m, counts);
      Vec3<T> volts{};
      for (int i = 0; i < 3; ++i) volts[i] = pid[i].step(target[i], y[i], static_cast<T>(dt));
      const WormBridgeCommands c = worm_bridge_commands(bridges, volts);
      ASSERT_EQ(c.status, Status::Ok);
      for (int i = 0; i < 3; ++i) {
        const double v = static_cast<double>(motor_voltage(bridge, c.channel[i].command));
        for (int j = 0; j < 100; ++j) axis[i].advance(v, sub);
      }
    }
    const Vec3<T> reached{{static_cast<T>(axis[0].theta), static_cast<T>(axis[1].theta),
                           static_cast<T>(axis[2].theta)}};
    const worm3dof::Joints<T> q =
        worm3dof::joints_from_control(m, worm3dof::control_from_axis(reached));
    // Each axis within 2.5 encoder counts (0.31 mrad each) of its target: the deadband and the
    // minimum duty leave a small limit cycle (the integral creeps up to the deadband, the
    // 1.1 V minimum pulse then moves the axis a count or two); 2.24 counts was the worst of
    // 4000 seeded trials. theta3 = A3 - A2 adds two axes' errors.
    const double count_rad = 2 * M_PI / static_cast<double>(worm3dof::counts_per_axis_rev(m));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(reached[i], target[i], 2.5 * count_rad) << "trial " << trial << " axis " << i;
    }
    const double joint_bound[3] = {2.5 * count_rad, 2.5 * count_rad, 5 * count_rad};
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(q[i], q_target[i], joint_bound[i]) << "trial " << trial << " joint " << i;
    }
  }
}

}  // namespace
}  // namespace tendril::control
