// The servo-bus master's cyclic path allocates nothing: read(), write(), enable() and
// quick_stop() over thousands of cycles, faults and their messages included, with the global
// operator new counted. The bus here is a fixed ring (no containers that grow), its drives
// answer every SYNC and send heartbeats; faults are scripted on a timetable.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>

#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/pdo.hpp"

namespace {
// Allocations while `counting`.
bool counting = false;
long allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace tendril::can::test {
namespace {

namespace co = canopen;

// Six drives that hold "operation enabled" while told to enable, follow the target position,
// answer each SYNC with TPDO1 + TPDO2 and send a heartbeat every 50 ms; a fixed receive ring.
class RingBus : public Bus {
 public:
  bool send(const Frame& f) override {
    if (refuse_all) return false;
    if (co::nmt::is_sync(f)) {
      for (u8 a = 0; a < 6; ++a) {
        const u8 node = static_cast<u8>(a + 1);
        push(co::pdo::encode(node,
                             co::pdo::Tpdo1{co::cia402::statusword_of(state[a]), 8, position[a]}));
        push(co::pdo::encode(node, co::pdo::Tpdo2{0, 100, 0}));
      }
    } else if (co::service_of(f) == co::Service::Rpdo1) {
      co::pdo::Rpdo1 p{};
      const u8 a = static_cast<u8>(co::node_of(f.id) - 1);
      if (co::pdo::decode(f, p) == Status::Ok && a < 6) {
        position[a] = p.target_position;
        const u16 cw = p.controlword;
        state[a] = (cw & 0x0F) == 0x0F   ? co::cia402::State::OperationEnabled
                   : (cw & 0x07) == 0x07 ? co::cia402::State::SwitchedOn
                   : (cw & 0x06) == 0x06 ? co::cia402::State::ReadyToSwitchOn
                                         : co::cia402::State::SwitchOnDisabled;
      }
    }
    return true;
  }
  RxStatus receive(Frame& out, Microseconds) override {
    if (malformed_next) {
      malformed_next = false;
      return RxStatus::Malformed;
    }
    if (head == tail) return RxStatus::Empty;
    out = ring[head++ % ring.size()];
    return RxStatus::Frame;
  }
  const std::string& malformed_text() const override { return text; }
  const std::string& name() const override { return bus_name; }
  std::uint32_t bitrate() const override { return 1000000; }

  void push(const Frame& f) {
    if (tail - head < ring.size()) ring[tail++ % ring.size()] = f;
  }
  void heartbeats(u32 now_us) {
    if (now_us - last_heartbeat_us < 50000) return;
    last_heartbeat_us = now_us;
    for (u8 node = 1; node <= 6; ++node) {
      push(co::nmt::heartbeat_frame(node, co::nmt::State::Operational));
    }
  }

  std::array<Frame, 512> ring{};
  usize head = 0, tail = 0;
  std::array<co::cia402::State, 6> state{};
  std::array<i32, 6> position{};
  bool refuse_all = false;
  bool malformed_next = false;
  u32 last_heartbeat_us = 0;
  std::string text = "t12G1AA: bad hex digit";
  std::string bus_name = "ring";
};

TEST(ServoBusAllocation, CyclicPathAllocatesNothingFaultsIncluded) {
  RingBus bus;
  MasterConfig config;
  config.sync_period = Microseconds{5000};
  ServoBusMaster master(bus, config);  // the constructor may allocate (its refusal text)
  ServoBusMaster::Feedback fb[6]{};
  ServoBusMaster::Command cmd[6]{};
  int faults = 0;
  counting = true;
  master.enable(true, 0);
  for (u32 ms = 1; ms <= 5000; ++ms) {
    const u32 now = ms * 1000;
    bus.heartbeats(now);
    if (ms == 1000) bus.push(co::emcy::encode(3, co::emcy::k_overcurrent, 0x03));
    if (ms == 1500) bus.malformed_next = true;
    if (ms == 2000) {
      Frame f = co::pdo::encode(4, co::pdo::Tpdo1{0x0037, 8, 0});
      f.dlc = 3;
      bus.push(f);
    }
    if (ms == 2500) {
      for (int i = 0; i < 50; ++i)
        bus.push(co::nmt::heartbeat_frame(1, co::nmt::State::Operational));
    }
    if (ms == 3000) bus.refuse_all = true;
    if (ms == 3010) bus.refuse_all = false;
    if (ms == 3500) master.quick_stop(now);
    if (ms == 4000) master.enable(true, now);
    if (ms == 4500) cmd[2].position = std::numeric_limits<double>::quiet_NaN();  // refused
    if (ms == 4501) cmd[2].position = 0.0;
    const controller::BusReport r = master.read(fb, now);
    if (r.status != Status::Ok) ++faults;
    for (int i = 0; i < 6; ++i) {
      if (ms != 4500) cmd[i].position = fb[i].position;
    }
    master.write(cmd, now);
  }
  counting = false;
  EXPECT_EQ(allocations, 0);
  // EMCY, malformed input, wrong-length TPDO1, storm, refused sends, NaN at least: each once.
  EXPECT_GE(faults, 6);
  EXPECT_GT(master.stats().syncs, 990u);
}

}  // namespace
}  // namespace tendril::can::test
