// The worm-arm controller's motions on the fake plant: moves and joint moves reach their
// targets, infeasible ones are refused before anything moves, the queue, point mode, stop,
// feed hold and resume, reduced speed, the stored trajectories, both loop rates, both
// controller structures and the clock's wrap.
#include <gtest/gtest.h>

#include <cmath>

#include "fake_arm.hpp"

namespace tendril::controller {
namespace {

using protocol::State;
using protocol::Verb;

template <typename T>
class ControllerMotion : public ::testing::Test {};
TYPED_TEST_SUITE(ControllerMotion, test::Scalars);

double dist(const Vec3<double>& a, double x, double y, double z) {
  return std::sqrt((a[0] - x) * (a[0] - x) + (a[1] - y) * (a[1] - y) + (a[2] - z) * (a[2] - z));
}

// Every axis in position (0.05 deg) puts the endpoint within 1 mm of the target.
constexpr double k_endpoint_tol_m = 1e-3;

TYPED_TEST(ControllerMotion, MoveReachesItsTargetAndReportsMotionComplete) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {400, 150, 500, 200}).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Moving);
  double peak_speed = 0;
  Vec3<double> last = rig.true_endpoint();
  ASSERT_TRUE(rig.run_until(
      [&] {
        const Vec3<double> p = rig.true_endpoint();
        peak_speed = std::max(peak_speed, dist(p, last[0], last[1], last[2]) / 1e-3);
        last = p;
        return rig.idle();
      },
      5));
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 1);
  const protocol::Event<TypeParam>& e = rig.events.back();
  EXPECT_EQ(e.status, Status::Ok);
  EXPECT_LE(std::fabs(double(e.detail.value)), 0.05);  // worst axis error (deg) at completion
  EXPECT_LT(dist(rig.true_endpoint(), 0.400, 0.150, 0.500), k_endpoint_tol_m);
  EXPECT_LT(peak_speed, 0.2 * 1.1);  // the requested 200 mm/s, with the loop's overshoot
  EXPECT_GT(peak_speed, 0.2 * 0.9);
  const auto s = rig.ctl.status();
  EXPECT_NEAR(s.position_mm[0], 400, 1);
  EXPECT_NEAR(s.position_mm[1], 150, 1);
  EXPECT_NEAR(s.position_mm[2], 500, 1);
  EXPECT_FALSE(rig.hal.enabled);  // idle: motors off, the worm gears hold
}

TYPED_TEST(ControllerMotion, TheArmFollowsTheStraightLine) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, -200, 450, 250}).status, Status::Ok);
  double off_line = 0;
  const double a[3] = {0.475, 0, 0.6}, b[3] = {0.475, -0.2, 0.45};
  ASSERT_TRUE(rig.run_until(
      [&] {
        const Vec3<double> p = rig.true_endpoint();
        double d[3], ab[3], t = 0, n2 = 0;
        for (int i = 0; i < 3; ++i) {
          ab[i] = b[i] - a[i];
          d[i] = p[i] - a[i];
          t += d[i] * ab[i];
          n2 += ab[i] * ab[i];
        }
        t /= n2;
        const double x = p[0] - (a[0] + t * ab[0]), y = p[1] - (a[1] + t * ab[1]),
                     z = p[2] - (a[2] + t * ab[2]);
        off_line = std::max(off_line, std::sqrt(x * x + y * y + z * z));
        return rig.idle();
      },
      5));
  EXPECT_LT(off_line, 1e-3);  // tracking with feed-forward at 1 kHz: under a millimetre
}

TYPED_TEST(ControllerMotion, JointMoveIsSynchronisedAndReachesItsJoints) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Joints, {20, 70, -60, 40}).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Moving);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 5));
  const auto s = rig.ctl.status();
  EXPECT_NEAR(s.joints_deg[0], 20, 0.06);
  EXPECT_NEAR(s.joints_deg[1], 70, 0.06);
  EXPECT_NEAR(s.joints_deg[2], -60, 0.11);  // theta3 = A3 - A2: two axes' tolerances
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 1);
  // A joint target outside a soft range is refused, naming the joint, value and bound.
  const auto r = rig.send(Verb::Joints, {50, 90, -90});
  EXPECT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.detail.index, 1);
  EXPECT_NEAR(r.detail.value, 50, 1e-3);
  EXPECT_NEAR(r.detail.limit, 45, 1e-3);
}

TYPED_TEST(ControllerMotion, InfeasibleMovesAreRefusedBeforeAnyOutputChanges) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  const long offs = rig.hal.offs;
  // The first sample out of range names the joint: on the way up to z = 1500 mm the elbow
  // straightens past theta3's -35 deg long before the links run out of reach.
  auto r = rig.send(Verb::Move, {475, 0, 1500});
  EXPECT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.detail.index, 3);
  EXPECT_NEAR(r.detail.limit, -35, 1e-3);
  // Inside the links' reach but past theta3's -35 deg (the wrist 580 mm from the shoulder).
  r = rig.send(Verb::Move, {720, 0, 500});
  EXPECT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.detail.index, 3);
  EXPECT_GT(r.detail.value, -35);
  EXPECT_NEAR(r.detail.limit, -35, 1e-3);
  // Past the base's +-45 deg.
  r = rig.send(Verb::Move, {300, 400, 600});
  EXPECT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.detail.index, 1);
  EXPECT_NEAR(r.detail.limit, 45, 1e-3);
  EXPECT_EQ(rig.send(Verb::Move, {475, 0}).status, Status::InvalidArgument);
  EXPECT_EQ(rig.send(Verb::Move, {475, 0, 600, -5}).status, Status::InvalidArgument);
  EXPECT_EQ(rig.send(Verb::Move, {NAN, 0, 600}).status, Status::InvalidArgument);
  rig.run(0.2);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  EXPECT_EQ(rig.hal.writes, 0);
  EXPECT_FALSE(rig.hal.enabled);
  EXPECT_EQ(rig.hal.offs, offs);
  EXPECT_EQ(rig.ctl.queued(), 0u);
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 0);
}

TYPED_TEST(ControllerMotion, SoftLimitsNarrowThePlanningRanges) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.set("j1_max_deg", 10).status, Status::Ok);
  const auto r = rig.send(Verb::Move, {475, 150, 600});  // theta1 = 17.5 deg
  EXPECT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.detail.index, 1);
  EXPECT_NEAR(r.detail.limit, 10, 1e-3);
  EXPECT_EQ(rig.send(Verb::Move, {475, 50, 600}).status, Status::Ok);
}

TYPED_TEST(ControllerMotion, TheQueueHoldsEightMotionsAndRunsThemInOrder) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  // The first starts at once; eight more wait.
  for (int k = 0; k < 9; ++k) {
    const double y = (k % 2 == 0) ? 20 : -20;
    ASSERT_EQ(rig.send(Verb::Move, {475, y, 600, 400}).status, Status::Ok) << k;
  }
  EXPECT_EQ(rig.ctl.status().queued, 8);
  const auto full = rig.send(Verb::Move, {475, 0, 600});
  EXPECT_EQ(full.status, Status::QueueFull);
  EXPECT_EQ(full.detail.value, 8);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 10));
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 9);
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, 0.020, 0.600), k_endpoint_tol_m);
}

TYPED_TEST(ControllerMotion, PointModeStepsTheHeldTargetAndRefusesUnreachableOnes) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Point, {10}, 0).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Holding);
  ASSERT_EQ(rig.send(Verb::Point, {-15}, 2).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Point, {5}, 1).status, Status::Ok);
  rig.run(1.0);
  EXPECT_EQ(rig.ctl.state(), State::Holding);  // still position-controlled on the target
  EXPECT_TRUE(rig.hal.enabled);
  EXPECT_LT(dist(rig.true_endpoint(), 0.485, 0.005, 0.585), 0.5e-3);
  const auto s = rig.ctl.status();
  EXPECT_NEAR(s.target_mm[0], 485, 1e-2);
  EXPECT_NEAR(s.target_mm[2], 585, 1e-2);
  // A step out of the workspace is refused and the target stays.
  const auto r = rig.send(Verb::Point, {800}, 0);
  EXPECT_EQ(r.status, Status::OutOfReach);
  EXPECT_EQ(rig.send(Verb::Point, {5}, 7).status, Status::InvalidArgument);
  rig.run(0.3);
  EXPECT_LT(dist(rig.true_endpoint(), 0.485, 0.005, 0.585), 0.5e-3);
  // A move from point mode starts once the point is at rest; stop returns to idle.
  ASSERT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::Ok);
  EXPECT_EQ(rig.send(Verb::Point, {5}, 0).status, Status::NotAllowed);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 5));
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, 0.0, 0.600), k_endpoint_tol_m);
  ASSERT_EQ(rig.send(Verb::Point, {20}, 1).status, Status::Ok);
  rig.run(0.05);
  EXPECT_EQ(rig.send(Verb::Stop).status, Status::Ok);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 2));
  EXPECT_FALSE(rig.hal.enabled);
}

TYPED_TEST(ControllerMotion, StopDeceleratesOnThePathAndClearsTheQueue) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 200, 600, 300}).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Move, {475, -200, 600}).status, Status::Ok);
  rig.run(0.5);
  const double y_at_stop = rig.true_endpoint()[1];
  EXPECT_EQ(rig.send(Verb::Stop).status, Status::Ok);
  EXPECT_EQ(rig.ctl.queued(), 0u);
  EXPECT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::NotAllowed);  // while stopping
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 2));
  const Vec3<double> p = rig.true_endpoint();
  EXPECT_GT(p[1], y_at_stop);      // went on a little, braking
  EXPECT_LT(p[1], 0.2);            // and stopped short of the target
  EXPECT_NEAR(p[0], 0.475, 1e-3);  // on the line
  EXPECT_NEAR(p[2], 0.600, 1e-3);
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 0);
  rig.run(0.2);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  // The next move starts where the arm stopped.
  ASSERT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::Ok);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 5));
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, 0.0, 0.600), k_endpoint_tol_m);
}

TYPED_TEST(ControllerMotion, FeedHoldStopsOnThePathAndResumeFinishesTheMotion) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 200, 600, 300}).status, Status::Ok);
  rig.run(0.4);
  rig.ctl.realtime(protocol::Realtime::FeedHold, rig.now);
  EXPECT_TRUE(rig.ctl.status().feed_hold);
  ASSERT_TRUE(rig.run_until([&] { return rig.ctl.state() == State::Holding; }, 2));
  rig.run(0.3);
  const Vec3<double> held = rig.true_endpoint();
  rig.run(0.5);
  EXPECT_LT(dist(rig.true_endpoint(), held[0], held[1], held[2]), 1e-4);  // holding still
  EXPECT_NEAR(held[0], 0.475, 1e-3);
  EXPECT_NEAR(held[2], 0.600, 1e-3);
  EXPECT_GT(held[1], 0.05);
  EXPECT_LT(held[1], 0.2);
  EXPECT_TRUE(rig.hal.enabled);
  EXPECT_EQ(rig.ctl.speed_scale(), TypeParam(0));
  // Queued while held: it waits for resume.
  ASSERT_EQ(rig.send(Verb::Move, {475, 0, 600, 300}).status, Status::Ok);
  rig.run(0.2);
  EXPECT_EQ(rig.ctl.state(), State::Holding);
  rig.ctl.realtime(protocol::Realtime::Resume, rig.now);
  EXPECT_FALSE(rig.ctl.status().feed_hold);
  EXPECT_EQ(rig.ctl.state(), State::Moving);
  ASSERT_TRUE(
      rig.run_until([&] { return rig.count(protocol::EventKind::MotionComplete) == 1; }, 5));
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, 0.2, 0.600), k_endpoint_tol_m);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 5));
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 2);
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, 0.0, 0.600), k_endpoint_tol_m);
}

TYPED_TEST(ControllerMotion, ReducedModeCapsTheEndpointSpeedAt250) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Reduced, {}, 1).status, Status::Ok);
  EXPECT_TRUE(rig.ctl.status().reduced_speed);
  ASSERT_EQ(rig.send(Verb::Move, {475, 250, 500, 600}).status, Status::Ok);  // asks for 600
  double peak = 0;
  Vec3<double> last = rig.true_endpoint();
  ASSERT_TRUE(rig.run_until(
      [&] {
        const Vec3<double> p = rig.true_endpoint();
        peak = std::max(peak, dist(p, last[0], last[1], last[2]) / 1e-3);
        last = p;
        return rig.idle();
      },
      5));
  EXPECT_LT(peak, 0.250 * 1.05);
  EXPECT_GT(peak, 0.250 * 0.9);
  // Turned on during a faster move: the motion slows down along its path, no alarm.
  ASSERT_EQ(rig.send(Verb::Reduced, {}, 0).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Move, {475, -250, 600, 600}).status, Status::Ok);
  rig.run(0.4);
  ASSERT_EQ(rig.send(Verb::Reduced, {}, 1).status, Status::Ok);
  rig.run(0.5);
  last = rig.true_endpoint();
  rig.run(0.01);
  EXPECT_LT(dist(rig.true_endpoint(), last[0], last[1], last[2]) / 0.01, 0.250 * 1.05);
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 5));
  EXPECT_EQ(rig.ctl.status().fault, Status::Ok);
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, -0.25, 0.600), k_endpoint_tol_m);
}

// The tracking error while the stored circle runs: largest distance between the endpoint
// target and the plant's endpoint, and the largest axis following error.
template <typename T>
void run_circle(test::Rig<T>& rig, double& max_err_m, double& max_axis_err_deg,
                double& max_residual) {
  ASSERT_EQ(rig.send(Verb::Run, {}, static_cast<u8>(protocol::RunShape::CircleXy)).status,
            Status::Ok);
  max_err_m = max_axis_err_deg = max_residual = 0;
  bool tracked = false;
  ASSERT_TRUE(rig.run_until(
      [&] {
        if (rig.ctl.state() == State::Tracking) {
          tracked = true;
          const Vec3<T> t = rig.ctl.endpoint_target_m();
          max_err_m = std::max(max_err_m, dist(rig.true_endpoint(), t[0], t[1], t[2]));
          for (int i = 0; i < 3; ++i) {
            max_axis_err_deg = std::max(
                max_axis_err_deg,
                std::fabs(double(rig.ctl.axis_setpoint_rad()[i] - rig.ctl.axis_measured_rad()[i])) *
                    180 / M_PI);
            max_residual =
                std::max(max_residual, std::fabs(double(rig.ctl.collision_residual_v(i))));
          }
        }
        return rig.idle() || rig.ctl.state() == State::Alarm;
      },
      8));
  EXPECT_TRUE(tracked);
  EXPECT_EQ(rig.ctl.status().fault, Status::Ok);
}

TYPED_TEST(ControllerMotion, RunCircleXyTracksTheStoredCircle) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  double err, axis_err, residual;
  run_circle(rig, err, axis_err, residual);
  // The approach to (625, 0, 600), then one revolution at 471 mm/s, starting and ending at rest.
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 1);
  EXPECT_LT(err, 1.5e-3);
  EXPECT_LT(axis_err, 0.2);
  EXPECT_LT(residual, 2.5);  // half the 5 V collision threshold: normal tracking never trips it
  EXPECT_LT(dist(rig.true_endpoint(), 0.625, 0.0, 0.600), k_endpoint_tol_m);
}

TYPED_TEST(ControllerMotion, RunsTheOtherStoredShapesAndRefusesThePapersXzCircle) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  const long writes = rig.hal.writes;
  const auto xz = rig.send(Verb::Run, {}, static_cast<u8>(protocol::RunShape::CircleXz));
  EXPECT_EQ(xz.status, Status::JointLimit);  // theta3 would reach -33.7 deg
  EXPECT_EQ(xz.detail.index, 3);
  EXPECT_NEAR(xz.detail.limit, -35, 1e-3);
  EXPECT_GT(xz.detail.value, -35);
  EXPECT_EQ(rig.hal.writes, writes);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  EXPECT_EQ(rig.send(Verb::Run, {}, 9).status, Status::InvalidArgument);
  for (auto shape : {protocol::RunShape::CircleYz, protocol::RunShape::Square}) {
    ASSERT_EQ(rig.send(Verb::Run, {}, static_cast<u8>(shape)).status, Status::Ok);
    bool tracked = false;
    ASSERT_TRUE(rig.run_until(
        [&] {
          tracked = tracked || rig.ctl.state() == State::Tracking;
          return rig.idle() || rig.ctl.state() == State::Alarm;
        },
        10));
    EXPECT_TRUE(tracked);
    EXPECT_EQ(rig.ctl.status().fault, Status::Ok);
  }
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 2);
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, -0.1, 0.5), k_endpoint_tol_m);  // the square's corner
}

TYPED_TEST(ControllerMotion, BothLoopRatesAndBothControllerStructuresReachTheTarget) {
  for (double hz : {100.0, 1000.0}) {
    for (int structure : {0, 1}) {
      test::Rig<TypeParam> rig;
      rig.calibrated();
      ASSERT_EQ(rig.set("loop_hz", hz).status, Status::Ok);
      ASSERT_EQ(rig.set("controller", structure).status, Status::Ok);
      if (structure == 1) {
        // The paper's PD has no feed-forward: it lags by v / (K kp) on a ramp, and ends off
        // target by whatever the deadband and minimum duty leave; allow for both.
        ASSERT_EQ(rig.set("follow_err_deg", 20).status, Status::Ok);
      }
      EXPECT_EQ(rig.ctl.loop_period_us(), static_cast<u32>(1e6 / hz));
      ASSERT_EQ(rig.send(Verb::Move, {450, 100, 550, 150}).status, Status::Ok);
      ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 6))
          << hz << " Hz, structure " << structure;
      EXPECT_EQ(rig.ctl.status().fault, Status::Ok);
      const double tol = structure == 0 ? k_endpoint_tol_m : 3e-3;
      EXPECT_LT(dist(rig.true_endpoint(), 0.450, 0.100, 0.550), tol)
          << hz << " Hz, structure " << structure;
    }
  }
}

TYPED_TEST(ControllerMotion, RunCircleAtThePapersHundredHertz) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.set("loop_hz", 100).status, Status::Ok);
  double err, axis_err, residual;
  run_circle(rig, err, axis_err, residual);
  EXPECT_LT(err, 3e-3);
  EXPECT_LT(axis_err, 0.5);
  EXPECT_LT(residual, 2.5);
}

TYPED_TEST(ControllerMotion, TheClockWrapsWithoutAGlitch) {
  test::Rig<TypeParam> rig(0xFFFFFFFFu - 300000u);  // wraps 0.3 s in
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 150, 600, 300}).status, Status::Ok);
  double max_axis_err = 0;
  ASSERT_TRUE(rig.run_until(
      [&] {
        for (int i = 0; i < 3; ++i)
          max_axis_err = std::max(max_axis_err, std::fabs(double(rig.ctl.axis_setpoint_rad()[i] -
                                                                 rig.ctl.axis_measured_rad()[i])));
        return rig.idle();
      },
      5));
  EXPECT_LT(rig.now, 0x80000000u);  // it did wrap
  EXPECT_EQ(rig.ctl.status().fault, Status::Ok);
  EXPECT_LT(max_axis_err * 180 / M_PI, 0.2);
  EXPECT_LT(dist(rig.true_endpoint(), 0.475, 0.150, 0.600), k_endpoint_tol_m);
  EXPECT_GT(rig.ctl.status().time_s, TypeParam(0.3));
}

}  // namespace
}  // namespace tendril::controller
