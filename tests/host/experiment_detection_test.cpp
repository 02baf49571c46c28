// The collision experiment's timing (analyse_collision) on synthetic records with known
// answers: contact interpolated between cycles, outputs off at the first alarm cycle, currents
// decayed, motors still, peak force and penetration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tendril/host/experiments/collision.hpp"

namespace tendril::host::experiments {
namespace {

// The endpoint moves down at 0.2 m/s from z = 0.6005 m onto a table at z = 0.55 m (contact at
// 0.2525 s, between two cycles); the controller latches an alarm at `alarm_s`; the currents and
// motors decay 2 and 5 cycles later; the force is k d.
CollisionRun synthetic(double period_s, double alarm_s) {
  CollisionRun r;
  r.scenario.id = "table";
  r.scenario.obstacle = sim::half_space(Vec3<double>{{0, 0, 0.55}}, Vec3<double>{{0, 0, 1}});
  const double k = r.scenario.obstacle.stiffness_n_m;
  int after_alarm = -1;
  for (int n = 0; n * period_s <= 0.4 + 1e-12; ++n) {
    CycleRecord c;
    c.t_s = n * period_s;
    const double z = 0.6005 - 0.2 * std::min(c.t_s, alarm_s);
    c.true_m = {0.475, 0, z};
    c.contact_n = {0, 0, z < 0.55 ? k * (0.55 - z) : 0};
    const bool alarm = c.t_s >= alarm_s - 1e-12;
    if (alarm) ++after_alarm;
    c.state = alarm ? protocol::State::Alarm : protocol::State::Moving;
    const bool decayed = alarm && after_alarm >= 2, still = alarm && after_alarm >= 5;
    c.current_a = {decayed ? 0.0 : 1.0, 0.0, decayed ? 0.005 : -0.8};
    c.motor_rad_s = {0, still ? 0.0 : 3.0, 0};
    r.records.push_back(c);
  }
  analyse_collision(r);
  return r;
}

TEST(ExperimentDetection, TimesAtOneKilohertz) {
  const CollisionRun r = synthetic(1e-3, 0.262);
  ASSERT_TRUE(r.contact);
  EXPECT_NEAR(r.contact_s, 0.2525, 1e-9);
  EXPECT_NEAR(r.first_force_s, 0.253, 1e-9);
  ASSERT_TRUE(r.stopped);
  EXPECT_TRUE(r.detected);
  EXPECT_NEAR(r.outputs_off_s, 0.262, 1e-9);
  EXPECT_NEAR(r.detection_s(), 0.0095, 1e-9);
  EXPECT_NEAR(r.currents_off_s, 0.264, 1e-9);
  EXPECT_NEAR(r.motors_still_s, 0.267, 1e-9);
  EXPECT_NEAR(r.max_penetration_m, 0.2 * 0.0095, 1e-9);
  EXPECT_NEAR(r.peak_force_n, 2e4 * 0.2 * 0.0095, 1e-6);
  EXPECT_NEAR(r.force_at_stop_n, r.peak_force_n, 1e-6);
}

TEST(ExperimentDetection, ContactBetweenCyclesAtOneHundredHertz) {
  // Cycles every 7.5 ms: the contact at 0.2525 s falls between those at 0.2475 and 0.255.
  const CollisionRun r = synthetic(0.0075, 0.3);
  ASSERT_TRUE(r.contact);
  EXPECT_NEAR(r.contact_s, 0.2525, 1e-9);
  EXPECT_NEAR(r.first_force_s, 0.255, 1e-9);
  EXPECT_NEAR(r.outputs_off_s, 0.3, 1e-9);
  EXPECT_NEAR(r.detection_s(), 0.0475, 1e-9);
}

TEST(ExperimentDetection, AMotionThatEndsIsNotADetection) {
  CollisionRun r = synthetic(1e-3, 0.262);
  for (CycleRecord& c : r.records)
    if (c.state == protocol::State::Alarm) c.state = protocol::State::Idle;
  analyse_collision(r);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.detected);
}

TEST(ExperimentDetection, NoContactNoTimes) {
  CollisionRun r = synthetic(1e-3, 0.1);  // stopped at z = 0.58, above the table
  EXPECT_FALSE(r.contact);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.peak_force_n, 0);
}

TEST(ExperimentDetection, PenetrationOfASphereAndAHalfSpace) {
  const sim::Obstacle s = sim::sphere(Vec3<double>{{0.5, 0.1, 0.6}}, 0.025);
  EXPECT_NEAR(penetration_m(s, {0.5, 0.1, 0.6}), 0.025, 1e-15);
  EXPECT_NEAR(penetration_m(s, {0.5, 0.1, 0.63}), -0.005, 1e-15);
  const sim::Obstacle h = sim::half_space(Vec3<double>{{0, 0, 0.55}}, Vec3<double>{{0, 0, 2}});
  EXPECT_NEAR(penetration_m(h, {1, 2, 0.54}), 0.01, 1e-15);
  EXPECT_NEAR(penetration_m(h, {1, 2, 0.56}), -0.01, 1e-15);
}

}  // namespace
}  // namespace tendril::host::experiments
