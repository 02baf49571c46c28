// The servo-bus master's configuration check and bring-up: the exact SDO sequence every drive
// receives, missing drives named, SDO aborts reported with the object and its meaning.
#include <gtest/gtest.h>

#include <vector>

#include "master_fixture.hpp"
#include "tendril/canopen/nmt.hpp"

namespace tendril::can::test {
namespace {

// The 36 set-up writes of node `n`, spelled out from the layout in lingxtend_bus.hpp (not from
// lingxtend_setup.hpp, which the master uses): each PDO disabled, transmission type 1 (sync),
// mapping cleared, entries, count, enabled; heartbeat 50 ms, the master's heartbeat consumed
// (100 ms) and its loss a fault, quick stop option 2, CSP (8).
std::vector<SdoRecord> expected_setup(u8 n) {
  return {
      {false, 0x1400, 1, 0x80000200u + n, 4},
      {false, 0x1400, 2, 1, 1},
      {false, 0x1600, 0, 0, 1},
      {false, 0x1600, 1, 0x60400010, 4},
      {false, 0x1600, 2, 0x60600008, 4},
      {false, 0x1600, 3, 0x607A0020, 4},
      {false, 0x1600, 0, 3, 1},
      {false, 0x1400, 1, 0x200u + n, 4},
      {false, 0x1401, 1, 0x80000300u + n, 4},
      {false, 0x1401, 2, 1, 1},
      {false, 0x1601, 0, 0, 1},
      {false, 0x1601, 1, 0x60FF0020, 4},
      {false, 0x1601, 2, 0x60710010, 4},
      {false, 0x1601, 0, 2, 1},
      {false, 0x1401, 1, 0x300u + n, 4},
      {false, 0x1800, 1, 0x80000180u + n, 4},
      {false, 0x1800, 2, 1, 1},
      {false, 0x1A00, 0, 0, 1},
      {false, 0x1A00, 1, 0x60410010, 4},
      {false, 0x1A00, 2, 0x60610008, 4},
      {false, 0x1A00, 3, 0x60640020, 4},
      {false, 0x1A00, 0, 3, 1},
      {false, 0x1800, 1, 0x180u + n, 4},
      {false, 0x1801, 1, 0x80000280u + n, 4},
      {false, 0x1801, 2, 1, 1},
      {false, 0x1A01, 0, 0, 1},
      {false, 0x1A01, 1, 0x606C0020, 4},
      {false, 0x1A01, 2, 0x60780010, 4},
      {false, 0x1A01, 3, 0x10010008, 4},
      {false, 0x1A01, 0, 3, 1},
      {false, 0x1801, 1, 0x280u + n, 4},
      {false, 0x1017, 0, 50, 2},
      {false, 0x1016, 1, 0x007F0064u, 4},  // the master's heartbeat (node 127), 100 ms
      {false, 0x6007, 0, 1, 2},            // its loss: the fault signal
      {false, 0x605A, 0, 2, 2},
      {false, 0x6060, 0, 8, 1},
  };
}

std::vector<SdoRecord> identity_reads() {
  return {{true, 0x1000, 0, 0, 0},
          {true, 0x1018, 1, 0, 0},
          {true, 0x1018, 2, 0, 0},
          {true, 0x1018, 3, 0, 0},
          {true, 0x1018, 4, 0, 0}};
}

// Then the statusword and the position actual value, which the first SYNC holds.
std::vector<SdoRecord> start_reads() {
  return {{true, 0x6041, 0, 0, 0}, {true, 0x6064, 0, 0, 0}};
}

void expect_sequence(const std::vector<SdoRecord>& got, const std::vector<SdoRecord>& want,
                     u8 node) {
  ASSERT_EQ(got.size(), want.size()) << "node " << int(node);
  for (usize i = 0; i < want.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "node " << int(node) << " transfer " << i);
    EXPECT_EQ(got[i].upload, want[i].upload);
    EXPECT_EQ(got[i].index, want[i].index);
    EXPECT_EQ(got[i].subindex, want[i].subindex);
    if (!want[i].upload) {
      EXPECT_EQ(got[i].value, want[i].value);
      EXPECT_EQ(got[i].size, want[i].size);
    }
  }
}

using BringUpTest = MasterTest;

TEST_F(BringUpTest, EveryDriveGetsTheExactSdoSequenceBetweenResetAndStart) {
  const MasterResult r = master.bring_up(100ms);
  ASSERT_TRUE(r.ok()) << r.message;
  for (u8 axis = 0; axis < 6; ++axis) {
    const u8 node = static_cast<u8>(axis + 1);
    std::vector<SdoRecord> want = identity_reads();
    for (const SdoRecord& w : expected_setup(node)) want.push_back(w);
    for (const SdoRecord& w : start_reads()) want.push_back(w);
    expect_sequence(bus.drive(axis).sdo, want, node);
    EXPECT_EQ(bus.drive(axis).nmt, canopen::nmt::State::Operational);
    EXPECT_EQ(bus.drive(axis).heartbeat_ms, 50);
    const DriveIdentity& id = master.identity(axis);
    EXPECT_TRUE(id.read);
    EXPECT_EQ(id.device_type, 0x00020192u);
    EXPECT_EQ(id.vendor, 0xABu);
    EXPECT_EQ(id.serial, 0x0BADF00Du);
  }
  // NMT reset communication to all first, NMT start to all last.
  ASSERT_FALSE(bus.sent.empty());
  EXPECT_EQ(bus.sent.front().id, 0x000u);
  EXPECT_EQ(bus.sent.front().data[0], 0x82);
  EXPECT_EQ(bus.sent.front().data[1], 0x00);
  EXPECT_EQ(bus.sent.back().id, 0x000u);
  EXPECT_EQ(bus.sent.back().data[0], 0x01);
  EXPECT_EQ(bus.sent.back().data[1], 0x00);
  // 1 + 6 x (5 + 36 + 2) + 1 frames; no SYNC or PDO during bring-up.
  EXPECT_EQ(bus.sent.size(), 2u + 6u * 43u);
  EXPECT_TRUE(contains(r.message, "6 drives configured")) << r.message;
}

TEST_F(BringUpTest, WithoutIdentityReadOnlyTheSetUpWritesGoOut) {
  MasterConfig c;
  c.read_identity = false;
  ServoBusMaster m(bus, c);
  const MasterResult r = m.bring_up(100ms);
  ASSERT_TRUE(r.ok()) << r.message;
  for (u8 axis = 0; axis < 6; ++axis) {
    std::vector<SdoRecord> want = expected_setup(static_cast<u8>(axis + 1));
    for (const SdoRecord& w : start_reads()) want.push_back(w);
    expect_sequence(bus.drive(axis).sdo, want, static_cast<u8>(axis + 1));
    EXPECT_FALSE(m.identity(axis).read);
  }
}

TEST_F(BringUpTest, MissingDrivesAreListedByNodeAndName) {
  bus.drive(2).silent = true;  // theta1, node 3
  bus.drive(4).silent = true;  // theta3, node 5
  const MasterResult r = master.bring_up(100ms);
  EXPECT_EQ(r.status, Status::ServoTimeout);
  EXPECT_EQ(r.axis, 2);
  EXPECT_TRUE(contains(r.message, "node 3 (theta1), node 5 (theta3)")) << r.message;
  EXPECT_TRUE(contains(r.message, "100 ms")) << r.message;
  EXPECT_FALSE(contains(r.message, "node 1")) << r.message;
  EXPECT_FALSE(contains(r.message, "node 6")) << r.message;
  // It waited the timeout (within a slice) and configured nobody.
  EXPECT_GE(bus.waited_us, 99000u);
  EXPECT_LE(bus.waited_us, 101000u);
  for (u8 axis = 0; axis < 6; ++axis) EXPECT_TRUE(bus.drive(axis).sdo.empty());
}

TEST_F(BringUpTest, BootUpsFromBeforeTheResetDoNotCount) {
  // Node 3 booted earlier and died since: its old boot-up still waits in the adapter.
  bus.push(canopen::nmt::heartbeat_frame(3, canopen::nmt::State::BootUp));
  bus.drive(2).silent = true;
  const MasterResult r = master.bring_up(100ms);
  EXPECT_EQ(r.status, Status::ServoTimeout);
  EXPECT_EQ(r.axis, 2);
  EXPECT_TRUE(contains(r.message, "no boot-up message")) << r.message;
  EXPECT_TRUE(contains(r.message, "node 3 (theta1)")) << r.message;
}

TEST_F(BringUpTest, SdoAbortNamesDriveObjectAndMeaning) {
  bus.drive(3).aborts[{0x1A00, 1}] = 0x06040041;  // theta2 cannot map the statusword
  const MasterResult r = master.bring_up(100ms);
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 3);
  EXPECT_TRUE(contains(r.message, "servo theta2 (node 4)")) << r.message;
  EXPECT_TRUE(contains(r.message, "TPDO1 mapping 0x1A00:01 = 0x60410010")) << r.message;
  EXPECT_TRUE(contains(r.message, "0x06040041")) << r.message;
  EXPECT_TRUE(contains(r.message, "object cannot be mapped to the PDO")) << r.message;
  // Not started, and the drive got nothing after the refused write.
  EXPECT_NE(bus.drive(3).nmt, canopen::nmt::State::Operational);
  EXPECT_EQ(bus.drive(3).sdo.back().index, 0x1A00);
  EXPECT_EQ(bus.drive(3).sdo.back().subindex, 1);
}

TEST_F(BringUpTest, DriveThatStopsAnsweringIsNamedWithTheTransfer) {
  bus.drive(5).sdo_answers_left = 10;  // theta4 answers 10 SDOs, then nothing
  const MasterResult r = master.bring_up(50ms);
  EXPECT_EQ(r.status, Status::ServoTimeout);
  EXPECT_EQ(r.axis, 5);
  // Transfer 11 gets no answer: after the 5 identity reads, set-up write 6, 0x1600:03.
  EXPECT_TRUE(contains(r.message, "servo theta4 (node 6)")) << r.message;
  EXPECT_TRUE(contains(r.message, "0x1600:03")) << r.message;
  EXPECT_TRUE(contains(r.message, "no answer within 50 ms")) << r.message;
  EXPECT_TRUE(contains(r.message, "step 11 of 43")) << r.message;
}

TEST_F(BringUpTest, NodeThatIsNotADriveIsRefused) {
  bus.drive(1).device_type = 0x000F0191;  // a CiA 401 I/O module at node 2
  const MasterResult r = master.bring_up(100ms);
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 1);
  EXPECT_TRUE(contains(r.message, "slider 2 (node 2)")) << r.message;
  EXPECT_TRUE(contains(r.message, "profile 401")) << r.message;
}

TEST_F(BringUpTest, MissingOptionalIdentityEntriesAreTolerated) {
  for (u8 axis = 0; axis < 6; ++axis) {
    bus.drive(axis).aborts[{0x1018, 4}] = 0x06090011;  // no serial number
  }
  const MasterResult r = master.bring_up(100ms);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(master.identity(0).serial, 0u);
  EXPECT_EQ(master.identity(0).product, 0x1234u);
}

TEST_F(BringUpTest, AbortOnAMandatoryReadIsAnError) {
  bus.drive(0).aborts[{0x1000, 0}] = 0x06020000;
  const MasterResult r = master.bring_up(100ms);
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 0);
  EXPECT_TRUE(contains(r.message, "reading device type 0x1000:00")) << r.message;
  EXPECT_TRUE(contains(r.message, "object does not exist")) << r.message;
}

TEST_F(BringUpTest, SeveralFailuresAreAllListed) {
  bus.drive(0).aborts[{0x6060, 0}] = 0x06090030;
  bus.drive(4).aborts[{0x1017, 0}] = 0x06090031;
  const MasterResult r = master.bring_up(100ms);
  EXPECT_EQ(r.axis, 0);
  EXPECT_TRUE(contains(r.message, "slider 1 (node 1): writing modes of operation")) << r.message;
  EXPECT_TRUE(contains(r.message, "theta3 (node 5): writing heartbeat producer time")) << r.message;
}

// ---- Configuration ---------------------------------------------------------------------------

TEST(ServoBusConfig, PaperRateFitsAMegabitBus) {
  const MasterResult r = ServoBusMaster::check_config(MasterConfig{}, 1000000, "can0");
  ASSERT_TRUE(r.ok()) << r.message;
  // 2995 bits per 16.667 ms (17.97 %) plus 6 x 65 bits per 50 ms and the master's 65 bits per
  // 20 ms (1.1 %), rounded up.
  EXPECT_TRUE(contains(r.message, "bus load up to 19.1 %")) << r.message;
}

// The drives' watch of the master must hear at least two of its heartbeats, which go out with
// a sync cycle at least 20 ms after the last.
TEST(ServoBusConfig, ADriveWatchShorterThanTwoHeartbeatGapsIsRefused) {
  MasterConfig c;
  c.sync_period = 40000us;  // heartbeats up to 60 ms apart: 120 ms needed, 100 ms set
  MasterResult r = ServoBusMaster::check_config(c, 1000000, "can0");
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_TRUE(contains(r.message, "comm_loss_ms 100 ms")) << r.message;
  EXPECT_TRUE(contains(r.message, "at least 120 ms")) << r.message;
  c.comm_loss_ms = 120;
  EXPECT_TRUE(ServoBusMaster::check_config(c, 1000000, "can0").ok());
  c.comm_loss_ms = 0;  // no watch at all: nothing to fit
  EXPECT_TRUE(ServoBusMaster::check_config(c, 1000000, "can0").ok());
}

TEST(ServoBusConfig, PeriodThatDoesNotFitIsRefusedWithTheFigures) {
  MasterConfig c;
  c.sync_period = 1000us;
  const MasterResult r = ServoBusMaster::check_config(c, 1000000, "slcan /dev/ttyACM0");
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_TRUE(contains(r.message, "1.000 ms")) << r.message;
  EXPECT_TRUE(contains(r.message, "slcan /dev/ttyACM0 at 1000 kbit/s")) << r.message;
  EXPECT_TRUE(contains(r.message, "25 frames, 2995 bits")) << r.message;
  EXPECT_TRUE(contains(r.message, "70 % limit")) << r.message;
  EXPECT_TRUE(contains(r.message, "shortest sync period that fits is 4.348 ms")) << r.message;
}

TEST(ServoBusConfig, PaperRateDoesNotFit125Kilobit) {
  const MasterResult r = ServoBusMaster::check_config(MasterConfig{}, 125000, "can0");
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_TRUE(contains(r.message, "125 kbit/s")) << r.message;
}

TEST_F(BringUpTest, RefusedConfigurationSendsNothing) {
  FakeServoBus slow(125000);
  ServoBusMaster m(slow);
  EXPECT_FALSE(m.config_result().ok());
  const MasterResult r = m.bring_up(100ms);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  ServoBusMaster::Command c[6]{};
  ServoBusMaster::Feedback f[6]{};
  m.write(c, 1000);
  EXPECT_TRUE(slow.attempted.empty());
  const BusReport rep = m.read(f, 2000);
  EXPECT_EQ(rep.status, Status::BusOverload);
  EXPECT_TRUE(contains(m.last_fault_message(), "does not fit")) << m.last_fault_message();
}

}  // namespace
}  // namespace tendril::can::test
