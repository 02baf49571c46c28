// The time-optimal velocity change that both halves of every S-curve are made of.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/velocity_change.hpp"

namespace tendril::motion {
namespace {

AxisState<double> run(const VelocityChange<double>& c, AxisState<double> s) {
  for (int k = 0; k < 3; ++k) s = integrate(s, c.j[k], c.t[k]);
  return s;
}

TEST(VelocityChange, PeakJustReachesTheAccelerationLimit) {
  // 0 -> 1 with A = J = 1: ramp to a = 1 in 1 s (+0.5), ramp back in 1 s (+0.5).
  const VelocityChange<double> c = velocity_change(0.0, 0.0, 1.0, 1.0, 1.0);
  EXPECT_NEAR(c.t[0], 1.0, 1e-15);
  EXPECT_NEAR(c.t[1], 0.0, 1e-15);
  EXPECT_NEAR(c.t[2], 1.0, 1e-15);
  EXPECT_NEAR(c.duration, 2.0, 1e-15);
}

TEST(VelocityChange, LargeChangeHoldsTheAcceleration) {
  // 0 -> 3 with A = J = 1: ramps give 1, the hold at A = 1 gives the other 2 in 2 s.
  const VelocityChange<double> c = velocity_change(0.0, 0.0, 3.0, 1.0, 1.0);
  EXPECT_NEAR(c.t[1], 2.0, 1e-14);
  EXPECT_NEAR(c.duration, 4.0, 1e-14);
  EXPECT_NEAR(run(c, {0, 0, 0}).v, 3.0, 1e-14);
}

TEST(VelocityChange, SmallChangeNeverReachesTheLimit) {
  const VelocityChange<double> c = velocity_change(0.0, 0.0, -0.25, 1.0, 1.0);
  EXPECT_NEAR(c.t[0], 0.5, 1e-15);  // a_p = -sqrt(J |dv|) = -0.5
  EXPECT_DOUBLE_EQ(c.j[0], -1.0);
  EXPECT_NEAR(run(c, {0, 0, 0}).v, -0.25, 1e-15);
}

TEST(VelocityChange, StartingAccelerationIsUsedOrUndone) {
  // With a_s = 0.5 > 0, ramping straight to zero already gains 0.125.
  VelocityChange<double> c = velocity_change(0.0, 0.5, 0.125, 1.0, 1.0);
  EXPECT_NEAR(c.t[0], 0.0, 1e-15);
  EXPECT_NEAR(c.duration, 0.5, 1e-15);
  // Asking for less first needs the falling pattern.
  c = velocity_change(0.0, 0.5, 0.0, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(c.j[0], -1.0);
  const AxisState<double> e = run(c, {0, 0, 0.5});
  EXPECT_NEAR(e.v, 0.0, 1e-15);
  EXPECT_NEAR(e.a, 0.0, 1e-15);
}

TEST(VelocityChange, RandomChangesLandExactlyAndStayInLimits) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.1, 10);
  for (int n = 0; n < 200000; ++n) {
    const double A = pos(rng), J = pos(rng);
    const double as = A * u(rng), vs = 3 * u(rng), ve = 3 * u(rng);
    const VelocityChange<double> c = velocity_change(vs, as, ve, A, J);
    AxisState<double> s{0, vs, as};
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(c.t[k], 0.0);
      s = integrate(s, c.j[k], c.t[k]);
      ASSERT_LE(std::fabs(s.a), A * (1 + 1e-12));
    }
    ASSERT_NEAR(s.v, ve, 1e-11 * (1 + std::fabs(ve)));
    ASSERT_NEAR(s.a, 0.0, 1e-11 * A);
  }
}

}  // namespace
}  // namespace tendril::motion
