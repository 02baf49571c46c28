// The servo-bus master's fault reports: each class with its axis and code within the stated
// number of cycles, quick stop reaching every drive when the bus refuses frames, and
// non-finite setpoints never sent.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "master_fixture.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"

namespace tendril::can::test {
namespace {

using canopen::cia402::State;
namespace lx = canopen::lingxtend_bus;

class FaultTest : public MasterTest {
 protected:
  void SetUp() override {
    bring_up();
    ASSERT_GT(enable_all(), 0);
    ASSERT_EQ(cycle().status, Status::Ok);
  }
};

TEST_F(FaultTest, SilentDriveIsATimeoutAfterThreeMissedSyncs) {
  // From now on theta2 answers no SYNC: the one cycle 1 sends is the first missed.
  bus.drive(3).tpdo_silent = true;
  int n = 0;
  const BusReport r = until_fault(20, n);
  EXPECT_EQ(r.status, Status::ServoTimeout);
  EXPECT_EQ(r.axis, 3);
  EXPECT_EQ(r.error_code, 0);
  // The read() a period after each SYNC counts it missed (cycles 2, 3, 4): the third is
  // reported by read() of cycle 4, 50 ms after the SYNC of cycle 1.
  EXPECT_EQ(n, lx::k_pdo_misses + 1);
  EXPECT_STREQ(master.last_fault_message(),
               "servo theta2 (node 4): no TPDO1 for 3 sync periods (50 ms)");
  EXPECT_FALSE(fb[3].present);
  EXPECT_TRUE(fb[2].present);
  // Reported once, not every cycle.
  EXPECT_EQ(cycle().status, Status::Ok);
}

TEST_F(FaultTest, OneLateCycleIsNotATimeout) {
  bus.drive(0).tpdo_silent = true;
  cycle();
  cycle();
  bus.drive(0).tpdo_silent = false;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(cycle().status, Status::Ok);
  EXPECT_TRUE(fb[0].present);
}

TEST_F(FaultTest, SilentHeartbeatIsATimeoutAfterThreePeriods) {
  bus.drive(5).heartbeat_silent = true;
  const u32 silent_from = now_us;  // its last heartbeat came at or before this
  int n = 0;
  const BusReport r = until_fault(40, n);
  EXPECT_EQ(r.status, Status::ServoTimeout);
  EXPECT_EQ(r.axis, 5);
  // More than 3 x 50 ms since the last heartbeat; at most that plus one heartbeat period and
  // one cycle.
  const u32 elapsed = now_us - silent_from;
  EXPECT_GT(elapsed + 50000u, 150000u);
  EXPECT_LE(elapsed, 150000u + period_us());
  EXPECT_TRUE(contains(master.last_fault_message(), "servo theta4 (node 6): no heartbeat for"))
      << master.last_fault_message();
  EXPECT_FALSE(fb[5].present);
}

TEST_F(FaultTest, StatuswordFaultIsAServoFaultNextCycle) {
  bus.raise_fault(2, 0);  // theta1: fault bit, no EMCY
  // The fault shows in the TPDO1 answering this cycle's SYNC, drained by the next read().
  EXPECT_EQ(cycle().status, Status::Ok);
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 2);
  EXPECT_EQ(r.error_code, 0);
  EXPECT_TRUE(fb[2].fault);
  EXPECT_FALSE(fb[2].enabled);
  EXPECT_TRUE(contains(master.last_fault_message(), "servo theta1 (node 3): fault (statusword"))
      << master.last_fault_message();
}

TEST_F(FaultTest, EmcyIsAServoFaultWithItsCode) {
  bus.raise_fault(0, 0x2310);  // slider 1: EMCY now, fault bit in the next TPDO
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 0);
  EXPECT_EQ(r.error_code, 0x2310);
  EXPECT_EQ(fb[0].error_code, 0x2310);
  EXPECT_STREQ(master.last_fault_message(),
               "servo slider 1 (node 1): EMCY 0x2310 continuous over-current (error register "
               "0x03)");
  // The fault bit in the TPDOs that follow is the same fault: not reported again.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(cycle().status, Status::Ok) << master.last_fault_message();
  EXPECT_TRUE(fb[0].fault);
  EXPECT_EQ(fb[0].error_code, 0x2310);
}

TEST_F(FaultTest, EmcyAfterAReportedFaultBitIsReportedOnceWithItsCode) {
  bus.raise_fault(4, 0);
  cycle();
  ASSERT_EQ(cycle().status, Status::ServoFault);  // the fault bit, no code yet
  bus.send_emcy(4, 0x4310, 0x09);
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.error_code, 0x4310);
  bus.send_emcy(4, 0x4310, 0x09);  // repeated by the drive
  EXPECT_EQ(cycle().status, Status::Ok);
}

TEST_F(FaultTest, EmcyAfterTheFaultBitFillsInTheCode) {
  bus.raise_fault(4, 0);
  cycle();  // the SYNC whose TPDO1 carries the fault bit
  bus.send_emcy(4, 0x4310, 0x09);
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 4);
  EXPECT_EQ(r.error_code, 0x4310);
  EXPECT_TRUE(contains(master.last_fault_message(), "EMCY 0x4310 drive over-temperature"))
      << master.last_fault_message();
}

TEST_F(FaultTest, NonzeroErrorRegisterIsAServoFault) {
  bus.drive(1).error_register = 0x04;  // voltage, statusword still fine
  cycle();
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 1);
  EXPECT_TRUE(fb[1].fault);
  EXPECT_TRUE(contains(master.last_fault_message(), "error register 0x04"))
      << master.last_fault_message();
}

TEST_F(FaultTest, DriveDroppingOutOfOperationIsReported) {
  bus.drive(3).state = State::SwitchOnDisabled;  // its enable input released, say
  cycle();
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 3);
  EXPECT_TRUE(contains(master.last_fault_message(), "left operation enabled by itself"))
      << master.last_fault_message();
  for (int i = 0; i < 5; ++i) cycle();
  EXPECT_NE(bus.drive(3).state, State::OperationEnabled);  // not re-enabled on its own
}

TEST_F(FaultTest, DriveLeavingOperationalIsReported) {
  // Its heartbeats have said operational; now one says pre-operational (a drive-side NMT
  // change: its PDOs stop).
  bus.push(canopen::nmt::heartbeat_frame(2, canopen::nmt::State::PreOperational));
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 1);
  EXPECT_STREQ(master.last_fault_message(),
               "servo slider 2 (node 2): left operational: its heartbeat says pre-operational");
}

TEST_F(FaultTest, DriveRestartIsReported) {
  bus.push(canopen::nmt::heartbeat_frame(6, canopen::nmt::State::BootUp));
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 5);
  EXPECT_TRUE(contains(master.last_fault_message(), "theta4 (node 6): restarted"))
      << master.last_fault_message();
}

TEST(ServoBusOverload, FramesQueuedBeforeTheFirstCallAreNoStorm) {
  FakeServoBus bus;
  ServoBusMaster master(bus);
  ASSERT_TRUE(master.bring_up(100ms).ok());
  // Two seconds pass before the controller's first cycle: 40 heartbeats from each drive wait.
  for (int i = 0; i < 40; ++i)
    for (u8 node = 1; node <= 6; ++node)
      bus.push(canopen::nmt::heartbeat_frame(node, canopen::nmt::State::Operational));
  ServoBusMaster::Feedback fb[6]{};
  ServoBusMaster::Command cmd[6]{};
  EXPECT_EQ(master.read(fb, 2000000).status, Status::Ok) << master.last_fault_message();
  master.write(cmd, 2000000);
  // From the first SYNC on, a storm counts again.
  for (int i = 0; i < 60; ++i)
    bus.push(canopen::nmt::heartbeat_frame(1, canopen::nmt::State::Operational));
  EXPECT_EQ(master.read(fb, 2016667).status, Status::BusOverload);
}

TEST(ServoBusHeartbeat, BootUpBeforeTheFirstOperationalHeartbeatIsALateCopy) {
  FakeServoBus bus;
  ServoBusMaster master(bus);
  ASSERT_TRUE(master.bring_up(100ms).ok());
  // A boot-up that waited out bring-up's SDO traffic, drained in the first cycle.
  bus.push(canopen::nmt::heartbeat_frame(3, canopen::nmt::State::BootUp));
  ServoBusMaster::Feedback fb[6]{};
  ServoBusMaster::Command cmd[6]{};
  EXPECT_EQ(master.read(fb, 1000).status, Status::Ok) << master.last_fault_message();
  master.write(cmd, 1000);
  EXPECT_EQ(master.read(fb, 17667).status, Status::Ok) << master.last_fault_message();
}

TEST_F(FaultTest, FrameStormIsABusOverloadThatCycle) {
  bus.flood(100, 0x7FF);
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::BusOverload);
  EXPECT_EQ(r.axis, 6);
  EXPECT_TRUE(contains(master.last_fault_message(), "since the last SYNC"))
      << master.last_fault_message();
  EXPECT_TRUE(contains(master.last_fault_message(), "0x7FF")) << master.last_fault_message();
}

TEST_F(FaultTest, StormOfADrivesOwnFramesIsABusOverload) {
  // 60 heartbeats of slider 1 in one cycle: frames of the layout, but far more than six drives
  // send (12 TPDOs per SYNC and one late cycle, a heartbeat each per 50 ms, an EMCY and an SDO
  // answer each: 42 in a 16.7 ms window).
  for (int i = 0; i < 60; ++i)
    bus.push(canopen::nmt::heartbeat_frame(1, canopen::nmt::State::Operational));
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::BusOverload);
  EXPECT_EQ(r.axis, 6);
  EXPECT_TRUE(contains(master.last_fault_message(), "more than the 42 six drives can send"))
      << master.last_fault_message();
}

TEST_F(FaultTest, TwoStrayForeignFramesAreTolerated) {
  Frame f{};
  f.id = 0x7E5;  // an LSS answer, say
  f.dlc = 8;
  bus.push(f);
  bus.push(f);
  EXPECT_EQ(cycle().status, Status::Ok) << master.last_fault_message();
  bus.push(f);
  bus.push(f);
  bus.push(f);
  EXPECT_EQ(cycle().status, Status::BusOverload);
  EXPECT_TRUE(contains(master.last_fault_message(), "that none of the six drives sends"))
      << master.last_fault_message();
}

TEST_F(FaultTest, NormalTrafficWithEmcyAndHeartbeatsIsNoOverload) {
  // A cycle's worth of extra but plausible frames: an EMCY reset from each drive.
  for (u8 axis = 0; axis < 6; ++axis) bus.send_emcy(axis, 0x0000, 0);
  EXPECT_EQ(cycle().status, Status::Ok) << master.last_fault_message();
}

TEST_F(FaultTest, RefusedSendsAreABusOverload) {
  bus.refuse = [](const Frame& f, usize) { return f.id == 0x305; };
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::Ok);  // the refusal happens in this cycle's write()
  const BusReport r2 = cycle();
  EXPECT_EQ(r2.status, Status::BusOverload);
  EXPECT_EQ(r2.axis, 6);
  // 13 frames a cycle, 14 with the master's heartbeat (due in the first cycle after arming).
  EXPECT_TRUE(contains(master.last_fault_message(), "refused 1 of 14 frames"))
      << master.last_fault_message();
  EXPECT_TRUE(contains(master.last_fault_message(), "0x305")) << master.last_fault_message();
  EXPECT_GE(master.stats().sends_refused, 1u);
}

TEST_F(FaultTest, FramesTheAdapterRefusedLateAreABusOverload) {
  const u64 before = master.stats().sends_refused;
  bus.late_refusals = 2;  // two BELLs after frame lines
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::BusOverload);
  EXPECT_EQ(r.axis, 6);
  EXPECT_STREQ(master.last_fault_message(),
               "fake bus refused 2 frames after accepting them: transmit queue full or bus off");
  EXPECT_EQ(master.stats().sends_refused - before, 2u);
  EXPECT_EQ(cycle().status, Status::Ok);  // counted once
}

TEST_F(FaultTest, MalformedInputIsAMalformedFrameOfTheBus) {
  bus.push_malformed("t12G");
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::MalformedFrame);
  EXPECT_EQ(r.axis, 6);
  EXPECT_TRUE(contains(master.last_fault_message(), "fake bus"));
  EXPECT_TRUE(contains(master.last_fault_message(), "t12G")) << master.last_fault_message();
}

TEST_F(FaultTest, WrongLengthTpdoIsAMalformedFrameOfItsDrive) {
  bus.drive(4).bad_tpdo1_dlc = 5;
  cycle();
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::MalformedFrame);
  EXPECT_EQ(r.axis, 4);
  EXPECT_STREQ(master.last_fault_message(),
               "servo theta3 (node 5): TPDO1 0x185 with 5 data bytes, expected 7");
}

TEST_F(FaultTest, FirstFaultSinceTheLastReadIsTheOneReported) {
  bus.send_emcy(5, 0x7305, 0x01);
  bus.push_malformed("garbage");
  bus.send_emcy(1, 0x2310, 0x03);
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 5);
  EXPECT_EQ(r.error_code, 0x7305);
  EXPECT_TRUE(contains(master.last_fault_message(), "encoder fault"))
      << master.last_fault_message();
}

TEST_F(FaultTest, QuickStopReachesEveryDriveAtOnce) {
  const usize from = bus.attempted.size();
  master.quick_stop(now_us);
  ASSERT_EQ(bus.attempted.size() - from, 7u);
  for (u8 axis = 0; axis < 6; ++axis) {
    const Frame& f = bus.attempted[from + axis];
    EXPECT_EQ(f.id, 0x201u + axis);
    EXPECT_EQ(rpdo1_of(f).controlword, 0x0002);
    EXPECT_EQ(rpdo1_of(f).target_position, bus.drive(axis).position);  // hold
  }
  EXPECT_EQ(bus.attempted.back().id, 0x080u);
  for (u8 axis = 0; axis < 6; ++axis) EXPECT_EQ(bus.drive(axis).state, State::QuickStopActive);
  // Held through later cycles: the drives end switch on disabled, nothing re-enables them.
  for (int i = 0; i < 5; ++i) EXPECT_EQ(cycle().status, Status::Ok);
  for (u8 axis = 0; axis < 6; ++axis) {
    EXPECT_EQ(bus.drive(axis).state, State::SwitchOnDisabled);
    EXPECT_EQ(bus.drive(axis).last_controlword, 0x0002);
  }
}

TEST_F(FaultTest, QuickStopTriesEveryFrameWhenTheBusRefusesSome) {
  const usize from = bus.attempted.size();
  // The adapter refuses the first and the third frame of the quick stop.
  bus.refuse = [from](const Frame&, usize n) { return n == from || n == from + 2; };
  master.quick_stop(now_us);
  ASSERT_EQ(bus.attempted.size() - from, 7u);
  for (u8 axis = 0; axis < 6; ++axis) EXPECT_EQ(bus.attempted[from + axis].id, 0x201u + axis);
  EXPECT_EQ(bus.attempted.back().id, 0x080u);
  // Every drive whose frame was accepted is stopping; the two refused are not reached.
  for (u8 axis : {1, 3, 4, 5}) EXPECT_EQ(bus.drive(axis).state, State::QuickStopActive);
  for (u8 axis : {0, 2}) EXPECT_EQ(bus.drive(axis).state, State::OperationEnabled);
  // The next cycles repeat the quick stop to every drive.
  bus.refuse = nullptr;
  const BusReport r = cycle();
  EXPECT_EQ(r.status, Status::BusOverload);
  EXPECT_TRUE(contains(master.last_fault_message(), "quick stop: fake bus refused 2 of 7"))
      << master.last_fault_message();
  cycle();
  for (u8 axis = 0; axis < 6; ++axis) EXPECT_NE(bus.drive(axis).state, State::OperationEnabled);
}

TEST_F(FaultTest, QuickStopWithEverySendRefusedStillTriesAll) {
  bus.refuse = [](const Frame&, usize) { return true; };
  const usize from = bus.attempted.size();
  master.quick_stop(now_us);
  ASSERT_EQ(bus.attempted.size() - from, 7u);
  // Called again within the sync period (a 1 kHz loop in alarm): nothing more on the bus.
  master.quick_stop(now_us + 1000);
  EXPECT_EQ(bus.attempted.size() - from, 7u);
  // A period later the same seven frames are tried again.
  master.quick_stop(now_us + period_us());
  ASSERT_EQ(bus.attempted.size() - from, 14u);
  for (usize k = 0; k < 2; ++k)
    for (u8 axis = 0; axis < 6; ++axis)
      EXPECT_EQ(rpdo1_of(bus.attempted[from + 7 * k + axis]).controlword, 0x0002);
}

TEST_F(FaultTest, QuickStopTwiceIsTheSameAsOnce) {
  master.quick_stop(now_us);
  master.quick_stop(now_us);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(cycle().status, Status::Ok);
  for (u8 axis = 0; axis < 6; ++axis) EXPECT_EQ(bus.drive(axis).state, State::SwitchOnDisabled);
  // enable(true) brings them back, holding where they are.
  EXPECT_GT(enable_all(), 0);
}

TEST_F(FaultTest, NonFiniteSetpointIsNeverSent) {
  for (int i = 0; i < 6; ++i) cmd[i].position = fb[i].position;
  cmd[3].position = std::numeric_limits<double>::quiet_NaN();
  const usize from = bus.attempted.size();
  now_us += period_us();
  master.write(cmd, now_us);
  // Only the quick stop went out: six RPDO1 holding position with controlword 0x0002, a SYNC.
  ASSERT_EQ(bus.attempted.size() - from, 7u);
  for (usize i = from; i < bus.attempted.size(); ++i) {
    const Frame& f = bus.attempted[i];
    if (f.id == 0x080) continue;
    EXPECT_EQ(rpdo1_of(f).controlword, 0x0002);
    EXPECT_EQ(rpdo1_of(f).target_position, bus.drive(static_cast<u8>(f.id - 0x201)).position);
  }
  const BusReport r = master.read(fb, now_us);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_EQ(r.axis, 3);
  EXPECT_STREQ(master.last_fault_message(),
               "servo theta2 (node 4): position setpoint is NaN: refused, nothing sent; every "
               "drive quick-stopped");
  // Later finite setpoints keep the quick stop until enable(true).
  cmd[3].position = 0.0;
  cmd[0].position = 0.3;
  const usize later = bus.attempted.size();
  cycle();
  for (const Frame& f : attempted_on(0x201, later)) EXPECT_EQ(rpdo1_of(f).controlword, 0x0002);
  EXPECT_EQ(rpdo1_of(attempted_on(0x201, later).at(0)).target_position, bus.drive(0).position);
}

TEST_F(FaultTest, NonFiniteSetpointIsTheFaultReportedEvenWhenTheQuickStopIsRefused) {
  bus.refuse = [](const Frame&, usize) { return true; };
  cmd[1].effort = std::numeric_limits<double>::quiet_NaN();
  now_us += period_us();
  master.write(cmd, now_us);
  const BusReport r = master.read(fb, now_us);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_EQ(r.axis, 1);
}

TEST_F(FaultTest, UnknownServoModeIsRefused) {
  cmd[2].mode = static_cast<ServoMode>(7);
  const usize from = bus.attempted.size();
  cycle();
  for (const Frame& f : attempted_on(0x203, from)) EXPECT_EQ(rpdo1_of(f).controlword, 0x0002);
  const BusReport r = master.read(fb, now_us);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_EQ(r.axis, 2);
  EXPECT_TRUE(contains(master.last_fault_message(), "servo mode 7 is not position"))
      << master.last_fault_message();
}

TEST_F(FaultTest, InfiniteVelocityAndEffortAreRefusedToo) {
  cmd[5].velocity = -std::numeric_limits<double>::infinity();
  cycle();
  BusReport r = master.read(fb, now_us);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_EQ(r.axis, 5);
  EXPECT_TRUE(contains(master.last_fault_message(), "velocity setpoint is -inf"));
  cmd[5].velocity = 0;
  cmd[0].effort = std::numeric_limits<double>::infinity();
  cycle();
  r = master.read(fb, now_us);
  EXPECT_EQ(r.axis, 0);
  EXPECT_TRUE(contains(master.last_fault_message(), "effort setpoint is +inf"));
}

}  // namespace
}  // namespace tendril::can::test
