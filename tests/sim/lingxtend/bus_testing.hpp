// Helpers of the drive and bus tests: a master written by hand with the core codec.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/lingxtend_setup.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/canopen/sdo.hpp"
#include "tendril/sim/lingxtend/simulated_bus.hpp"

namespace tendril::sim::lingxtend::test {

namespace co = canopen;
using namespace std::chrono_literals;

// Every frame the master receives within `us` of simulated time.
inline std::vector<co::Frame> drain(SimulatedBus& bus, std::uint64_t us) {
  std::vector<co::Frame> out;
  const std::uint64_t end = bus.now_us() + us;
  co::Frame f{};
  while (bus.now_us() < end) {
    const auto left = std::chrono::microseconds(end - bus.now_us());
    if (bus.receive(f, left) == can::RxStatus::Frame) out.push_back(f);
  }
  while (bus.receive(f, 0us) == can::RxStatus::Frame) out.push_back(f);
  return out;
}

// The SDO answer of `node` to `request`, within 10 ms.
inline co::sdo::Response sdo(SimulatedBus& bus, std::uint8_t node, const co::Frame& request) {
  EXPECT_TRUE(bus.send(request));
  const std::uint64_t end = bus.now_us() + 10'000;
  co::Frame f{};
  while (bus.now_us() < end) {
    if (bus.receive(f, std::chrono::microseconds(end - bus.now_us())) != can::RxStatus::Frame) {
      continue;
    }
    co::sdo::Response r{};
    if (co::sdo::decode_response(f, r) == Status::Ok && r.node == node) return r;
  }
  ADD_FAILURE() << "no SDO answer from node " << int(node);
  return co::sdo::Response{};
}

// The bring-up of lingxtend_setup.hpp for `node`; returns the abort codes seen (none: empty).
inline std::vector<std::uint32_t> bring_up(SimulatedBus& bus, std::uint8_t node) {
  std::vector<std::uint32_t> aborts;
  for (std::uint8_t step = 0; step < co::lingxtend_bus::k_setup_writes; ++step) {
    const co::lingxtend_bus::SdoWrite w = co::lingxtend_bus::setup_write(node, step);
    const co::sdo::Response r =
        sdo(bus, node, co::sdo::download_request(node, w.index, w.subindex, w.value, w.size));
    if (r.kind == co::sdo::ResponseKind::Abort) aborts.push_back(r.value);
  }
  return aborts;
}

// One cycle to `node`: RPDO1 + RPDO2, then SYNC.
inline void cycle(SimulatedBus& bus, std::uint8_t node, std::uint16_t cw, std::int8_t mode,
                  std::int32_t pos, std::int32_t vel = 0, std::int16_t torque = 0) {
  EXPECT_TRUE(bus.send(co::pdo::encode(node, co::pdo::Rpdo1{cw, mode, pos})));
  EXPECT_TRUE(bus.send(co::pdo::encode(node, co::pdo::Rpdo2{vel, torque})));
  EXPECT_TRUE(bus.send(co::nmt::sync_frame()));
}

// The last TPDO1 of `node` among `frames`; false when there is none.
inline bool last_tpdo1(const std::vector<co::Frame>& frames, std::uint8_t node,
                       co::pdo::Tpdo1& out) {
  bool found = false;
  for (const co::Frame& f : frames) {
    if (f.id == co::cob_id(co::k_cob_tpdo1, node) && co::pdo::decode(f, out) == Status::Ok) {
      found = true;
    }
  }
  return found;
}

// Node `node` started and enabled in `mode` (through the CiA 402 states, a cycle each, 5 ms
// apart), holding its position; returns its position in counts.
inline std::int32_t enable(SimulatedBus& bus, std::uint8_t node, std::int8_t mode = 8) {
  EXPECT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Start, node)));
  bus.advance_by(1000);
  std::int32_t pos = bus.drive(static_cast<std::uint8_t>(node - 1)).servo().state().position_counts;
  for (std::uint16_t cw : {0x0006, 0x0007, 0x000F, 0x000F}) {
    cycle(bus, node, cw, mode, pos);
    drain(bus, 5000);
  }
  EXPECT_EQ(bus.drive(static_cast<std::uint8_t>(node - 1)).state(),
            co::cia402::State::OperationEnabled);
  return pos;
}

}  // namespace tendril::sim::lingxtend::test
