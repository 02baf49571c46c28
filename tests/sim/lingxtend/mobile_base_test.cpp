// The scripted mobile base: constant-velocity lines and circles, waypoints, the frames, and
// the paper's demonstration (a world point held while the base drives on).
#include "tendril/sim/lingxtend/mobile_base.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tendril::sim::lingxtend {
namespace {

constexpr double k_pi = std::numbers::pi;

TEST(MobileBase, StraightLineAtConstantSpeed) {
  const MobileBase b = MobileBase::constant_velocity(BasePose{1, 2, k_pi / 6}, 0.2, 0);
  const BasePose p = b.pose_at(5);
  EXPECT_NEAR(p.x_m, 1 + 1.0 * std::cos(k_pi / 6), 1e-12);
  EXPECT_NEAR(p.y_m, 2 + 1.0 * std::sin(k_pi / 6), 1e-12);
  EXPECT_NEAR(p.yaw_rad, k_pi / 6, 1e-12);
  const BaseVelocity v = b.velocity_at(5);
  EXPECT_NEAR(std::hypot(v.vx_m_s, v.vy_m_s), 0.2, 1e-12);
}

// With a yaw rate the base drives a circle of radius v / w and is back after 2 pi / w; the
// velocity is the pose's derivative.
TEST(MobileBase, CircleAtConstantYawRate) {
  const MobileBase b = MobileBase::constant_velocity(BasePose{0, 0, 0}, 0.5, 0.25);
  const BasePose half = b.pose_at(k_pi / 0.25);
  EXPECT_NEAR(half.x_m, 0, 1e-9);
  EXPECT_NEAR(half.y_m, 2 * 0.5 / 0.25, 1e-9);
  EXPECT_NEAR(std::fabs(half.yaw_rad), k_pi, 1e-9);
  const BasePose full = b.pose_at(2 * k_pi / 0.25);
  EXPECT_NEAR(full.x_m, 0, 1e-9);
  EXPECT_NEAR(full.y_m, 0, 1e-9);
  for (double t : {0.3, 2.0, 7.7}) {
    const double h = 1e-6;
    const BasePose a = b.pose_at(t - h), c = b.pose_at(t + h);
    const BaseVelocity v = b.velocity_at(t);
    EXPECT_NEAR((c.x_m - a.x_m) / (2 * h), v.vx_m_s, 1e-6);
    EXPECT_NEAR((c.y_m - a.y_m) / (2 * h), v.vy_m_s, 1e-6);
  }
}

TEST(MobileBase, WaypointsInterpolateAndStandOutsideTheirSpan) {
  const MobileBase b = MobileBase::waypoints(
      {{1.0, BasePose{0, 0, k_pi * 350 / 180}}, {3.0, BasePose{2, 1, k_pi * 10 / 180}}});
  EXPECT_EQ(b.pose_at(0).x_m, 0);
  EXPECT_EQ(b.velocity_at(0).vx_m_s, 0);
  const BasePose mid = b.pose_at(2.0);
  EXPECT_NEAR(mid.x_m, 1, 1e-12);
  EXPECT_NEAR(mid.y_m, 0.5, 1e-12);
  EXPECT_NEAR(mid.yaw_rad, 0, 1e-12);  // 350 deg to 10 deg goes through 0, the short way
  EXPECT_NEAR(b.velocity_at(2.0).yaw_rate_rad_s, k_pi * 20 / 180 / 2, 1e-12);
  EXPECT_NEAR(b.pose_at(9).x_m, 2, 1e-12);
  EXPECT_EQ(b.velocity_at(9).vx_m_s, 0);
  EXPECT_THROW(MobileBase::waypoints({}), std::invalid_argument);
  EXPECT_THROW(MobileBase::waypoints({{1.0, {}}, {1.0, {}}}), std::invalid_argument);
}

TEST(MobileBase, FramesRoundTrip) {
  const BasePose base{0.4, -0.3, 1.1};
  const PlanePoint w{1.25, 0.75};
  const PlanePoint l = world_to_base(base, w);
  const PlanePoint back = base_to_world(base, l);
  EXPECT_NEAR(back.x_m, w.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, w.y_m, 1e-12);
  EXPECT_NEAR(std::hypot(l.x_m, l.y_m), std::hypot(w.x_m - 0.4, w.y_m + 0.3), 1e-12);
}

// The demonstration: a strawberry fixed in the world, the base driving on along its x; in the
// base frame the target slides back by exactly the base's travel, which the rail takes up.
TEST(MobileBase, PaperDemoHoldsAWorldPointByMovingBackAlongTheRail) {
  const MobileBase b = paper_demo_base();
  const PlanePoint berry{0.6, 0.2};
  const PlanePoint at0 = world_to_base(b.pose_at(0), berry);
  double max_speed = 0;
  for (double t = 0; t <= 8.0; t += 0.05) {
    const PlanePoint l = world_to_base(b.pose_at(t), berry);
    EXPECT_NEAR(l.y_m, at0.y_m, 1e-12);
    EXPECT_NEAR(at0.x_m - l.x_m, b.pose_at(t).x_m, 1e-12);
    max_speed = std::max(max_speed, b.velocity_at(t).vx_m_s);
  }
  EXPECT_NEAR(b.pose_at(8.0).x_m, 0.375, 1e-9);
  EXPECT_NEAR(max_speed, 0.05, 1e-9);
  EXPECT_EQ(b.velocity_at(8.5).vx_m_s, 0);
}

}  // namespace
}  // namespace tendril::sim::lingxtend
