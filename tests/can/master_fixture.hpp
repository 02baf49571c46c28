// The servo-bus master on the scripted drives of fake_servo_bus.hpp, and the controller's cycle
// as the master's tests run it: advance the clock one sync period, read(), write().
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "fake_servo_bus.hpp"
#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/pdo.hpp"

namespace tendril::can::test {

using controller::BusReport;
using controller::ServoMode;
using namespace std::chrono_literals;

class MasterTest : public ::testing::Test {
 protected:
  FakeServoBus bus;
  ServoBusMaster master{bus};
  u32 now_us = 1000;
  ServoBusMaster::Feedback fb[6]{};
  ServoBusMaster::Command cmd[6]{};

  u32 period_us() const { return static_cast<u32>(master.config().sync_period.count()); }

  void bring_up() {
    const MasterResult r = master.bring_up(100ms);
    ASSERT_TRUE(r.ok()) << r.message;
  }

  // One controller cycle: the clock moves a sync period, the drives' heartbeats come due,
  // read() then write(). The report is read()'s.
  BusReport cycle() {
    now_us += period_us();
    bus.advance_to(now_us);
    const BusReport r = master.read(fb, now_us);
    master.write(cmd, now_us);
    return r;
  }

  // Cycles until every drive reports operation enabled; the number of cycles, or -1 after
  // `max`. Each cycle's command is the feedback's position (hold).
  int enable_all(int max = 20) {
    master.enable(true, now_us);
    for (int n = 1; n <= max; ++n) {
      const BusReport r = cycle();
      EXPECT_EQ(r.status, Status::Ok) << master.last_fault_message();
      for (int i = 0; i < 6; ++i) cmd[i].position = fb[i].position;
      bool all = true;
      for (const auto& f : fb) all = all && f.enabled;
      if (all) return n;
    }
    return -1;
  }

  // Cycles until read() reports something other than Ok; that report, with the number of
  // cycles it took in `cycles` (max + 1 when none came).
  BusReport until_fault(int max, int& cycles) {
    for (cycles = 1; cycles <= max; ++cycles) {
      const BusReport r = cycle();
      if (r.status != Status::Ok) return r;
    }
    return BusReport{Status::Ok, 6, 0};
  }

  // Frames the master tried to send from attempted[from] on, on COB-ID `id`.
  std::vector<Frame> attempted_on(u32 id, usize from = 0) const {
    std::vector<Frame> out;
    for (usize i = from; i < bus.attempted.size(); ++i)
      if (bus.attempted[i].id == id) out.push_back(bus.attempted[i]);
    return out;
  }
};

// The RPDO1 content of a frame.
inline canopen::pdo::Rpdo1 rpdo1_of(const Frame& f) {
  canopen::pdo::Rpdo1 p{};
  EXPECT_EQ(canopen::pdo::decode(f, p), Status::Ok);
  return p;
}

inline canopen::pdo::Rpdo2 rpdo2_of(const Frame& f) {
  canopen::pdo::Rpdo2 p{};
  EXPECT_EQ(canopen::pdo::decode(f, p), Status::Ok);
  return p;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace tendril::can::test
