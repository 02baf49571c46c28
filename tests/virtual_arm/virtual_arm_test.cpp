// The virtual arm end to end in simulated time: lines in, the controller on the plant, lines
// out. Motions: moves, joint moves, the stored shapes (with their tracking error), the XZ
// circle's refusal, point mode, with and without the paper's 1 kg payload.
#include <gtest/gtest.h>

#include <string>

#include "arm_session.hpp"

namespace tendril::sim {
namespace {

using test::ArmSession;

TEST(VirtualArm, MoveCompletesOnTheTarget) {
  for (double kg : {0.0, 1.0}) {
    ArmSession s(kg);
    EXPECT_EQ(s.reply("move 400 0 500 100"), "ok");
    ASSERT_TRUE(s.run_until("event motion_complete", 5)) << kg << " kg";
    const Vec3<double> p = s.state().endpoint_m;
    // The encoders sit before the belts: their stretch under the payload is the residue.
    EXPECT_NEAR(p[0], 0.400, 0.001) << kg << " kg";
    EXPECT_NEAR(p[1], 0.000, 0.001);
    EXPECT_NEAR(p[2], 0.500, 0.001);
    EXPECT_EQ(s.last_alarm(), "");
    s.run(0.2);
    EXPECT_TRUE(s.bridges_off());  // idle: the worm gears hold the arm
  }
}

TEST(VirtualArm, JointMoveReachesItsAngles) {
  ArmSession s;
  EXPECT_EQ(s.reply("joints 20 70 -100 40"), "ok");
  ASSERT_TRUE(s.run_until("event motion_complete", 5));
  const auto& q = s.state().joints_rad;
  EXPECT_NEAR(q[0] * 180 / M_PI, 20.0, 0.1);
  EXPECT_NEAR(q[1] * 180 / M_PI, 70.0, 0.1);
  EXPECT_NEAR(q[2] * 180 / M_PI, -100.0, 0.1);
}

// The stored shapes at full speed (0.47 m/s along the circles): measured RMSE 0.19 / 0.14 /
// 0.18 mm, peak 0.39 / 0.40 / 0.47 mm at 1 kHz without payload (docs/controller.md).
TEST(VirtualArm, StoredShapesTrackWithinBounds) {
  struct Case {
    const char* line;
    double kg, rmse_mm, max_mm;
  };
  for (const Case c : {Case{"run circle xy", 0, 0.4, 0.8}, Case{"run circle yz", 0, 0.4, 0.8},
                       Case{"run square", 0, 0.4, 1.0}, Case{"run circle xy", 1, 1.2, 2.5}}) {
    ArmSession s(c.kg);
    EXPECT_EQ(s.reply(c.line), "ok");
    ASSERT_TRUE(s.run_until("event motion_complete", 8)) << c.line;
    EXPECT_EQ(s.last_alarm(), "") << c.line;
    EXPECT_GT(s.samples, 2000) << c.line;  // it tracked for more than 2 s
    EXPECT_LT(s.rmse_mm(), c.rmse_mm) << c.line << ", " << c.kg << " kg";
    EXPECT_LT(s.max_error_mm(), c.max_mm) << c.line << ", " << c.kg << " kg";
    EXPECT_LT(s.peak_residual_v, c.kg > 0 ? 4.5 : 2.5) << c.line;  // threshold 5 V
  }
}

// With 1 kg the square's vertical sides ask axis 3 to lift faster than the loaded motor can
// (it saturates at full drive): the error grows there, but nothing trips.
TEST(VirtualArm, SquareWithThePayloadCompletesWithoutAnAlarm) {
  ArmSession s(1.0);
  EXPECT_EQ(s.reply("run square"), "ok");
  ASSERT_TRUE(s.run_until("event motion_complete", 8));
  EXPECT_EQ(s.last_alarm(), "");
  EXPECT_LT(s.max_error_mm(), 20);
}

// The paper's PD at 100 Hz with the gains of docs/controller.md (kp 10 V/deg, kd 0.05 V s/deg)
// against the default loop: at least 3 times lower RMSE on the XY circle (measured 8.8 mm
// against 0.19 mm).
TEST(VirtualArm, DefaultLoopBeatsThePapersPdOnTheCircle) {
  ArmSession ours;
  EXPECT_EQ(ours.reply("run circle xy"), "ok");
  ASSERT_TRUE(ours.run_until("event motion_complete", 8));
  ArmSession pd;
  for (const char* l : {"set controller 1", "set loop_hz 100", "set follow_err_deg 20",
                        "set pid1_kp 10", "set pid2_kp 10", "set pid3_kp 10", "set pid1_kd 0.05",
                        "set pid2_kd 0.05", "set pid3_kd 0.05"}) {
    ASSERT_EQ(pd.reply(l), "ok") << l;
  }
  EXPECT_EQ(pd.reply("run circle xy"), "ok");
  ASSERT_TRUE(pd.run_until("event motion_complete", 10));
  EXPECT_EQ(pd.last_alarm(), "");
  EXPECT_GT(pd.rmse_mm(), 3 * ours.rmse_mm());
  EXPECT_GT(pd.rmse_mm(), 5.0);  // the PD lags v K_e / kp without feed-forward
}

TEST(VirtualArm, XzCircleIsRefusedBeforeAnythingMoves) {
  ArmSession s;
  const i32 c1 = s.state().axis[1].encoder_count;
  const std::string r = s.reply("run circle xz");
  EXPECT_EQ(r.rfind("error 201 joint_limit", 0), 0u) << r;
  EXPECT_NE(r.find("J3"), std::string::npos) << r;
  s.run(0.3);
  EXPECT_TRUE(s.bridges_off());
  EXPECT_EQ(s.state().axis[1].encoder_count, c1);
  EXPECT_EQ(s.controller().state(), protocol::State::Idle);
}

TEST(VirtualArm, PointModeStepsTheEndpoint) {
  ArmSession s;
  EXPECT_EQ(s.reply("point z -20"), "ok");
  s.run(1.0);
  EXPECT_EQ(s.controller().state(), protocol::State::Holding);
  EXPECT_NEAR(s.state().endpoint_m[2], 0.580, 0.001);
  EXPECT_EQ(s.reply("point y 30"), "ok");
  s.run(1.0);
  EXPECT_NEAR(s.state().endpoint_m[1], 0.030, 0.001);
  EXPECT_NEAR(s.state().endpoint_m[0], 0.475, 0.001);
  EXPECT_EQ(s.reply("stop"), "ok");
  s.run(0.5);
  EXPECT_EQ(s.controller().state(), protocol::State::Idle);
  EXPECT_EQ(s.last_alarm(), "");
}

}  // namespace
}  // namespace tendril::sim
