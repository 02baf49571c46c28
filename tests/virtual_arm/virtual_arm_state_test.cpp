// The virtual arm's states end to end: the calibration guard, jogging (and what the plant
// reports while the L298N chops), feed hold and resume, stop, the emergency-stop latch, the
// gripper with an object, and parameters kept across a controller restart.
#include <gtest/gtest.h>

#include <string>

#include "arm_session.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::sim {
namespace {

using test::ArmSession;

TEST(VirtualArmState, MotionNeedsCalibration) {
  ArmSession s(0, false);
  const std::string r = s.reply("move 400 0 500 100");
  EXPECT_EQ(r.rfind("error 405 not_calibrated", 0), 0u) << r;
  EXPECT_EQ(s.reply("calibrate"), "ok");  // at rest in the calibration posture
  EXPECT_EQ(s.reply("move 400 0 500 100"), "ok");
  EXPECT_TRUE(s.run_until("event motion_complete", 5));
}

// Jogging at 50 % turns the motor forward at about half speed; with ENABLE chopped at 20 kHz
// the plant reports the mean over a whole PWM period (positive, above the back-EMF), not the
// off-time's -(Vs + 1.8 V).
TEST(VirtualArmState, JogTurnsForwardAndThePlantReportsPwmMeans) {
  ArmSession s;
  EXPECT_EQ(s.reply("jog 2 + 50"), "ok");
  s.run(0.3);
  const AxisState& a = s.state().axis[1];
  EXPECT_GT(a.axis_rad_s, 0.5);  // about half the unloaded 1.76 rad/s
  EXPECT_LT(a.axis_rad_s, 1.2);
  EXPECT_GT(a.terminal_v, a.back_emf_v);  // the motor is driven forward
  EXPECT_GT(a.mean_current_a, 0.0);
  EXPECT_NEAR(a.terminal_v, 0.5 * 22.6, 1.5);  // the drive map: half of full drive
  EXPECT_EQ(s.reply("jog 2 0"), "ok");
  s.run(1.0);
  EXPECT_TRUE(s.motors_still());
  EXPECT_TRUE(s.bridges_off());
}

// Ending a jog brakes the motors to rest, as a fault does: a coasting rotor (the motor's
// own inertia behind a 280:1 worm) carries the joint on by 22.8 deg after a full-speed jog and
// is still turning 0.5 s later; braked, it stops within 1.1 deg (jog 1 0 and stop alike).
TEST(VirtualArmState, EndingAJogBrakesTheMotorToRest) {
  for (const char* end : {"jog 1 0", "stop"}) {
    ArmSession s;
    EXPECT_EQ(s.reply("jog 1 + 100"), "ok");
    s.run(0.3);
    const double at_stop = s.state().axis[0].axis_rad;
    EXPECT_GT(s.state().axis[0].axis_rad_s, 1.0) << end;  // near the unloaded 1.76 rad/s
    EXPECT_EQ(s.reply(end), "ok");
    s.run(0.5);
    const double run_on_deg = (s.state().axis[0].axis_rad - at_stop) * 180.0 / 3.14159265358979;
    EXPECT_GT(run_on_deg, 0.0) << end;
    EXPECT_LT(run_on_deg, 4.0) << end;
    EXPECT_TRUE(s.motors_still()) << end;
    s.run(0.5);
    EXPECT_TRUE(s.bridges_off()) << end;  // the brake released once the motor stood still
    EXPECT_EQ(s.controller().state(), protocol::State::Idle) << end;
    EXPECT_EQ(s.last_alarm(), "") << end;
    EXPECT_EQ(s.reply("move 450 0 500 100"), "ok") << end;  // a motion starts from there
    EXPECT_TRUE(s.run_until("event motion_complete", 5)) << end;
  }
}

TEST(VirtualArmState, FeedHoldAndResumeStayOnThePath) {
  ArmSession s;
  EXPECT_EQ(s.reply("move 475 0 450 100"), "ok");  // 1.5 s straight down
  s.run(0.5);
  s.realtime('!');
  s.run(0.6);
  EXPECT_EQ(s.controller().state(), protocol::State::Holding);
  const double z = s.state().endpoint_m[2];
  EXPECT_LT(z, 0.58);
  EXPECT_GT(z, 0.47);
  s.run(0.5);
  EXPECT_NEAR(s.state().endpoint_m[2], z, 0.0005);  // held
  EXPECT_NEAR(s.state().endpoint_m[0], 0.475, 0.001);
  s.realtime('~');
  ASSERT_TRUE(s.run_until("event motion_complete", 4));
  EXPECT_NEAR(s.state().endpoint_m[2], 0.450, 0.001);
  EXPECT_EQ(s.last_alarm(), "");
}

TEST(VirtualArmState, StopEndsTheMotionAtRest) {
  ArmSession s;
  EXPECT_EQ(s.reply("move 475 0 450 100"), "ok");
  EXPECT_EQ(s.reply("move 475 100 450 100"), "ok");  // queued
  s.run(0.5);
  EXPECT_EQ(s.reply("stop"), "ok");
  s.run(1.0);
  EXPECT_EQ(s.controller().state(), protocol::State::Idle);
  EXPECT_EQ(s.controller().queued(), 0u);
  EXPECT_TRUE(s.motors_still());
  EXPECT_TRUE(s.bridges_off());
  EXPECT_GT(s.state().endpoint_m[2], 0.455);  // short of the first target
  EXPECT_EQ(s.last_alarm(), "");
}

TEST(VirtualArmState, EstopLatchesUntilClear) {
  ArmSession s;
  EXPECT_EQ(s.reply("move 475 0 450 100"), "ok");
  s.run(0.4);
  s.realtime(0x18);
  s.run(1.0);
  EXPECT_EQ(s.last_alarm().rfind("event alarm 501", 0), 0u) << s.last_alarm();
  EXPECT_TRUE(s.bridges_off());
  EXPECT_TRUE(s.motors_still());
  const std::string r = s.reply("move 400 0 500 100");
  EXPECT_EQ(r.rfind("error 500", 0), 0u) << r;
  EXPECT_EQ(s.reply("clear"), "ok");
  EXPECT_EQ(s.controller().state(), protocol::State::Idle);
  EXPECT_EQ(s.reply("move 400 0 500 100"), "ok");  // from where it stopped
  EXPECT_TRUE(s.run_until("event motion_complete", 5));
}

TEST(VirtualArmState, GripperHoldsAnObjectAndItsMassLoadsTheArm) {
  ArmSession s;
  ASSERT_TRUE(s.plant().place_object(0.030, 0.25));
  EXPECT_EQ(s.reply("gripper close"), "ok");
  s.run(0.6);
  EXPECT_NEAR(s.state().endpoint_mass_kg, 0.16 + 0.25, 1e-9);
  EXPECT_EQ(s.reply("move 475 100 550 150"), "ok");
  ASSERT_TRUE(s.run_until("event motion_complete", 5));
  EXPECT_EQ(s.last_alarm(), "");
  EXPECT_NEAR(s.state().endpoint_m[1], 0.100, 0.001);
  EXPECT_EQ(s.reply("gripper open"), "ok");
  s.run(0.6);
  EXPECT_NEAR(s.state().endpoint_mass_kg, 0.16, 1e-9);  // released
}

TEST(VirtualArmState, ParametersSurviveAControllerRestart) {
  ArmSession s;
  EXPECT_EQ(s.reply("set pid2_kp 12.5"), "ok");
  EXPECT_EQ(s.reply("set collision_v 6"), "ok");
  s.arm().restart_controller();
  s.run(0.2);
  EXPECT_EQ(s.controller().state(), protocol::State::Uncalibrated);
  bool seen = false;
  for (const std::string& l : s.send("get pid2_kp"))
    seen = seen || l.find("12.5") != std::string::npos;
  EXPECT_TRUE(seen);
  EXPECT_DOUBLE_EQ(s.controller().params()[controller::ParamId::CollisionV], 6.0);
  EXPECT_DOUBLE_EQ(s.controller().params()[controller::ParamId::Pid1Kp], 20.0);  // default
}

// A reader that does not take the output: once the reply buffer is full the arm takes no more
// input and pushes no reports (they wait); nothing is dropped, and once the output is taken
// the rest of the input is answered.
TEST(VirtualArmState, AFullReplyBufferHoldsInputBackAndDropsNothing) {
  VirtualArmOptions o;
  o.calibrated = true;
  o.output_capacity = 4096;
  VirtualArm arm(o);
  arm.take_output();
  const std::string queries(500, '?');
  const std::size_t took = arm.feed(queries.data(), queries.size(), arm.now_us());
  EXPECT_GT(took, 0u);
  EXPECT_LT(took, queries.size()) << "input held back";
  EXPECT_TRUE(arm.output_full());
  const std::size_t held = arm.pending_output().size();
  arm.send_line("report 100");  // typed in-process: taken whatever the buffer holds
  arm.run_for(0.5);             // 50 reports due
  EXPECT_EQ(arm.feed(queries.data() + took, queries.size() - took, arm.now_us()), 0u);
  EXPECT_LE(arm.pending_output().size(), held + 64) << "no reports while full (only `ok`)";
  std::string out = arm.take_output();
  std::size_t fed = took;
  while (fed < queries.size()) {
    fed += arm.feed(queries.data() + fed, queries.size() - fed, arm.now_us());
    out += arm.take_output();
  }
  arm.send_line("report 0");
  out += arm.take_output();
  std::size_t statuses = 0;
  for (std::size_t at = 0; (at = out.find("status ", at)) != std::string::npos; ++at) ++statuses;
  EXPECT_EQ(statuses, queries.size()) << "every query answered once";
}

// The emergency stop does not wait behind a reply buffer nobody reads.
TEST(VirtualArmState, TheEmergencyStopActsWhileTheReplyBufferIsFull) {
  VirtualArmOptions o;
  o.calibrated = true;
  o.output_capacity = 1024;
  VirtualArm arm(o);
  arm.send_line("jog 1 + 50");
  arm.run_for(0.1);
  const std::string queries(100, '?');
  arm.feed(queries.data(), queries.size(), arm.now_us());
  ASSERT_TRUE(arm.output_full());
  EXPECT_EQ(arm.feed("\x18", 1, arm.now_us()), 0u) << "held back like any other byte";
  ASSERT_TRUE(arm.urgent('\x18'));
  EXPECT_FALSE(arm.urgent('?')) << "a status query needs room for its reply";
  arm.feed_urgent('\x18', arm.now_us());
  EXPECT_EQ(arm.controller().state(), protocol::State::Alarm);
  EXPECT_EQ(arm.controller().status().fault, Status::EmergencyStop);
}

}  // namespace
}  // namespace tendril::sim
