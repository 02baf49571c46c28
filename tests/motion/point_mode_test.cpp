// Point mode (teleoperation): steps of the target are followed without overshoot, within the
// speed cap and the acceleration limit, and stopping works mid-motion.
#include <gtest/gtest.h>

#include <cmath>

#include "tendril/motion/point_mode.hpp"

namespace tendril::motion {
namespace {

TEST(PointMode, FollowsAStepWithinLimitsAndStopsOnTheTarget) {
  PointMode<double> pm;
  pm.reset(Vec3<double>{{0.475, 0, 0.6}});
  pm.set_target(pm.stepped(0, 0.05));  // +50 mm in x
  const double dt = 0.001, cap = 0.25, acc = 2.0;
  Vec3<double> last_v{};
  double max_speed = 0;
  int cycles = 0;
  while (!pm.at_target()) {
    pm.update(dt, cap, acc);
    const double speed = norm(pm.velocity());
    max_speed = std::max(max_speed, speed);
    ASSERT_LE(norm(pm.velocity() - last_v), acc * dt * (1 + 1e-12));
    ASSERT_LE(pm.point()[0], 0.525 + 1e-12);  // never past the target
    last_v = pm.velocity();
    ASSERT_LT(++cycles, 10000);
  }
  EXPECT_LE(max_speed, cap + 1e-12);
  EXPECT_GT(max_speed, 0.2);  // 50 mm at 2 m/s^2 reaches the 250 mm/s cap
  EXPECT_DOUBLE_EQ(pm.point()[0], 0.525);
  EXPECT_DOUBLE_EQ(pm.point()[1], 0.0);
  // Trapezoid: 0.125 s up, 0.075 s at the cap, 0.125 s down = 0.325 s.
  EXPECT_NEAR(cycles * dt, 0.325, 0.01);
}

TEST(PointMode, StepsWhileMovingBendTheMotionSmoothly) {
  PointMode<double> pm;
  pm.reset(Vec3<double>{{0.4, 0, 0.6}});
  pm.set_target(pm.stepped(0, 0.1));
  for (int k = 0; k < 100; ++k) pm.update(0.001, 0.25, 2.0);
  const Vec3<double> v_before = pm.velocity();
  pm.set_target(pm.stepped(2, 0.05));  // and up
  pm.update(0.001, 0.25, 2.0);
  EXPECT_LE(norm(pm.velocity() - v_before), 2.0 * 0.001 * (1 + 1e-12));
  int cycles = 0;
  while (!pm.at_target() && ++cycles < 10000) pm.update(0.001, 0.25, 2.0);
  EXPECT_NEAR(pm.point()[0], 0.5, 1e-12);
  EXPECT_NEAR(pm.point()[2], 0.65, 1e-12);
}

TEST(PointMode, StopBrakesAtTheAccelerationLimit) {
  PointMode<double> pm;
  pm.reset(Vec3<double>{{0.4, 0, 0.6}});
  pm.set_target(pm.stepped(1, 0.2));
  for (int k = 0; k < 200; ++k) pm.update(0.001, 0.25, 2.0);
  const double v = norm(pm.velocity());
  const double y = pm.point()[1];
  pm.stop(2.0);
  int cycles = 0;
  while (!pm.at_target() && ++cycles < 10000) pm.update(0.001, 0.25, 2.0);
  EXPECT_NEAR(pm.point()[1] - y, v * v / (2 * 2.0), 1e-3);
  EXPECT_LT(pm.point()[1], 0.4);  // well short of the old target
}

TEST(PointMode, NothingMovesWithoutATimeStep) {
  PointMode<float> pm;
  pm.reset(Vec3<float>{{0.4f, 0, 0.6f}});
  pm.set_target(pm.stepped(0, 0.01f));
  pm.update(0.0f, 0.25f, 2.0f);
  pm.update(-1.0f, 0.25f, 2.0f);
  EXPECT_EQ(pm.point()[0], 0.4f);
}

}  // namespace
}  // namespace tendril::motion
