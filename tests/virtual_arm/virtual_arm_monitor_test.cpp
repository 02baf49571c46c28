// Every safety monitor end to end: a fault injected into the plant, the alarm code it raises,
// and the arm stopped (no bridge drives, every motor still, the worm gears holding).
//
// Contact with an obstacle is timed from the plant's contact force to the cycle that turned
// the outputs off, in simulated time at 1 kHz.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "arm_session.hpp"
#include "tendril/sim/obstacle.hpp"

namespace tendril::sim {
namespace {

using test::ArmSession;

constexpr double k_pi = 3.14159265358979323846;

// The alarm named `code` was raised, and within a second every motor has stopped with no
// current; the arm then stays where it stopped.
void expect_stopped_by(ArmSession& s, const std::string& code) {
  EXPECT_EQ(s.last_alarm().rfind("event alarm " + code, 0), 0u) << s.last_alarm();
  EXPECT_EQ(s.controller().state(), protocol::State::Alarm);
  s.run(1.0);
  EXPECT_TRUE(s.bridges_off()) << code;
  EXPECT_TRUE(s.motors_still()) << code;
  const auto q = s.state().joints_rad;
  s.run(0.5);
  for (usize j = 0; j < 3; ++j) {
    EXPECT_NEAR(s.state().joints_rad[j], q[j], 1e-5) << code << " joint " << j;  // belts settle
  }
}

// Runs until the alarm; returns (outputs off) - (first contact force), s.
double contact_to_stop_s(ArmSession& s, double limit_s) {
  double contact = -1, stop = -1;
  s.arm().on_cycle([&](const CycleView& v) {
    const double t = static_cast<double>(v.time_us) * 1e-6;
    if (contact < 0 && test::norm3(v.plant.state().contact_force_n) > 0) contact = t;
    if (stop < 0 && v.controller.state() == protocol::State::Alarm) stop = t;
  });
  s.run_until("event alarm", limit_s);
  s.arm().on_cycle(nullptr);
  EXPECT_GT(contact, 0);
  EXPECT_GT(stop, contact);
  return stop - contact;
}

TEST(VirtualArmMonitor, SoftLimitStopsAJogPastTheRange) {
  ArmSession s;
  ASSERT_EQ(s.reply("set j1_max_deg 10"), "ok");
  EXPECT_EQ(s.reply("jog 1 + 40"), "ok");
  ASSERT_TRUE(s.run_until("event alarm", 3));
  EXPECT_NE(s.last_alarm().find("J1"), std::string::npos) << s.last_alarm();
  expect_stopped_by(s, "510");
  // Tripped 1 deg past the limit, then braked to rest at 11.6 deg (coasting: 15.6 deg).
  EXPECT_LT(s.state().joints_rad[0] * 180 / k_pi, 12.0);
}

TEST(VirtualArmMonitor, SpeedLimitInReducedModeStopsAFastJog) {
  ArmSession s;
  ASSERT_EQ(s.reply("joints 0 60 -50 50"), "ok");  // reach out: 625 mm from the base axis
  ASSERT_TRUE(s.run_until("event motion_complete", 4));
  ASSERT_EQ(s.reply("reduced on"), "ok");
  EXPECT_EQ(s.reply("jog 1 + 100"), "ok");  // about 1.6 rad/s: 1 m/s at the endpoint
  ASSERT_TRUE(s.run_until("event alarm", 2));
  expect_stopped_by(s, "511");
}

TEST(VirtualArmMonitor, FollowingErrorWhenAJamSlowsAnAxis) {
  ArmSession s;
  ASSERT_EQ(s.reply("set collision_v 44"), "ok");  // let the lag, not the effort, trip
  ASSERT_EQ(s.reply("set stall_ms 5000"), "ok");
  ASSERT_EQ(s.reply("run circle xy"), "ok");
  s.run(1.5);
  s.plant().set_jam_nm(0, 40.0);  // the base bearing seizes partly
  ASSERT_TRUE(s.run_until("event alarm", 2));
  EXPECT_NE(s.last_alarm().find("axis 1"), std::string::npos) << s.last_alarm();
  expect_stopped_by(s, "512");
}

// Jogging is open loop (no collision residual): a seized joint shows as a stall.
TEST(VirtualArmMonitor, StallWhenJoggingASeizedJoint) {
  ArmSession s;
  s.plant().set_locked(1, true);
  EXPECT_EQ(s.reply("jog 2 + 80"), "ok");
  ASSERT_TRUE(s.run_until("event alarm", 2));
  EXPECT_NE(s.last_alarm().find("motor 2"), std::string::npos) << s.last_alarm();
  expect_stopped_by(s, "513");
}

TEST(VirtualArmMonitor, StallWhenJoggingIntoAJam) {
  ArmSession s;
  s.plant().set_jam_nm(2, 200.0);
  EXPECT_EQ(s.reply("jog 3 - 80"), "ok");
  ASSERT_TRUE(s.run_until("event alarm", 2));
  expect_stopped_by(s, "513");
}

// Measured at 1 kHz: 13 ms (sphere at 60 deg round the XY circle, 0.45 m/s), 15 ms (at 200
// deg), with 1 kg 16 and 17 ms.
TEST(VirtualArmMonitor, CollisionDuringTheCircleStopsWithin20ms) {
  for (double deg : {60.0, 200.0}) {
    for (double kg : {0.0, 1.0}) {
      ArmSession s(kg);
      const double a = deg * k_pi / 180;
      s.plant().add_obstacle(
          sphere(Vec3<double>{{0.475 + 0.170 * std::cos(a), 0.170 * std::sin(a), 0.600}}, 0.030));
      ASSERT_EQ(s.reply("run circle xy"), "ok");
      const double latency = contact_to_stop_s(s, 5);
      EXPECT_LE(latency, 0.020) << deg << " deg, " << kg << " kg";
      expect_stopped_by(s, "514");
    }
  }
}

// Into a table at 100 mm/s: the effort grows only as fast as the contact force (k v, 2 kN/s),
// measured 30 ms (36 with 1 kg).
TEST(VirtualArmMonitor, CollisionWithATableAtMoveSpeed) {
  ArmSession s;
  s.plant().add_obstacle(half_space(Vec3<double>{{0, 0, 0.52}}, Vec3<double>{{0, 0, 1}}));
  ASSERT_EQ(s.reply("move 475 0 450 100"), "ok");
  EXPECT_LE(contact_to_stop_s(s, 3), 0.040);
  expect_stopped_by(s, "514");
  EXPECT_LT(test::norm3(s.state().contact_force_n), 60.0);
}

TEST(VirtualArmMonitor, LinkTimeoutStopsAMoveThenLatches) {
  ArmSession s;
  ASSERT_EQ(s.reply("move 475 100 600 50"), "ok");  // 2 s long
  s.run(0.3);
  s.silent = true;
  s.arm().run_for(1.2);  // nothing from the host
  s.run(0.8);
  expect_stopped_by(s, "515");
  EXPECT_LT(s.state().endpoint_m[1], 0.095);  // stopped along the path, short of the end
  EXPECT_NEAR(s.state().endpoint_m[2], 0.600, 0.001);
}

TEST(VirtualArmMonitor, LinkTimeoutStopsAJogAtOnce) {
  ArmSession s;
  EXPECT_EQ(s.reply("jog 1 + 30"), "ok");
  s.silent = true;
  s.arm().run_for(1.1);
  s.silent = false;
  s.run(0.1);
  expect_stopped_by(s, "515");
}

// A reset of the encoder counters (a glitch on the encoders' supply) mid-move: the counts
// jump by thousands in one cycle and the position can no longer be trusted.
TEST(VirtualArmMonitor, EncoderJumpIsImplausibleAndLosesTheCalibration) {
  ArmSession s;
  ASSERT_EQ(s.reply("move 475 0 450 100"), "ok");
  s.run(0.5);
  const auto q = s.state().joints_rad;
  s.plant().power_up(Vec3<double>{{q[0], q[1], q[2]}});
  s.run(0.05);
  expect_stopped_by(s, "518");
  EXPECT_EQ(s.reply("clear"), "ok");
  EXPECT_EQ(s.controller().state(), protocol::State::Uncalibrated);
}

// A dead encoder channel: the remaining channel's edges cancel, the measured angle stands
// still while the motor turns; the effort no longer matches the motion and the collision
// monitor stops the arm (not EncoderImplausible: no count jumps).
TEST(VirtualArmMonitor, DeadEncoderChannelIsCaughtByTheEffortResidual) {
  ArmSession s;
  ASSERT_EQ(s.reply("run circle xy"), "ok");
  s.run(1.6);
  s.plant().set_encoder_fault(1, Channel::B, ChannelFault::Disconnected);
  ASSERT_TRUE(s.run_until("event alarm", 1));
  expect_stopped_by(s, "514");
}

// Power loss mid-move with 1 kg: the drive no longer acts, the controller sees its effort
// stop moving the arm (Collision), turns the outputs off, and the worm gears hold the load:
// no drift, not one encoder count.
TEST(VirtualArmMonitor, PowerLossWithThePayloadStopsAndHolds) {
  ArmSession s(1.0);
  ASSERT_EQ(s.reply("move 475 100 500 150"), "ok");
  s.run(0.5);
  s.plant().set_supply_on(false);
  ASSERT_TRUE(s.run_until("event alarm", 1));
  expect_stopped_by(s, "514");
  const PlantState before = s.state();
  s.run(3.0);
  for (usize i = 0; i < 3; ++i) {
    EXPECT_EQ(s.state().axis[i].encoder_count, before.axis[i].encoder_count) << i;
    EXPECT_NEAR(s.state().axis[i].axis_rad, before.axis[i].axis_rad, 1e-9) << i;
  }
}

TEST(VirtualArmMonitor, OpenMotorLeadStopsTheArm) {
  ArmSession s;
  ASSERT_EQ(s.reply("move 475 0 450 100"), "ok");
  s.run(0.5);
  s.plant().set_motor_open(2, true);
  ASSERT_TRUE(s.run_until("event alarm", 1));
  EXPECT_NE(s.last_alarm().find("motor 3"), std::string::npos) << s.last_alarm();
  expect_stopped_by(s, "514");
}

}  // namespace
}  // namespace tendril::sim
