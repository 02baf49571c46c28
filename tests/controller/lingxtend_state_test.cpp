// The LingXtend controller's states, commands and faults on six fake servos: calibrate, joint
// moves at both loop rates, the segmented PID's segments, every bus fault ending in a quick
// stop and an alarm naming the servo, the limit and following-error monitors, clear refused
// while a drive reports a fault, and malformed protocol lines that move nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lingxtend_rig.hpp"

namespace tendril::controller::test {
namespace {

using protocol::State;

template <typename T>
class LxState : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LxState, Scalars);

double deg(double r) {
  return r * 180.0 / 3.14159265358979323846;
}

TYPED_TEST(LxState, CalibrateLearnsTheDriveOffsetsAtTheReferencePose) {
  using T = TypeParam;
  LxRig<T> r;
  EXPECT_EQ(r.c.state(), State::Uncalibrated);
  r.cycle();
  EXPECT_TRUE(r.has_line("event boot lingxtend"));
  EXPECT_EQ(r.reply("joints 300 800 0 90 0 0").rfind("error 405 not_calibrated", 0), 0u);
  r.run(0.05);
  EXPECT_EQ(r.reply("calibrate"), "ok");
  EXPECT_EQ(r.c.state(), State::Idle);
  const lingxtend::Inputs<T> ref = lingxtend_reference_pose<T>();
  for (usize i = 0; i < 6; ++i) EXPECT_NEAR(r.c.measured()[i], ref[i], 1e-5) << i;
  // Holding there: nothing drifts in a second.
  r.run(1.0);
  for (usize i = 0; i < 6; ++i) EXPECT_NEAR(r.c.measured()[i], ref[i], 1e-4) << i;
}

// A step with a time before the last one is ignored: the arm's motion time must not leap by
// the clock's range.
TYPED_TEST(LxState, AStepEarlierThanTheLastIsIgnored) {
  using T = TypeParam;
  LxRig<T> r;
  r.run(0.05);
  ASSERT_EQ(r.reply("calibrate"), "ok");
  ASSERT_EQ(r.reply("joints 300 800 0 60 0 0"), "ok");
  r.run(0.2);
  const auto before = r.c.status();
  r.c.step(r.now - 5000);  // 5 ms back
  const auto after = r.c.status();
  EXPECT_EQ(after.state, before.state);
  EXPECT_EQ(after.time_s, before.time_s) << "the controller's time did not move";
  for (usize i = 0; i < 6; ++i) EXPECT_EQ(after.target_joints[i], before.target_joints[i]) << i;
  EXPECT_FALSE(r.has_line("event alarm"));
  r.run(0.1);
  EXPECT_GT(r.c.status().time_s, before.time_s);
}

TYPED_TEST(LxState, UncalibratedDrivesHoldWhereTheyStood) {
  using T = TypeParam;
  LxRig<T> r;
  r.run(0.05);
  const T joint = r.hal.position[3], slider = r.hal.position[0];
  // Pushed away (a sag, a knock): the drives are held at where they stood, not where they are.
  r.hal.position[3] += T(0.05);
  r.hal.position[0] += T(0.01);
  r.run(1.5);
  EXPECT_EQ(r.c.state(), State::Uncalibrated);
  EXPECT_NEAR(r.hal.position[3], joint, 1e-4);
  EXPECT_NEAR(r.hal.position[0], slider, 2e-4);
}

// A drive that has not answered at power-up is held where it first reports, never sent to the
// zero its silence reads as; a bus fault at power-up is an alarm at once.
TYPED_TEST(LxState, PowerUpWithADriveNotYetAnsweringOrABusFault) {
  using T = TypeParam;
  FakeServos<T> hal;
  const T q[6] = {T(0.2), T(0.7), T(0), T(1.5), T(0), T(0)};
  T off[6];
  for (int i = 0; i < 6; ++i) off[i] = static_cast<T>(k_offsets[i]);
  hal.place(q, off);
  hal.absent[3] = true;
  LingxtendController<T, FakeServos<T>> c(hal);
  c.begin(0);
  u32 now = 0;
  const T p3 = hal.position[3];
  for (int k = 0; k < 200; ++k) {
    if (k == 100) hal.absent[3] = false;
    now += c.loop_period_us();
    c.step(now);
    ASSERT_NEAR(hal.position[3], p3, 1e-5) << k;
  }
  EXPECT_EQ(c.state(), State::Uncalibrated);
  FakeServos<T> bad;
  bad.place(q, off);
  bad.next_report = BusReport{Status::ServoTimeout, 5, 0};
  LingxtendController<T, FakeServos<T>> d(bad);
  d.begin(0);
  EXPECT_EQ(d.state(), State::Alarm);
  EXPECT_EQ(d.fault().status, Status::ServoTimeout);
  EXPECT_EQ(d.fault().detail.index, 6);
  EXPECT_EQ(bad.quick_stops, 1);
}

TYPED_TEST(LxState, CalibrateAtAGivenPose) {
  using T = TypeParam;
  const lingxtend::Inputs<T> at{{T(0.25), T(0.8), T(0.2), T(1.2), T(-0.1), T(0.3)}};
  LxRig<T> r(at);
  EXPECT_EQ(r.reply("calibrate 250 800 11.459156 68.754936 -5.729578 17.188734"), "ok");
  for (usize i = 0; i < 6; ++i) EXPECT_NEAR(r.c.measured()[i], at[i], 1e-5) << i;
  // A pose outside the limits is refused, naming the input.
  LxRig<T> q;
  EXPECT_EQ(q.reply("calibrate 200 1100 0 90 0 0"),
            "error 201 joint_limit: slider 2 at 1100.00 mm beyond its limit 1016.00 mm");
  EXPECT_FALSE(q.c.calibrated());
}

TYPED_TEST(LxState, JointsReachTheirTargetAtBothLoopRates) {
  using T = TypeParam;
  for (const char* hz : {"60", "1000"}) {
    LxRig<T> r;
    EXPECT_EQ(r.reply(std::string("set loop_hz ") + hz), "ok");
    EXPECT_EQ(r.reply("calibrate"), "ok");
    EXPECT_EQ(r.reply("joints 350 900 20 60 -15 30"), "ok");
    EXPECT_EQ(r.c.state(), State::Moving);
    EXPECT_EQ(r.reply("joints 350 900 20 60 -15 30").rfind("error 404 not_allowed", 0), 0u);
    const u32 writes0 = static_cast<u32>(r.hal.writes);
    const u32 steps0 = r.steps;
    ASSERT_TRUE(r.run_until_idle(10, 1.5));
    EXPECT_EQ(static_cast<u32>(r.hal.writes) - writes0, r.steps - steps0) << "a write per cycle";
    EXPECT_TRUE(r.has_line("event motion_complete"));
    const lingxtend::Inputs<T> q = r.plant();
    EXPECT_NEAR(q[0], 0.35, 5e-4) << hz;
    EXPECT_NEAR(q[1], 0.90, 5e-4) << hz;
    EXPECT_NEAR(deg(q[2]), 20, 0.05) << hz;
    EXPECT_NEAR(deg(q[3]), 60, 0.05) << hz;
    EXPECT_NEAR(deg(q[4]), -15, 0.05) << hz;
    EXPECT_NEAR(deg(q[5]), 30, 0.05) << hz;
    // Sliders are driven in velocity mode, the joints in position mode.
    EXPECT_EQ(r.hal.last[0].mode, ServoMode::Velocity);
    EXPECT_EQ(r.hal.last[1].mode, ServoMode::Velocity);
    for (int i = 2; i < 6; ++i) EXPECT_EQ(r.hal.last[i].mode, ServoMode::Position);
  }
}

TYPED_TEST(LxState, SliderGainsFollowTheRailDistanceToGo) {
  using T = TypeParam;
  LxRig<T> r;
  EXPECT_EQ(r.reply("set speed_pct 100"), "ok");
  EXPECT_EQ(r.reply("calibrate"), "ok");
  // Slider 1 from 200 to 750 mm (550 mm to go), slider 2 from 700 to 1000 mm (300 mm): the
  // segments [500, 1212] and [10, 500] mm at the start, the docking one [0, 10] at the end.
  EXPECT_EQ(r.reply("joints 750 1000 0 90 0 0"), "ok");
  r.run(0.003);
  EXPECT_EQ(r.c.slider_segment(0), 2u);
  EXPECT_EQ(r.c.slider_segment(1), 1u);
  bool middle = false;
  ASSERT_TRUE(r.run_until_idle(10, 0.3, [&] { middle |= r.c.slider_segment(0) == 1; }));
  EXPECT_TRUE(middle);
  EXPECT_EQ(r.c.slider_segment(0), 0u);
  EXPECT_EQ(r.c.slider_segment(1), 0u);
}

// Every kind of bus fault, on every servo, mid-motion: quick stop at once and on every cycle
// after, the alarm latched naming the servo and the code, refused motion until clear.
TYPED_TEST(LxState, EveryBusFaultQuickStopsAndNamesTheServo) {
  using T = TypeParam;
  const Status codes[4] = {Status::ServoTimeout, Status::ServoFault, Status::BusOverload,
                           Status::MalformedFrame};
  const char* names[6] = {"slider 1", "slider 2", "theta1", "theta2", "theta3", "theta4"};
  for (Status s : codes) {
    for (u8 axis = 0; axis < 6; ++axis) {
      LxRig<T> r;
      r.reply("calibrate");
      r.reply("joints 300 900 30 60 10 20");
      r.run(0.2);
      ASSERT_EQ(r.c.state(), State::Moving);
      r.hal.next_report =
          BusReport{s, axis, static_cast<u16>(s == Status::ServoFault ? 0x2310 : 0)};
      const int qs = r.hal.quick_stops;
      r.cycle();
      EXPECT_GE(r.hal.quick_stops, qs + 1) << status_name(s);
      EXPECT_EQ(r.c.state(), State::Alarm);
      EXPECT_EQ(r.c.fault().status, s);
      EXPECT_EQ(r.c.fault().detail.index, axis + 1);
      const std::string head = "event alarm " + std::to_string(status_code(s)) + " " +
                               status_name(s) + ": " + names[axis];
      EXPECT_TRUE(r.has_line(head)) << head;
      if (s == Status::ServoFault) {
        EXPECT_TRUE(r.has_line("error code 0x2310"));
      }
      r.run(0.05);
      EXPECT_GE(r.hal.quick_stops, qs + 1 + static_cast<int>(0.05 * 1000) - 1);
      EXPECT_EQ(r.reply("joints 300 900 30 60 10 20").rfind("error 500 alarm_latched", 0), 0u);
      if (s == Status::BusOverload || s == Status::MalformedFrame) {
        // The bus reported it within 200 ms: it may still be going on.
        EXPECT_EQ(r.reply("clear").rfind("error " + std::to_string(status_code(s)), 0), 0u);
        r.run(0.2);
      }
      // The fault is gone: clear brings the arm to Idle where the quick stop left it.
      EXPECT_EQ(r.reply("clear"), "ok");
      EXPECT_EQ(r.c.state(), State::Idle);
      r.run(0.05);
      EXPECT_EQ(r.reply("joints 300 900 30 60 10 20"), "ok");
    }
  }
}

// `clear` resets the drives' faults and answers once they are enabled; a fault whose cause
// persists through the reset refuses it, naming the drive and its code.
TYPED_TEST(LxState, ClearResetsADriveFaultOrIsRefusedWhileItsCausePersists) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.hal.fault_bit[4] = true;
  r.hal.fault_cause[4] = true;
  r.hal.fault_code[4] = 0x7500;
  r.cycle();
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_TRUE(
      r.has_line("event alarm 601 servo_fault: theta3 servo reports a fault, error code "
                 "0x7500"));
  const int enables = r.hal.enables;
  EXPECT_EQ(r.reply("clear"),
            "error 601 servo_fault: clear refused: theta3 servo reports a fault, error code "
            "0x7500");
  EXPECT_EQ(r.hal.enables, enables + 1) << "a fault reset was tried";
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_TRUE(r.hal.stopped) << "quick-stopped again";
  // The cause gone, the reset clears the fault: idle and ready at once.
  r.hal.fault_cause[4] = false;
  EXPECT_EQ(r.reply("clear"), "ok");
  EXPECT_EQ(r.c.state(), State::Idle);
  EXPECT_FALSE(r.hal.fault_bit[4]);
  EXPECT_EQ(r.reply("joints 300 900 30 60 10 20"), "ok");
}

// A drive that does not answer refuses `clear` at once, naming it; nothing is enabled.
TYPED_TEST(LxState, ClearIsRefusedWhileADriveIsSilent) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.hal.next_report = BusReport{Status::ServoTimeout, 0, 0};
  r.hal.absent[0] = true;
  r.cycle();
  ASSERT_EQ(r.c.state(), State::Alarm);
  const int enables = r.hal.enables;
  const std::string refused = r.reply("clear");
  EXPECT_EQ(refused.rfind("error 600 servo_timeout: clear refused: slider 1", 0), 0u) << refused;
  EXPECT_EQ(r.hal.enables, enables);
  EXPECT_EQ(r.c.state(), State::Alarm);
  r.hal.absent[0] = false;
  r.run(0.05);
  EXPECT_EQ(r.c.state(), State::Alarm) << "a drive's return clears nothing by itself";
  EXPECT_EQ(r.hal.enables, enables);
  EXPECT_EQ(r.reply("clear"), "ok");
  EXPECT_EQ(r.c.state(), State::Idle);
}

// Lines that arrive while `clear` waits are answered in order after it; an `estop` among them
// acts at once and fails the clear.
TYPED_TEST(LxState, LinesDuringADeferredClearWaitTheirTurnAndAnEstopActsAtOnce) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.reply("estop");
  r.cycle();  // its event goes out
  ASSERT_EQ(r.c.state(), State::Alarm);
  std::vector<std::string> got = r.send("clear");
  EXPECT_TRUE(got.empty());
  ASSERT_TRUE(r.c.clearing());
  got = r.send("status");
  EXPECT_TRUE(got.empty()) << "held";
  const std::size_t before = r.sink.lines.size();
  r.cycle();
  // clear's ok, then the held status's line and ok.
  ASSERT_EQ(r.sink.lines.size(), before + 3);
  EXPECT_EQ(r.sink.lines[before], "ok");
  EXPECT_EQ(r.sink.lines[before + 1].rfind("status state=idle", 0), 0u) << r.sink.lines[before + 1];
  EXPECT_EQ(r.sink.lines[before + 2], "ok");
  // Again, with an estop arriving while the clear waits.
  r.reply("estop");
  r.cycle();
  r.send("clear");
  ASSERT_TRUE(r.c.clearing());
  const int stops = r.hal.quick_stops;
  r.send("estop");
  EXPECT_GT(r.hal.quick_stops, stops) << "the estop acted before its turn";
  EXPECT_FALSE(r.c.clearing());
  const std::size_t at = r.sink.lines.size();
  r.cycle();
  std::vector<std::string> out;  // the replies, without the alarm's event
  for (std::size_t i = at; i < r.sink.lines.size(); ++i)
    if (r.sink.lines[i].rfind("event", 0) != 0) out.push_back(r.sink.lines[i]);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].rfind("error 501 emergency_stop", 0), 0u) << out[0];
  EXPECT_EQ(out[1], "ok");  // the estop's own reply, in its turn
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_EQ(r.c.fault().status, Status::EmergencyStop);
}

// A host that falls silent while the arm moves: after link_timeout_ms a controlled stop along
// the path, then alarm 515; 0 turns the deadman off.
TYPED_TEST(LxState, ASilentHostGetsAControlledStopThenAlarm515) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  ASSERT_EQ(r.reply("set speed_pct 5"), "ok");
  ASSERT_EQ(r.reply("joints 500 1000 0 90 0 0"), "ok");
  r.host_silent = true;
  r.run(0.9);
  EXPECT_EQ(r.c.state(), State::Moving) << "within the timeout";
  const T cruise = std::fabs(r.hal.velocity[1]);
  EXPECT_GT(cruise, T(0.03));
  for (int k = 0; k < 3000 && r.c.state() != State::Alarm; ++k) r.cycle();
  // Braked along the path first: at rest, or nearly, when the alarm is raised.
  EXPECT_LT(std::fabs(r.hal.velocity[1]), cruise / 10);
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_EQ(r.c.fault().status, Status::LinkTimeout);
  EXPECT_TRUE(r.has_line("event alarm 515 link_timeout"));
  EXPECT_LT(r.c.measured()[1], T(0.99)) << "stopped short of its target";
  // Off: the same silence runs the motion to its end.
  LxRig<T> q;
  q.reply("calibrate");
  ASSERT_EQ(q.reply("set link_timeout_ms 0"), "ok");
  ASSERT_EQ(q.reply("joints 300 800 0 90 0 0"), "ok");
  q.host_silent = true;
  EXPECT_TRUE(q.run_until_idle(20));
  EXPECT_EQ(q.c.state(), State::Idle);
}

// While `clear` waits, 4 entries are held in their order, a line the reader refused among
// them; the lines after are refused in their turn, never answered ahead of it.
TYPED_TEST(LxState, WhatArrivesBeyondTheHeldLinesIsRefusedInItsTurn) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.reply("estop");
  r.cycle();
  const std::string too_long(120, 'x');
  EXPECT_TRUE(r.send("clear").empty());
  EXPECT_TRUE(r.send("status").empty());
  EXPECT_TRUE(r.send(too_long).empty()) << "the reader's refusal waits its turn too";
  EXPECT_TRUE(r.send("status").empty());
  EXPECT_TRUE(r.send("status").empty());
  EXPECT_TRUE(r.send("status").empty()) << "beyond the 4 held: refused in its turn";
  EXPECT_TRUE(r.send(too_long).empty());
  const std::size_t at = r.sink.lines.size();
  r.cycle();
  std::vector<std::string> got(r.sink.lines.begin() + static_cast<long>(at), r.sink.lines.end());
  ASSERT_EQ(got.size(), 10u);
  EXPECT_EQ(got[0], "ok");  // clear
  EXPECT_EQ(got[1].rfind("status state=idle", 0), 0u) << got[1];
  EXPECT_EQ(got[2], "ok");
  EXPECT_EQ(got[3].rfind("error 402 line_too_long", 0), 0u) << got[3];
  EXPECT_EQ(got[4].rfind("status state=idle", 0), 0u) << got[4];
  EXPECT_EQ(got[5], "ok");
  EXPECT_EQ(got[6].rfind("status state=idle", 0), 0u) << got[6];
  EXPECT_EQ(got[7], "ok");
  for (int i = 8; i < 10; ++i) {
    EXPECT_EQ(got[i],
              "error 403 queue_full: 4 lines wait for a reply already: this line was not run");
  }
}

// A fault of the bus as a whole (no drive named: a foreign node's storm, a line from the
// adapter that is no frame) reads as the bus's, not as a servo's.
TYPED_TEST(LxState, ABusFaultNamingNoServoReadsAsTheBus) {
  using T = TypeParam;
  const struct {
    Status s;
    const char* line;
  } cases[] = {
      {Status::MalformedFrame,
       "event alarm 603 malformed_frame: bus received input that is not a frame"},
      {Status::BusOverload,
       "event alarm 602 bus_overload: bus frame storm, over the bus capacity"},
      {Status::ServoTimeout, "event alarm 600 servo_timeout: bus: the drives stopped answering"},
  };
  for (const auto& k : cases) {
    LxRig<T> r;
    r.reply("calibrate");
    r.hal.next_report = BusReport{k.s, k_servo_axes, 0};
    r.cycle();
    EXPECT_EQ(r.c.state(), State::Alarm);
    EXPECT_TRUE(r.has_line(k.line)) << k.line;
  }
}

// A motion while a drive is not in "operation enabled" (still coming up, or switched off by
// its own panel) is refused naming the drive, not the controller's state.
TYPED_TEST(LxState, AMotionWhileADriveIsNotEnabledNamesTheDrive) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.hal.enabled = false;
  r.cycle();
  EXPECT_EQ(r.reply("joints 200 700 0 90 0 0"),
            "error 404 not_allowed: slider 1 servo is not in operation enabled");
  r.hal.enabled = true;
  r.cycle();
  EXPECT_EQ(r.reply("joints 200 700 0 90 0 0"), "ok");
}

TYPED_TEST(LxState, NonFiniteFeedbackIsAFault) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.hal.nan_position[3] = true;
  r.cycle();
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_GE(r.hal.quick_stops, 1);
  EXPECT_TRUE(
      r.has_line("event alarm 518 encoder_implausible: theta2 reports a value that is not finite"));
}

TYPED_TEST(LxState, MeasuredLimitsAndFollowingErrorRaiseTheAlarm) {
  using T = TypeParam;
  {
    LxRig<T> r;
    r.reply("calibrate");
    // Theta3 pushed past its range (90 deg) by more than the 2 deg margin, and held there.
    r.hal.stuck[4] = true;
    r.hal.position[4] = static_cast<T>(k_offsets[4] + 93.0 * 3.14159265358979 / 180);
    r.cycle();
    EXPECT_EQ(r.c.state(), State::Alarm);
    EXPECT_TRUE(
        r.has_line("event alarm 510 soft_limit: theta3 at 93.00 deg beyond its limit "
                   "90.00 deg"));
  }
  {
    LxRig<T> r;
    r.reply("calibrate");
    // The carriages pushed together: gap 10 mm, the minimum 20 mm.
    r.hal.position[1] = static_cast<T>(k_offsets[1] + 0.2 + 0.196 + 0.010);
    r.hal.position[0] = static_cast<T>(k_offsets[0] + 0.2);
    r.cycle();
    EXPECT_TRUE(
        r.has_line("event alarm 510 soft_limit: slider gap at 10.00 mm below its limit "
                   "20.00 mm"));
  }
  {
    LxRig<T> r;
    r.reply("calibrate");
    r.hal.stuck[2] = true;  // theta1's drive does not follow
    r.reply("joints 200 700 60 90 0 0");
    r.run(3);
    EXPECT_EQ(r.c.state(), State::Alarm);
    EXPECT_EQ(r.c.fault().status, Status::FollowingError);
    EXPECT_TRUE(r.has_line("event alarm 512 following_error: theta1 lags 5."));
    EXPECT_TRUE(r.has_line(" deg, limit 5.00 deg"));
  }
}

TYPED_TEST(LxState, EstopLatchesAndStopsEveryCycle) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.reply("joints 300 900 30 60 10 20");
  r.run(0.1);
  r.session.receive(0x18, r.now);
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_EQ(r.c.fault().status, Status::EmergencyStop);
  const int qs = r.hal.quick_stops;
  r.run(0.01);
  EXPECT_EQ(r.hal.quick_stops, qs + 10);
  // A later fault does not replace the estop as the latched reason.
  r.hal.next_report = BusReport{Status::ServoTimeout, 2, 0};
  r.cycle();
  EXPECT_EQ(r.c.fault().status, Status::EmergencyStop);
}

TYPED_TEST(LxState, StopEndsAMotionAlongItsPath) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.reply("joints 500 1000 60 30 20 40");
  r.run(0.4);
  EXPECT_EQ(r.reply("stop"), "ok");
  r.run(0.5);
  EXPECT_EQ(r.c.state(), State::Idle);
  // Stopped short of the target, at rest.
  EXPECT_LT(r.plant()[0], T(0.49));
  for (usize i = 0; i < 6; ++i) EXPECT_NEAR(r.c.setpoint_rate()[i], 0, 1e-9);
  EXPECT_FALSE(r.has_line("event motion_complete"));
}

TYPED_TEST(LxState, FeedHoldAndResume) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.reply("joints 500 1000 60 30 20 40");
  r.run(0.3);
  r.session.receive('!', r.now);
  r.run(0.5);
  EXPECT_EQ(r.c.state(), State::Holding);
  const T s1 = r.plant()[0];
  r.run(0.3);
  EXPECT_NEAR(r.plant()[0], s1, 1e-3);
  r.session.receive('~', r.now);
  ASSERT_TRUE(r.run_until_idle(20, 1.5));
  EXPECT_NEAR(r.plant()[0], 0.5, 5e-4);
  EXPECT_TRUE(r.has_line("event motion_complete"));
}

// Lines that do not parse, or ask for what cannot be, are refused and nothing moves.
TYPED_TEST(LxState, MalformedLinesAreRefusedAndNothingMoves) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  r.run(0.1);
  const lingxtend::Inputs<T> before = r.c.setpoint();
  const struct {
    const char* line;
    const char* reply;
  } cases[] = {
      {"move 300 200",
       "error 100 invalid_argument: move takes 3 to 6 arguments, 2 given (move X Y "
       "Z [PITCH ROLL] [MODE])"},
      {"move 300 200 400 fast",
       "error 100 invalid_argument: move MODE: 'fast' is not scurve or linear10"},
      {"move 300 2x0 400", "error 100 invalid_argument: move Y_mm: '2x0' is not a number"},
      {"joints 1 2 3 4 5",
       "error 100 invalid_argument: joints takes 6 arguments, 5 given (joints "
       "S1 S2 TH1 TH2 TH3 TH4)"},
      {"joints 1 2 3 4 5 nan", "error 100 invalid_argument: joints TH4_deg: 'nan' is not a number"},
      {"duck 1 2 3",
       "error 100 invalid_argument: duck takes 6 arguments, 3 given (duck X Y Z "
       "BAR_Z BAR_X0 BAR_X1)"},
      {"flyto 1 2 3", "error 400 unknown_command: 'flyto' is not a command (help lists them)"},
      {"jog 1 +", "error 400 unknown_command: 'jog' is not a command (help lists them)"},
      {"move 300 200 400*00", "error 401 bad_checksum: sent *00, the text's is *"},
      {"base 1 2", "error 100 invalid_argument: base takes 3 arguments, 2 given (base X Y YAW)"},
      {"rotate",
       "error 100 invalid_argument: rotate takes 1 or 2 arguments, 0 given (rotate "
       "SWEEP [PITCH_CHANGE])"},
      {"set loop_hz 5", "error 100 invalid_argument: loop_hz 5 outside [20, 2000] Hz"},
      {"get no_such",
       "error 406 unknown_parameter: 'no_such' is not a parameter (params lists "
       "them)"},
      {"joints 200 1250 0 90 0 0",
       "error 201 joint_limit: slider 2 at 1250.00 mm beyond its limit 1016.00 mm"},
      {"joints 200 700 0 90 95 0",
       "error 201 joint_limit: theta3 at 95.00 deg beyond its limit 90.00 deg"},
      {"joints 200 410 0 90 0 0",
       "error 201 joint_limit: slider gap at 14.00 mm below its limit 20.00 mm"},
      {"move 300 200 2000",
       "error 200 out_of_reach: target puts the linkage apex 2000.00 mm high, above its highest "},
      {"move 300 200 0",
       "error 200 out_of_reach: target puts the linkage apex 0.00 mm high, below its lowest "},
      {"move 300 1500 400", "error 200 out_of_reach: target lies "},
  };
  for (const auto& k : cases) {
    const std::string got = r.reply(k.line);
    EXPECT_EQ(got.rfind(k.reply, 0), 0u) << k.line << " -> " << got;
    r.run(0.02);
    EXPECT_EQ(r.c.state(), State::Idle) << k.line;
  }
  std::string long_line(120, 'x');
  EXPECT_EQ(r.reply(long_line).rfind("error 402 line_too_long", 0), 0u);
  r.run(0.2);
  for (usize i = 0; i < 6; ++i) EXPECT_NEAR(r.c.setpoint()[i], before[i], 1e-6) << i;
  EXPECT_FALSE(r.has_line("event motion_complete"));
}

TYPED_TEST(LxState, StatusAndParams) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  const std::vector<std::string> s = r.send("status");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].rfind("status state=idle cal=1 q=200.00,700.00,0.00,90.00,0.00,0.00 p=", 0), 0u)
      << s[0];
  EXPECT_NE(s[0].find(" fault=none hold=0 base=0.00,0.00,0.00 t="), std::string::npos) << s[0];
  const std::vector<std::string> p = r.send("params");
  EXPECT_EQ(p.size(), lx::k_param_count + 1);
  EXPECT_EQ(r.send("get seg2_kp")[0], "param seg2_kp 10 1/s [0, 200]");
  EXPECT_EQ(r.reply("set seg2_kp 12"), "ok");
  EXPECT_EQ(r.send("get seg2_kp")[0], "param seg2_kp 12 1/s [0, 200]");
  const std::vector<std::string> i = r.send("info");
  EXPECT_EQ(i[0], "info arm lingxtend");
  EXPECT_EQ(i[3], "info loop_hz 1000");
  const std::vector<std::string> h = r.send("help");
  EXPECT_EQ(h.size(), protocol::lx::k_help_lines + 1);
  EXPECT_EQ(h[9],
            "help move X Y Z [PITCH ROLL] [MODE]: tool tip along a line (mm, deg; "
            "scurve|linear10)");
}

}  // namespace
}  // namespace tendril::controller::test
