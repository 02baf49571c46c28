// The servo-bus master on the simulated LingXtend bus (sim/lingxtend): the virtual CiA 402
// drives, their axis physics and a wire with real frame timing, written apart from the master.
// Bring-up, enable, a followed setpoint, and the fault classes the simulation can inject.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/bit_time.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/sim/lingxtend/simulated_bus.hpp"

namespace tendril::can::test {
namespace {

using controller::BusReport;
using controller::ServoMode;
using namespace std::chrono_literals;
using sim::lingxtend::SimulatedBus;

MasterConfig five_ms() {
  MasterConfig c;
  c.sync_period = Microseconds{canopen::bit_time::lingxtend::k_sync_period_us};
  return c;
}

class SimTest : public ::testing::Test {
 protected:
  SimulatedBus bus;
  ServoBusMaster master{bus, five_ms()};
  ServoBusMaster::Feedback fb[6]{};
  ServoBusMaster::Command cmd[6]{};

  u32 now() const { return static_cast<u32>(bus.now_us()); }

  // One 1 kHz controller cycle: time passes (the drives and the wire run), read(), write().
  BusReport tick() {
    bus.advance_by(1000);
    const BusReport r = master.read(fb, now());
    master.write(cmd, now());
    return r;
  }

  void bring_up_and_enable() {
    const MasterResult r = master.bring_up(200ms);
    ASSERT_TRUE(r.ok()) << r.message;
    master.enable(true, now());
    bool all = false;
    for (int n = 0; n < 200 && !all; ++n) {
      const BusReport rep = tick();
      ASSERT_EQ(rep.status, Status::Ok) << master.last_fault_message();
      all = true;
      for (int i = 0; i < 6; ++i) {
        all = all && fb[i].enabled;
        cmd[i].mode = ServoMode::Position;
        cmd[i].position = fb[i].position;
        cmd[i].velocity = 0;
      }
    }
    ASSERT_TRUE(all) << "not every drive reached operation enabled in 200 ms";
  }

  // Ticks until a report other than Ok; the number of ticks in `n`.
  BusReport until_fault(int max, int& n) {
    for (n = 1; n <= max; ++n) {
      const BusReport r = tick();
      if (r.status != Status::Ok) return r;
    }
    return BusReport{Status::Ok, 6, 0};
  }
};

TEST_F(SimTest, BringsUpAndEnablesTheSimulatedDrives) {
  bring_up_and_enable();
  for (u8 axis = 0; axis < 6; ++axis) {
    EXPECT_EQ(bus.drive(axis).nmt_state(), canopen::nmt::State::Operational);
    EXPECT_EQ(bus.drive(axis).state(), canopen::cia402::State::OperationEnabled);
    EXPECT_TRUE(master.identity(axis).read);
    EXPECT_EQ(master.identity(axis).device_type & 0xFFFFu, 402u);
  }
  EXPECT_EQ(bus.stats().tx_dropped, 0u);
}

TEST_F(SimTest, DrivesFollowARampedSetpoint) {
  bring_up_and_enable();
  const double s0 = fb[0].position, j0 = fb[3].position;
  const u64 syncs0 = master.stats().syncs;
  // Slider 1 +50 mm and theta2 +0.5 rad, linearly over 1 s, velocity as feed-forward.
  for (int ms = 1; ms <= 1500; ++ms) {
    const double a = ms <= 1000 ? ms / 1000.0 : 1.0;
    const double rate = ms <= 1000 ? 1.0 : 0.0;
    cmd[0] = {ServoMode::Position, s0 + 0.05 * a, 0.05 * rate, 0.0};
    cmd[3] = {ServoMode::Position, j0 + 0.5 * a, 0.5 * rate, 0.0};
    const BusReport r = tick();
    ASSERT_EQ(r.status, Status::Ok) << "at " << ms << " ms: " << master.last_fault_message();
  }
  EXPECT_NEAR(fb[0].position, s0 + 0.05, 0.0005);  // within 0.5 mm
  EXPECT_NEAR(fb[3].position, j0 + 0.5, 0.002);    // within 0.1 degree
  // 1.5 s at a 5 ms sync period: 300 syncs, however fast the loop.
  EXPECT_NEAR(static_cast<double>(master.stats().syncs - syncs0), 300.0, 1.0);
  // A cycle is 2995 bits at worst-case stuffing: 59.9 % of 5 ms at 1 Mbit/s, heartbeats aside.
  EXPECT_GE(master.stats().bus_load_per_mille, 599u);
  EXPECT_LE(master.stats().bus_load_per_mille, 700u);
}

TEST_F(SimTest, SilencedDriveIsATimeoutNamingIt) {
  bring_up_and_enable();
  bus.silence_node(5, true);  // theta3
  int n = 0;
  const BusReport r = until_fault(100, n);
  EXPECT_EQ(r.status, Status::ServoTimeout);
  EXPECT_EQ(r.axis, 4);
  // Three 5 ms sync periods and at most one more: between 15 and 21 ticks of 1 ms.
  EXPECT_GE(n, 14);
  EXPECT_LE(n, 21);
  EXPECT_STREQ(master.last_fault_message(),
               "servo theta3 (node 5): no TPDO1 for 3 sync periods (15 ms)");
}

TEST_F(SimTest, DriveFaultIsAServoFaultWithItsEmcyCode) {
  bring_up_and_enable();
  bus.raise_drive_fault(1, 0x4310);
  int n = 0;
  const BusReport r = until_fault(20, n);
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 1);
  EXPECT_EQ(r.error_code, 0x4310);
  EXPECT_LE(n, 2);
  EXPECT_TRUE(std::string(master.last_fault_message()).find("slider 2 (node 2): EMCY 0x4310") !=
              std::string::npos)
      << master.last_fault_message();
  // The quick stop the controller sends then reaches every drive.
  master.quick_stop(now());
  for (int i = 0; i < 400; ++i) tick();
  for (u8 axis = 0; axis < 6; ++axis) {
    EXPECT_NE(bus.drive(axis).state(), canopen::cia402::State::OperationEnabled)
        << "axis " << int(axis);
  }
}

TEST_F(SimTest, FrameStormIsABusOverload) {
  bring_up_and_enable();
  bus.start_storm(0x7F0, 50000);  // a foreign node at low priority, 50 ms
  int n = 0;
  const BusReport r = until_fault(20, n);
  EXPECT_EQ(r.status, Status::BusOverload) << master.last_fault_message();
  EXPECT_EQ(r.axis, 6);
}

TEST_F(SimTest, MalformedAdapterLineIsAMalformedFrame) {
  bring_up_and_enable();
  bus.inject_malformed("t1857G");
  int n = 0;
  const BusReport r = until_fault(5, n);
  EXPECT_EQ(r.status, Status::MalformedFrame);
  EXPECT_EQ(r.axis, 6);
  EXPECT_EQ(n, 1);
}

TEST_F(SimTest, UnpluggedAdapterThrowsBusError) {
  bring_up_and_enable();
  bus.disconnect();
  EXPECT_THROW(tick(), BusError);
}

TEST(SimConfig, OneKilohertzSyncIsRefusedOnTheSimulatedBus) {
  SimulatedBus bus;
  MasterConfig c;
  c.sync_period = 1000us;
  ServoBusMaster m(bus, c);
  EXPECT_EQ(m.config_result().status, Status::InvalidArgument);
  EXPECT_EQ(m.bring_up(100ms).status, Status::InvalidArgument);
}

}  // namespace
}  // namespace tendril::can::test
