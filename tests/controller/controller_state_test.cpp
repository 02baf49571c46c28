// The worm-arm controller's state machine: what each state accepts and refuses (with the
// codes), calibration, jogging, the emergency stop latch and clear.
#include <gtest/gtest.h>

#include "fake_arm.hpp"

namespace tendril::controller {
namespace {

using protocol::State;
using protocol::Verb;

template <typename T>
class ControllerState : public ::testing::Test {};
TYPED_TEST_SUITE(ControllerState, test::Scalars);

TYPED_TEST(ControllerState, PowersUpUncalibratedWithOutputsOffAndABootEvent) {
  test::Rig<TypeParam> rig;
  rig.begin();
  EXPECT_EQ(rig.ctl.state(), State::Uncalibrated);
  EXPECT_GE(rig.hal.offs, 1);
  EXPECT_FALSE(rig.hal.enabled);
  ASSERT_EQ(rig.events.size(), 1u);
  EXPECT_EQ(rig.events[0].kind, protocol::EventKind::Boot);
  EXPECT_EQ(rig.events[0].status, Status::Ok);
  EXPECT_FALSE(rig.ctl.status().calibrated);
}

TYPED_TEST(ControllerState, UncalibratedRefusesMotionButAllowsJogCalibrateParametersGripper) {
  test::Rig<TypeParam> rig;
  rig.begin();
  rig.run(0.15);
  EXPECT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::NotCalibrated);
  EXPECT_EQ(rig.send(Verb::Joints, {0, 90, -90}).status, Status::NotCalibrated);
  EXPECT_EQ(rig.send(Verb::Run, {}, 0).status, Status::NotCalibrated);
  EXPECT_EQ(rig.send(Verb::Point, {10}, 0).status, Status::NotCalibrated);
  EXPECT_EQ(rig.send(Verb::Status).status, Status::Ok);
  EXPECT_EQ(rig.send(Verb::Get, {}, 0, 0, "loop_hz").status, Status::Ok);
  EXPECT_EQ(rig.send(Verb::Get, {}, 0, 0, "no_such").status, Status::UnknownParameter);
  EXPECT_EQ(rig.set("jog_duty_pct", 40).status, Status::Ok);
  EXPECT_EQ(rig.send(Verb::Gripper, {}, 0).status, Status::Ok);  // close
  EXPECT_EQ(rig.hal.gripper_us, 1000);
  EXPECT_EQ(rig.send(Verb::Gripper, {}, 1).status, Status::Ok);  // open
  EXPECT_EQ(rig.hal.gripper_us, 2000);
  EXPECT_EQ(rig.send(Verb::Stop).status, Status::Ok);
  EXPECT_EQ(rig.send(Verb::Clear).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Uncalibrated);
  EXPECT_EQ(rig.hal.writes, 0);  // nothing was driven
  EXPECT_EQ(rig.send(Verb::Jog, {}, 1, +1).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Jogging);
  EXPECT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::NotCalibrated);
  EXPECT_EQ(rig.send(Verb::Calibrate).status, Status::NotAllowed);  // a motor is driven
  rig.run(0.05);
  EXPECT_EQ(rig.send(Verb::Jog, {}, 1, 0).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Uncalibrated);
  // The motor coasts to a stop; calibration waits for the encoders to be still.
  const protocol::Reply<TypeParam> moving = rig.send(Verb::Calibrate);
  EXPECT_EQ(moving.status, Status::NotAllowed);
  EXPECT_EQ(moving.detail.index, 1);
  rig.run(0.5);
  EXPECT_EQ(rig.send(Verb::Calibrate).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
}

TYPED_TEST(ControllerState, CalibrationResetsTheEncodersAtTheCanonicalPosture) {
  test::Rig<TypeParam> rig;
  rig.hal.axis[0].theta =
      0.3;  // the arm is not where the counts say (power-up counts are arbitrary)
  rig.calibrated();
  const auto s = rig.ctl.status();
  EXPECT_TRUE(s.calibrated);
  EXPECT_NEAR(s.joints_deg[0], 0, 1e-3);
  EXPECT_NEAR(s.joints_deg[1], 90, 1e-3);
  EXPECT_NEAR(s.joints_deg[2], -90, 1e-3);
  EXPECT_NEAR(s.position_mm[0], 475, 1e-2);
  EXPECT_NEAR(s.position_mm[2], 600, 1e-2);
  EXPECT_NEAR(s.target_mm[0], 475, 1e-2);
  EXPECT_EQ(rig.send(Verb::Calibrate).status, Status::Ok);  // again, at rest: allowed
}

TYPED_TEST(ControllerState, JogTurnsOneMotorEachWayAtItsDuty) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  for (u8 m = 1; m <= 3; ++m) {
    for (i8 dir : {i8(+1), i8(-1)}) {
      const double before[3] = {rig.hal.axis[0].theta, rig.hal.axis[1].theta,
                                rig.hal.axis[2].theta};
      ASSERT_EQ(rig.send(Verb::Jog, {30}, m, dir).status, Status::Ok);
      EXPECT_EQ(rig.ctl.state(), State::Jogging);
      rig.run(0.3);
      // Steady speed ~ K x 30 % x 22 V = 0.48 rad/s: about 0.1 rad in 0.3 s.
      for (int i = 0; i < 3; ++i) {
        const double moved = rig.hal.axis[i].theta - before[i];
        if (i == m - 1) {
          EXPECT_GT(moved * dir, 0.08) << "motor " << int(m) << " dir " << int(dir);
          EXPECT_LT(moved * dir, 0.16);
        } else {
          EXPECT_LT(std::fabs(moved), 1e-4)
              << "motor " << i + 1 << " moved while jogging " << int(m);
        }
      }
      ASSERT_EQ(rig.send(Verb::Jog, {}, m, 0).status, Status::Ok);
      EXPECT_EQ(rig.ctl.state(), State::Idle);
      EXPECT_FALSE(rig.hal.enabled);
      rig.run(0.3);
    }
  }
  // The target follows the jog: the measured pose becomes the next motion's start.
  const auto s = rig.ctl.status();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.target_joints_deg[i], s.joints_deg[i], 0.05);
}

TYPED_TEST(ControllerState, JogValidatesMotorAndDutyAndStopsOnStopOrFeedHold) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  EXPECT_EQ(rig.send(Verb::Jog, {}, 4, +1).status, Status::InvalidArgument);
  EXPECT_EQ(rig.send(Verb::Jog, {}, 0, +1).status, Status::InvalidArgument);
  EXPECT_EQ(rig.send(Verb::Jog, {150}, 1, +1).status, Status::InvalidArgument);
  EXPECT_EQ(rig.send(Verb::Jog, {0}, 1, +1).status, Status::InvalidArgument);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  ASSERT_EQ(rig.send(Verb::Jog, {}, 2, -1).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Jog, {}, 3, +1).status, Status::Ok);  // two motors at once
  rig.run(0.1);
  EXPECT_EQ(rig.send(Verb::Jog, {}, 2, 0).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Jogging);  // motor 3 still jogs
  EXPECT_EQ(rig.send(Verb::Stop).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  ASSERT_EQ(rig.send(Verb::Jog, {}, 1, +1).status, Status::Ok);
  rig.ctl.realtime(protocol::Realtime::FeedHold, rig.now);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  EXPECT_FALSE(rig.hal.enabled);
}

TYPED_TEST(ControllerState, MovingRefusesJogCalibratePointAndRestOnlySettings) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 100, 600}).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Moving);
  EXPECT_EQ(rig.send(Verb::Jog, {}, 1, +1).status, Status::NotAllowed);
  EXPECT_EQ(rig.send(Verb::Calibrate).status, Status::NotAllowed);
  EXPECT_EQ(rig.send(Verb::Point, {5}, 0).status, Status::NotAllowed);
  EXPECT_EQ(rig.set("loop_hz", 100).status, Status::NotAllowed);
  EXPECT_EQ(rig.set("j1_max_deg", 30).status, Status::NotAllowed);
  EXPECT_EQ(rig.set("pid1_kp", 3.0).status, Status::Ok);  // gains: at any time, bumpless
  EXPECT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::Ok);  // queued behind
  EXPECT_EQ(rig.ctl.status().queued, 1);
  EXPECT_TRUE(rig.run_until([&] { return rig.idle(); }, 10));
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 2);
}

TYPED_TEST(ControllerState, EmergencyStopLatchesUntilClearAndRefusesEveryMotion) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 100, 600}).status, Status::Ok);
  rig.run(0.2);
  EXPECT_TRUE(rig.hal.enabled);
  rig.ctl.realtime(protocol::Realtime::EmergencyStop, rig.now);
  rig.drain();
  EXPECT_EQ(rig.ctl.state(), State::Alarm);
  EXPECT_FALSE(rig.hal.enabled);
  EXPECT_EQ(rig.ctl.status().fault, Status::EmergencyStop);
  EXPECT_EQ(rig.events.back().kind, protocol::EventKind::AlarmRaised);
  EXPECT_EQ(rig.events.back().status, Status::EmergencyStop);
  EXPECT_EQ(rig.ctl.queued(), 0u);
  const long writes = rig.hal.writes;
  for (Verb v : {Verb::Move, Verb::Joints}) {
    const auto r = rig.send(v, {475, 0, 600});
    EXPECT_EQ(r.status, Status::AlarmLatched);
    EXPECT_EQ(r.detail.value, 501);  // names the latched fault
  }
  EXPECT_EQ(rig.send(Verb::Run, {}, 0).status, Status::AlarmLatched);
  EXPECT_EQ(rig.send(Verb::Point, {5}, 0).status, Status::AlarmLatched);
  EXPECT_EQ(rig.send(Verb::Jog, {}, 1, +1).status, Status::AlarmLatched);
  EXPECT_EQ(rig.send(Verb::Calibrate).status, Status::AlarmLatched);
  EXPECT_EQ(rig.send(Verb::Gripper, {}, 1).status, Status::AlarmLatched);
  EXPECT_EQ(rig.send(Verb::Stop).status, Status::Ok);
  EXPECT_EQ(rig.send(Verb::Status).status, Status::Ok);
  EXPECT_EQ(rig.set("pid1_kp", 15).status, Status::Ok);  // parameters stay settable
  rig.run(0.5);
  EXPECT_EQ(rig.hal.writes, writes);  // nothing driven while latched
  EXPECT_EQ(rig.ctl.state(), State::Alarm);
  // A second fault does not replace the estop as the latched reason.
  rig.hal.glitch[0] = 5000;
  rig.run(0.01);
  EXPECT_EQ(rig.ctl.status().fault, Status::EmergencyStop);
  rig.hal.glitch[0] = 0;
  rig.run(0.01);
  EXPECT_EQ(rig.send(Verb::Clear).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  EXPECT_EQ(rig.ctl.status().fault, Status::Ok);
  // The estop verb latches the same way.
  EXPECT_EQ(rig.send(Verb::Estop).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Alarm);
  EXPECT_EQ(rig.ctl.status().fault, Status::EmergencyStop);
  rig.send(Verb::Clear);
  // After clear the arm moves again from where it stopped.
  ASSERT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::Ok);
  EXPECT_TRUE(rig.run_until([&] { return rig.idle(); }, 10));
  const auto p = rig.true_endpoint();  // in position: every axis within 0.05 deg
  EXPECT_NEAR(p[0], 0.475, 1e-3);
  EXPECT_NEAR(p[1], 0.0, 1e-3);
  EXPECT_NEAR(p[2], 0.600, 1e-3);
}

TYPED_TEST(ControllerState, CommandsAnswerGracefullyWhatTheSessionNormallyHandles) {
  test::Rig<TypeParam> rig;
  rig.begin();
  for (Verb v : {Verb::Help, Verb::Info, Verb::Params, Verb::Status, Verb::Report}) {
    EXPECT_EQ(rig.send(v).status, Status::Ok);
  }
  EXPECT_STREQ(rig.ctl.arm_name(), "worm3dof");
  EXPECT_EQ(rig.ctl.loop_hz(), TypeParam(1000));
  EXPECT_EQ(rig.ctl.loop_period_us(), 1000u);
  EXPECT_EQ(rig.send(static_cast<Verb>(99)).status, Status::UnknownCommand);
}

}  // namespace
}  // namespace tendril::controller
