// A motion's check while the control cycles go on, as on the Mega, where checking takes over a
// second and the HAL runs the cycles that fall due between the check's samples
// (run_due_cycles, hal.hpp). The fake HAL runs one cycle at each of those calls: the motion
// under way must go on, and what the cycles changed meanwhile (a fault, a stop, the start
// moving) must decide the command's reply.
#include <gtest/gtest.h>

#include <cmath>

#include "fake_arm.hpp"

namespace tendril::controller {
namespace {

using protocol::EventKind;
using protocol::Realtime;
using protocol::State;
using protocol::Verb;

template <typename T>
class ControllerCheckCycles : public ::testing::Test {};
TYPED_TEST_SUITE(ControllerCheckCycles, test::Scalars);

TYPED_TEST(ControllerCheckCycles, TheMotionUnderWayGoesOnDuringTheNextOnesCheck) {
  using T = TypeParam;
  test::Rig<T> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, -60, 600, 60}).status, Status::Ok);
  rig.run(0.3);
  ASSERT_EQ(rig.ctl.state(), State::Moving);
  long cycles = 0;
  rig.hal.during_command = [&] {
    rig.cycle();
    ++cycles;
  };
  const Vec3<double> before = rig.true_endpoint();
  const long yields_before = rig.hal.command_yields;
  ASSERT_EQ(rig.send(Verb::Move, {475, 60, 600, 60}).status, Status::Ok);
  rig.hal.during_command = nullptr;
  EXPECT_GT(cycles, 10) << "the check yielded between its samples";
  EXPECT_EQ(rig.hal.command_yields - yields_before, cycles);
  EXPECT_GT(norm(rig.true_endpoint() - before), 0.001) << "the first motion went on meanwhile";
  ASSERT_TRUE(rig.run_until([&] { return rig.count(EventKind::MotionComplete) == 2; }, 10));
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 2));
  EXPECT_NEAR(rig.true_endpoint()[1], 0.060, 0.001);
  EXPECT_EQ(rig.count(EventKind::AlarmRaised), 0);
}

TYPED_TEST(ControllerCheckCycles, AFaultDuringTheCheckRefusesTheCommand) {
  using T = TypeParam;
  test::Rig<T> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, -60, 600, 60}).status, Status::Ok);
  rig.run(0.3);
  int k = 0;
  rig.hal.during_command = [&] {
    rig.cycle();
    if (++k == 5) rig.ctl.realtime(Realtime::EmergencyStop, rig.now);
  };
  const auto r = rig.send(Verb::Move, {475, 60, 600, 60});
  rig.hal.during_command = nullptr;
  EXPECT_EQ(r.status, Status::AlarmLatched);
  EXPECT_EQ(r.detail.value, T(status_code(Status::EmergencyStop)));
  EXPECT_EQ(rig.ctl.state(), State::Alarm);
  EXPECT_EQ(rig.ctl.status().queued, 0u) << "nothing was queued";
  EXPECT_FALSE(rig.hal.enabled);
}

TYPED_TEST(ControllerCheckCycles, AStartThatMovedIsCheckedAgainAndOneThatKeepsMovingIsRefused) {
  using T = TypeParam;
  test::Rig<T> rig;
  rig.calibrated();
  ASSERT_TRUE(rig.idle());
  // The base is turned by hand early in the first check only (0.2 rad/s for 20 cycles): the
  // arm is idle, its start is where it is measured, so the check is done again from there,
  // and the move accepted.
  long yields = 0;
  rig.hal.during_command = [&] {
    ++yields;
    rig.hal.axis[0].forced = yields <= 20;
    rig.hal.axis[0].forced_omega = 0.2;
    rig.cycle();
  };
  const long alone = [&] {
    test::Rig<T> still;
    still.calibrated();
    const long y0 = still.hal.command_yields;
    EXPECT_EQ(still.send(Verb::Move, {475, 40, 600, 60}).status, Status::Ok);
    return still.hal.command_yields - y0;
  }();
  const auto ok = rig.send(Verb::Move, {475, 40, 600, 60});
  EXPECT_EQ(ok.status, Status::Ok);
  EXPECT_GT(yields, alone + alone / 2) << "checked twice: " << yields << " yields, one check "
                                       << alone;
  EXPECT_EQ(rig.count(EventKind::AlarmRaised), 0);
  // Turned during every check: refused after the last re-check, with how far it moved (mm).
  ASSERT_TRUE(rig.run_until([&] { return rig.idle(); }, 10));
  rig.hal.during_command = [&] {
    rig.hal.axis[0].forced = true;
    rig.hal.axis[0].forced_omega = 0.05;
    rig.cycle();
  };
  const auto moving = rig.send(Verb::Move, {475, -40, 600, 60});
  rig.hal.during_command = nullptr;
  rig.hal.axis[0].forced = false;
  EXPECT_EQ(moving.status, Status::NotAllowed);
  EXPECT_GT(moving.detail.value, T(0.1));
  EXPECT_EQ(rig.ctl.status().queued, 0u);
}

// A step with a time before the last one (a caller that ran a cycle while another waited to
// step) is ignored: the motion's time must not leap by the clock's whole range.
TYPED_TEST(ControllerCheckCycles, AStepEarlierThanTheLastIsIgnored) {
  using T = TypeParam;
  test::Rig<T> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 40, 600, 60}).status, Status::Ok);
  rig.run(0.2);
  const auto before = rig.ctl.status();
  rig.ctl.step(rig.now - 3000);  // 3 ms back
  const auto after = rig.ctl.status();
  EXPECT_EQ(after.state, State::Moving);
  for (usize i = 0; i < 3; ++i) EXPECT_EQ(after.target_joints_deg[i], before.target_joints_deg[i]);
  EXPECT_EQ(rig.count(EventKind::AlarmRaised), 0);
  ASSERT_TRUE(rig.run_until([&] { return rig.count(EventKind::MotionComplete) == 1; }, 5));
  EXPECT_NEAR(rig.true_endpoint()[1], 0.040, 0.001);
}

}  // namespace
}  // namespace tendril::controller
