// The servo-bus master's normal cycle: the CiA 402 enable sequence, units both ways, holding
// before enable, sync pacing and the statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "master_fixture.hpp"
#include "support/sweep.hpp"

namespace tendril::can::test {
namespace {

using canopen::cia402::State;

// The distinct successive controlwords in a list (repeats folded).
std::vector<u16> folded(const std::vector<u16>& cws) {
  std::vector<u16> out;
  for (u16 cw : cws)
    if (out.empty() || out.back() != cw) out.push_back(cw);
  return out;
}

using CycleTest = MasterTest;

TEST_F(CycleTest, EnableWalksEveryDriveToOperationEnabled) {
  bring_up();
  const int cycles = enable_all();
  // From the statusword bring-up read (switch on disabled): shutdown, switch on, enable
  // operation. A controlword sent after the SYNC of cycle c acts at the SYNC of cycle c + 1 and
  // is read in cycle c + 2, so each step is sent twice: 6 cycles, and the read that sees
  // operation enabled.
  EXPECT_EQ(cycles, 7);
  for (u8 axis = 0; axis < 6; ++axis) {
    EXPECT_EQ(bus.drive(axis).state, State::OperationEnabled);
    EXPECT_EQ(folded(bus.drive(axis).controlwords), (std::vector<u16>{0x0006, 0x0007, 0x000F}))
        << "axis " << int(axis);
    EXPECT_TRUE(fb[axis].present);
    EXPECT_FALSE(fb[axis].fault);
  }
}

TEST_F(CycleTest, EnableResetsAFaultFirstWithARisingEdge) {
  bus.drive(1).state = State::Fault;
  bring_up();
  master.enable(true, now_us);
  // The fault is reported once, when the first TPDO1 shows it; the reset then clears it.
  EXPECT_EQ(cycle().status, Status::Ok);
  const BusReport first = cycle();
  EXPECT_EQ(first.status, Status::ServoFault);
  EXPECT_EQ(first.axis, 1);
  EXPECT_GT(enable_all(), 0);
  // One sync with bit 7 clear, two with it set (until the TPDO shows the result), then on.
  EXPECT_EQ(bus.drive(1).controlwords.at(0), 0x0000);
  EXPECT_EQ(bus.drive(1).controlwords.at(1), 0x0080);
  EXPECT_EQ(bus.drive(1).controlwords.at(2), 0x0080);
  EXPECT_EQ(folded(bus.drive(1).controlwords),
            (std::vector<u16>{0x0000, 0x0080, 0x0006, 0x0007, 0x000F}));
  EXPECT_EQ(bus.drive(1).state, State::OperationEnabled);
}

TEST_F(CycleTest, FaultThatDoesNotClearIsReportedAndTheDriveLeftOff) {
  bus.drive(4).state = State::Fault;
  bus.drive(4).fault_persists = true;
  bring_up();
  master.enable(true, now_us);
  int n = 0;
  BusReport r = until_fault(20, n);
  // The fault bit of the first TPDO is reported first; then three resets fail.
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 4);
  r = until_fault(20, n);
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 4);
  EXPECT_TRUE(contains(master.last_fault_message(), "after 3 fault resets"))
      << master.last_fault_message();
  for (int i = 0; i < 5; ++i) cycle();
  const auto cws = folded(bus.drive(4).controlwords);
  int resets = 0;
  for (u16 cw : cws) resets += cw == 0x0080;
  EXPECT_EQ(resets, 3);
  EXPECT_EQ(cws.back(), 0x0000);
}

TEST_F(CycleTest, EnableRepeatedEveryCycleStillGivesUpOnAPersistingFault) {
  bus.drive(0).state = State::Fault;
  bus.drive(0).fault_persists = true;
  bring_up();
  for (int i = 0; i < 30; ++i) {
    master.enable(true, now_us);
    cycle();
  }
  int resets = 0;
  for (u16 cw : folded(bus.drive(0).controlwords)) resets += cw == 0x0080;
  EXPECT_EQ(resets, 3);
  EXPECT_EQ(bus.drive(1).state, State::OperationEnabled);
}

TEST_F(CycleTest, DriveThatFaultsWhileEnabledIsNotResetBehindTheController) {
  bring_up();
  ASSERT_GT(enable_all(), 0);
  bus.raise_fault(2, 0x2310);
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  for (int i = 0; i < 10; ++i) cycle();
  EXPECT_EQ(bus.drive(2).state, State::Fault);
  for (u16 cw : bus.drive(2).controlwords) EXPECT_NE(cw, 0x0080);
  // Asking again changes nothing; a new request (off, then on) is what resets it.
  master.enable(true, now_us);
  for (int i = 0; i < 5; ++i) cycle();
  EXPECT_EQ(bus.drive(2).state, State::Fault);
  master.enable(false, now_us);
  EXPECT_GT(enable_all(), 0);
  EXPECT_EQ(bus.drive(2).state, State::OperationEnabled);
}

TEST_F(CycleTest, EnableOffTakesDrivesToSwitchedOn) {
  bring_up();
  ASSERT_GT(enable_all(), 0);
  master.enable(false, now_us);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(cycle().status, Status::Ok);
  for (u8 axis = 0; axis < 6; ++axis) {
    EXPECT_EQ(bus.drive(axis).state, State::SwitchedOn);
    EXPECT_FALSE(fb[axis].enabled);
    EXPECT_TRUE(fb[axis].present);
  }
}

TEST_F(CycleTest, SetpointsAreConvertedToDriveUnits) {
  bring_up();
  ASSERT_GT(enable_all(), 0);
  // Slider 1, CSP: 0.1 m at 40 mm and 131072 counts per motor turn; 0.05 m/s feed-forward.
  cmd[0] = {ServoMode::Position, 0.1, 0.05, 0.0};
  // theta1, CSV: 1 rad/s = 131072 * 50 / (2 pi) counts/s.
  cmd[2] = {ServoMode::Velocity, 0.0, 1.0, 0.0};
  // theta3, CST: 2 N m of 20 N m rated = 100 per mille; slider 2: -50 N of 200 N = -250.
  cmd[4] = {ServoMode::Torque, 0.0, 0.0, 2.0};
  cmd[1] = {ServoMode::Torque, 0.0, 0.0, -50.0};
  const usize from = bus.attempted.size();
  cycle();
  const auto r1_s1 = rpdo1_of(attempted_on(0x201, from).at(0));
  const auto r2_s1 = rpdo2_of(attempted_on(0x301, from).at(0));
  EXPECT_EQ(r1_s1.mode, 8);
  EXPECT_EQ(r1_s1.target_position, 327680);
  EXPECT_EQ(r2_s1.target_velocity, 163840);
  const auto r1_t1 = rpdo1_of(attempted_on(0x203, from).at(0));
  EXPECT_EQ(r1_t1.mode, 9);
  EXPECT_EQ(rpdo2_of(attempted_on(0x303, from).at(0)).target_velocity,
            static_cast<i32>(std::lround(131072.0 * 50.0 / (2.0 * M_PI))));
  EXPECT_EQ(rpdo1_of(attempted_on(0x205, from).at(0)).mode, 10);
  EXPECT_EQ(rpdo2_of(attempted_on(0x305, from).at(0)).target_torque, 100);
  EXPECT_EQ(rpdo2_of(attempted_on(0x302, from).at(0)).target_torque, -250);
  // Every cycle: SYNC first, then RPDO1 and RPDO2 to each drive (applied at the next SYNC),
  // and the master's own heartbeat when its 20 ms schedule is due.
  const usize n = bus.attempted.size() - from;
  ASSERT_TRUE(n == 13u || n == 14u) << n;
  EXPECT_EQ(bus.attempted.at(from).id, 0x080u);
  EXPECT_EQ(bus.attempted.at(from).dlc, 0);
  EXPECT_EQ(bus.attempted.at(from + 12).id, 0x306u);
  if (n == 14u) {
    EXPECT_EQ(bus.attempted.back().id, 0x77Fu);
    EXPECT_EQ(bus.attempted.back().dlc, 1);
    EXPECT_EQ(bus.attempted.back().data[0], 0x05);  // operational
  }
}

TEST_F(CycleTest, FeedbackIsConvertedToSi) {
  bring_up();
  ASSERT_GT(enable_all(), 0);
  master.enable(false, now_us);  // the fake drives no longer follow the targets
  for (int i = 0; i < 3; ++i) cycle();
  bus.drive(1).position = -163840;   // slider 2: -0.05 m
  bus.drive(1).velocity = 32768;     // 0.01 m/s
  bus.drive(1).current = 500;        // 2.5 A of 5 A rated
  bus.drive(5).position = 6553600;   // theta4: one joint turn
  bus.drive(5).velocity = -3276800;  // half a turn per second backwards
  bus.drive(5).current = -120;
  cycle();  // the SYNC that makes them send it
  cycle();  // read() drains it
  EXPECT_NEAR(fb[1].position, -0.05, 1e-12);
  EXPECT_NEAR(fb[1].velocity, 0.01, 1e-12);
  EXPECT_NEAR(fb[1].current_a, 2.5, 1e-12);
  EXPECT_NEAR(fb[5].position, 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(fb[5].velocity, -M_PI, 1e-12);
  EXPECT_NEAR(fb[5].current_a, -0.6, 1e-12);
}

TEST_F(CycleTest, DrivesHoldTheirPositionUntilEnabled) {
  bus.drive(3).position = 1234567;
  bring_up();
  cmd[3] = {ServoMode::Position, 0.5, 0.2, 0.0};  // far away: must not be sent yet
  master.enable(true, now_us);
  std::vector<i32> velocities;
  std::vector<i32> targets;
  for (int i = 0; i < 9; ++i) {
    const usize from = bus.attempted.size();
    cycle();
    targets.push_back(rpdo1_of(attempted_on(0x204, from).at(0)).target_position);
    velocities.push_back(rpdo2_of(attempted_on(0x304, from).at(0)).target_velocity);
  }
  // Until the drive reports operation enabled (read in cycle 7, see the enable test) the target
  // is the position bring-up read, with no velocity; then the setpoint.
  const i32 setpoint = static_cast<i32>(std::lround(0.5 * 131072.0 * 50.0 / (2.0 * M_PI)));
  const i32 held = 1234567;
  EXPECT_EQ(targets,
            (std::vector<i32>{held, held, held, held, held, held, setpoint, setpoint, setpoint}));
  EXPECT_EQ(velocities[5], 0);
  EXPECT_NE(velocities[6], 0);
  EXPECT_EQ(bus.drive(3).last_target_velocity,
            static_cast<i32>(std::lround(0.2 * 131072.0 * 50.0 / (2.0 * M_PI))));
}

TEST_F(CycleTest, RandomSetpointsComeBackWithinHalfACount) {
  bring_up();
  ASSERT_GT(enable_all(), 0);
  // The fake drives follow the target counts exactly: what comes back is the setpoint rounded
  // to one count, 0.305 um at a slider, 0.96 urad at a joint.
  std::mt19937 rng(tendril::test::sweep_seed());
  std::uniform_real_distribution<double> slider(-0.6, 0.6), joint(-3.2, 3.2), rate(-1.0, 1.0);
  const double count_m = 0.040 / 131072.0, count_rad = 2.0 * M_PI / (131072.0 * 50.0);
  const long n = tendril::test::sweep_count(200);
  for (long k = 0; k < n; ++k) {
    for (int i = 0; i < 6; ++i) {
      cmd[i] = {ServoMode::Position, i < 2 ? slider(rng) : joint(rng), rate(rng), 0.0};
    }
    // Sent after this cycle's SYNC, applied at the next one, whose TPDOs the third reads.
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(cycle().status, Status::Ok) << master.last_fault_message();
    for (int i = 0; i < 6; ++i) {
      const double count = i < 2 ? count_m : count_rad;
      ASSERT_NEAR(fb[i].position, cmd[i].position, 0.5 * count * (1 + 1e-9)) << "axis " << i;
      ASSERT_NEAR(fb[i].velocity, cmd[i].velocity, 0.5 * count * (1 + 1e-9)) << "axis " << i;
    }
  }
}

TEST_F(CycleTest, JitteredLoopAtTheSyncRateSendsEveryCycle) {
  bring_up();
  std::mt19937 rng(tendril::test::sweep_seed());
  std::uniform_int_distribution<int> jitter(-3000, 3000);  // +-18 % of 16.667 ms
  const usize from = bus.attempted.size();
  const u32 start = now_us;
  for (int k = 1; k <= 120; ++k) {
    const u32 t = start + k * period_us() + jitter(rng);
    bus.advance_to(t);
    ASSERT_EQ(master.read(fb, t).status, Status::Ok) << master.last_fault_message();
    master.write(cmd, t);
  }
  EXPECT_EQ(attempted_on(0x080, from).size(), 120u);
}

TEST_F(CycleTest, SyncsFollowTheirPeriodWhenTheLoopRunsFaster) {
  bring_up();
  // The controller loops at 1 kHz for one second: 60 SYNCs, not 1000.
  const usize from = bus.attempted.size();
  for (int ms = 1; ms <= 1000; ++ms) {
    now_us += 1000;
    bus.advance_to(now_us);
    EXPECT_EQ(master.read(fb, now_us).status, Status::Ok) << master.last_fault_message();
    master.write(cmd, now_us);
  }
  const auto syncs = attempted_on(0x080, from);
  EXPECT_GE(syncs.size(), 59u);
  EXPECT_LE(syncs.size(), 61u);
  EXPECT_EQ(attempted_on(0x201, from).size(), syncs.size());
  EXPECT_EQ(master.stats().syncs, syncs.size());
}

TEST_F(CycleTest, StatisticsCountFramesLoadAndLatency) {
  bring_up();
  const MasterStats before = master.stats();
  const usize from = bus.attempted.size();
  for (int i = 0; i < 30; ++i) ASSERT_EQ(cycle().status, Status::Ok);
  const MasterStats& s = master.stats();
  EXPECT_EQ(s.syncs, 30u);
  // 13 frames a cycle and the master's heartbeat every 20 ms, at the first cycle due: 30
  // cycles of 16.7 ms carry 24 or 25 of them.
  const usize heartbeats = attempted_on(0x77F, from).size();
  EXPECT_GE(heartbeats, 24u);
  EXPECT_LE(heartbeats, 25u);
  EXPECT_EQ(s.frames_sent - before.frames_sent, 30u * 13u + heartbeats);
  // 29 answered syncs drained (the 30th's answer is still queued), plus heartbeats: 6 per 50 ms.
  const u64 received = s.frames_received - before.frames_received;
  EXPECT_GE(received, 29u * 12u + 6u * 9u);
  EXPECT_LE(received, 29u * 12u + 6u * 11u);
  // A cycle is 2995 bits at worst in 16.667 ms at 1 Mbit/s, the drives' heartbeats add 6 x 65
  // bits per 50 ms and the master's 65 bits in most cycles: 18.0 % .. 20.0 %.
  EXPECT_GE(s.bus_load_per_mille, 179u);
  EXPECT_LE(s.bus_load_per_mille, 200u);
  EXPECT_GE(s.max_bus_load_per_mille, s.bus_load_per_mille);
  // The TPDOs are drained by the read() one period after their SYNC.
  EXPECT_EQ(s.max_latency_us, period_us());
  EXPECT_EQ(s.sends_refused, 0u);
}

}  // namespace
}  // namespace tendril::can::test
