// The simulated wire: frame times at the bit rate, arbitration order, the master's queues and
// overload, time passing in receive(), and each injected fault.
#include "tendril/sim/lingxtend/simulated_bus.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "bus_testing.hpp"
#include "tendril/canopen/bit_time.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/objects.hpp"

namespace tendril::sim::lingxtend {
namespace {

using namespace test;
namespace bt = co::bit_time;

// Every frame's length lies between the nominal length and the worst-case stuffing of
// bit_time.hpp; content decides where (long runs of equal bits stuff, alternating bits do not).
TEST(SimulatedBus, FrameBitsLieBetweenNominalAndWorstCase) {
  std::mt19937 rng(20240611u);
  for (int i = 0; i < 5000; ++i) {
    co::Frame f = co::blank_frame(rng() & 0x7FF, static_cast<std::uint8_t>(rng() % 9));
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    const std::uint32_t bits = stuffed_frame_bits(f);
    ASSERT_GE(bits, bt::frame_bits(f.dlc)) << f.id;
    ASSERT_LE(bits, bt::worst_frame_bits(f.dlc)) << f.id;
  }
  co::Frame zeros = co::blank_frame(0x000, 8), alternating = co::blank_frame(0x555, 8);
  for (auto& b : alternating.data) b = 0x55;
  EXPECT_GT(stuffed_frame_bits(zeros), stuffed_frame_bits(alternating) + 10);
  // A remote frame carries no data whatever its dlc.
  co::Frame rtr = co::blank_frame(0x123, 8);
  rtr.rtr = true;
  EXPECT_LE(stuffed_frame_bits(rtr), bt::worst_frame_bits(0));
}

// A SYNC to an operational drive: the TPDO1 reaches the master after the SYNC's frame time, the
// drive's 40 us and the TPDO1's own frame time, to the microsecond at 1 Mbit/s; at 250 kbit/s
// the frames take four times as long.
TEST(SimulatedBus, FramesTakeTheirBitTime) {
  for (std::uint32_t rate : {1'000'000u, 250'000u}) {
    BusConfig c;
    c.bitrate = rate;
    c.drive_timing.sync_timeout_us = 0;
    SimulatedBus bus(c);
    for (std::uint8_t n = 2; n <= 6; ++n) bus.silence_node(n, true);
    ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Start, 1)));
    drain(bus, 2000);
    const std::uint64_t t0 = bus.now_us();
    ASSERT_TRUE(bus.send(co::nmt::sync_frame()));
    co::Frame f{};
    ASSERT_EQ(bus.receive(f, 10ms), can::RxStatus::Frame);
    ASSERT_EQ(f.id, 0x181u);
    const std::uint64_t sync_us = bt::bits_to_us(stuffed_frame_bits(co::nmt::sync_frame()), rate);
    const std::uint64_t tpdo_us = bt::bits_to_us(stuffed_frame_bits(f), rate);
    EXPECT_EQ(bus.now_us() - t0, sync_us + 40 + tpdo_us) << rate;
    EXPECT_EQ(bus.bitrate(), rate);
  }
}

// After a SYNC all twelve TPDOs are ready at once: they reach the master lowest id first (all
// TPDO1 0x181..0x186 before the TPDO2 0x281..0x286), back to back.
TEST(SimulatedBus, DeliversInArbitrationOrder) {
  SimulatedBus bus;
  ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Start, 0)));
  drain(bus, 60'000);  // past the first heartbeats
  ASSERT_TRUE(bus.send(co::nmt::sync_frame()));
  std::vector<std::uint32_t> ids;
  for (const co::Frame& f : drain(bus, 5000)) ids.push_back(f.id);
  const std::vector<std::uint32_t> expected = {0x181, 0x182, 0x183, 0x184, 0x185, 0x186,
                                               0x281, 0x282, 0x283, 0x284, 0x285, 0x286};
  EXPECT_EQ(ids, expected);
}

// The master's queue of 64: 100 frames offered at once, 64 wait (one more is on the wire at
// once), the rest are refused and counted; the queue drains at the wire's pace.
TEST(SimulatedBus, FullTransmitQueueRefusesFrames) {
  SimulatedBus bus;
  int accepted = 0;
  for (int i = 0; i < 100; ++i) {
    co::Frame f = co::blank_frame(0x600 + 7 + (i % 50), 8);  // SDO to absent nodes: no answer
    accepted += bus.send(f) ? 1 : 0;
  }
  EXPECT_EQ(accepted, 65);
  EXPECT_EQ(bus.stats().tx_dropped, 35u);
  bus.advance_by(3000);  // ~ 25 frames of 111..135 bits
  EXPECT_GT(bus.tx_pending(), 30u);
  EXPECT_LT(bus.tx_pending(), 45u);
  bus.advance_by(20'000);
  EXPECT_EQ(bus.tx_pending(), 0u);
}

// The LingXtend cycle (13 frames, ~2.5 ms) offered every 1 ms overloads the 1 Mbit/s bus: the
// queue fills and sends fail. Every 5 ms (bit_time.hpp's sync period) it fits.
TEST(SimulatedBus, ReportsOverloadWhenTheCycleDoesNotFit) {
  for (std::uint64_t period : {1000u, 5000u}) {
    SimulatedBus bus;
    ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Start, 0)));
    bus.advance_by(1000);
    int refused = 0;
    for (int c = 0; c < 200; ++c) {
      for (std::uint8_t n = 1; n <= 6; ++n) {
        refused += bus.send(co::pdo::encode(n, co::pdo::Rpdo1{0, 8, 0})) ? 0 : 1;
        refused += bus.send(co::pdo::encode(n, co::pdo::Rpdo2{0, 0})) ? 0 : 1;
      }
      refused += bus.send(co::nmt::sync_frame()) ? 0 : 1;
      drain(bus, period);
    }
    const double load = static_cast<double>(bus.stats().busy_us) / bus.now_us();
    std::printf("cycle every %llu us: %d frames refused, bus load %.0f %%\n",
                static_cast<unsigned long long>(period), refused, 100 * load);
    if (period == 1000) {
      EXPECT_GT(refused, 100);
      EXPECT_GT(load, 0.97);
    } else {
      EXPECT_EQ(refused, 0);
      EXPECT_LT(load, 0.6);
      EXPECT_GT(load, 0.45);
    }
  }
}

// receive() lets simulated time pass up to its timeout and no further; it returns as soon as a
// frame arrives.
TEST(SimulatedBus, ReceiveAdvancesSimulatedTime) {
  SimulatedBus bus;
  drain(bus, 1000);  // boot-up messages
  co::Frame f{};
  const std::uint64_t t0 = bus.now_us();
  EXPECT_EQ(bus.receive(f, 3ms), can::RxStatus::Empty);
  EXPECT_EQ(bus.now_us(), t0 + 3000);
  EXPECT_EQ(bus.receive(f, 0us), can::RxStatus::Empty);
  EXPECT_EQ(bus.now_us(), t0 + 3000);
  // The heartbeats at 50 ms: a long wait returns with the first.
  EXPECT_EQ(bus.receive(f, 1s), can::RxStatus::Frame);
  EXPECT_EQ(f.id, 0x701u);
  EXPECT_LT(bus.now_us(), 51'000u);
  EXPECT_GT(bus.now_us(), 50'000u);
  // advance_to keeps the axes in step with the bus's clock.
  bus.advance_to(200'000);
  EXPECT_EQ(bus.now_us(), 200'000u);
  for (std::uint8_t a = 0; a < 6; ++a) {
    EXPECT_EQ(bus.drive(a).servo().state().time_us, 200'000u);
  }
}

// A silenced node sends nothing (no heartbeat, no SDO answer) until its transmitter is back.
TEST(SimulatedBus, SilencedNodeSendsNothing) {
  SimulatedBus bus;
  bus.silence_node(2, true);
  ASSERT_TRUE(bus.send(co::sdo::upload_request(2, co::od::k_statusword, 0)));
  int from2 = 0, others = 0;
  for (const co::Frame& f : drain(bus, 120'000)) {
    (co::node_of(f.id) == 2 ? from2 : others) += 1;
  }
  EXPECT_EQ(from2, 0);
  EXPECT_GE(others, 10);  // boot-up and two heartbeats from the five others
  bus.silence_node(2, false);
  const co::sdo::Response r = sdo(bus, 2, co::sdo::upload_request(2, co::od::k_statusword, 0));
  EXPECT_EQ(r.kind, co::sdo::ResponseKind::Uploaded);
}

// A frame storm on id 0x001 holds the bus: no heartbeat and no SDO answer gets through, the
// master's queue fills; when it ends, traffic resumes.
TEST(SimulatedBus, FrameStormStarvesTheBus) {
  SimulatedBus bus;
  drain(bus, 1000);
  bus.start_storm(0x001, 200'000);
  int storm = 0, other = 0, refused = 0;
  for (int i = 0; i < 100; ++i) {
    refused += bus.send(co::sdo::upload_request(1, co::od::k_statusword, 0)) ? 0 : 1;
  }
  for (const co::Frame& f : drain(bus, 150'000)) (f.id == 0x001 ? storm : other) += 1;
  EXPECT_EQ(other, 0);
  EXPECT_GT(storm, 1000);
  EXPECT_GT(refused, 0);
  int sdo_answers = 0;
  for (const co::Frame& f : drain(bus, 200'000)) sdo_answers += f.id == 0x581 ? 1 : 0;
  EXPECT_GT(sdo_answers, 0);
  EXPECT_GT(bus.stats().storm_frames, 1000u);
}

// An RPDO with the wrong length is not processed: the drive answers with EMCY 0x8210. A TPDO
// of the wrong length from a foreign node reaches the master as it is (its decoder refuses it).
TEST(SimulatedBus, MalformedPdoIsReportedByTheDrive) {
  SimulatedBus bus;
  ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Start, 0)));
  drain(bus, 1000);
  co::Frame bad = co::pdo::encode(1, co::pdo::Rpdo1{0x000F, 8, 12345});
  bad.dlc = 5;
  bus.inject_frame(bad);
  co::Frame short_tpdo = co::blank_frame(0x182, 3);
  bus.inject_frame(short_tpdo);
  bool emcy = false, seen_short = false;
  for (const co::Frame& f : drain(bus, 5000)) {
    co::emcy::Message m{};
    if (co::emcy::decode(f, m) == Status::Ok && m.node == 1) {
      emcy = m.error_code == co::emcy::k_pdo_length &&
             (m.error_register & co::emcy::k_er_communication) != 0;
    }
    co::pdo::Tpdo1 t{};
    if (f.id == 0x182) seen_short = co::pdo::decode(f, t) == Status::MalformedFrame;
  }
  EXPECT_TRUE(emcy);
  EXPECT_TRUE(seen_short);
  EXPECT_EQ(bus.drive(0).bad_pdo_count(), 1u);
  EXPECT_EQ(bus.drive(0).state(), co::cia402::State::SwitchOnDisabled);  // nothing applied
}

// A garbled transport line: the next receive() says Malformed and shows it.
TEST(SimulatedBus, MalformedLineIsReported) {
  SimulatedBus bus;
  bus.inject_malformed("t18X7");
  co::Frame f{};
  EXPECT_EQ(bus.receive(f, 1ms), can::RxStatus::Malformed);
  EXPECT_EQ(bus.malformed_text(), "t18X7");
  EXPECT_EQ(bus.receive(f, 1ms), can::RxStatus::Frame);  // the boot-up messages follow
}

// Disconnected: every call throws BusError naming the bus.
TEST(SimulatedBus, DisconnectThrows) {
  SimulatedBus bus;
  bus.disconnect();
  co::Frame f{};
  EXPECT_THROW(bus.send(co::nmt::sync_frame()), can::BusError);
  try {
    bus.receive(f, 1ms);
    FAIL() << "receive after disconnect";
  } catch (const can::BusError& e) {
    EXPECT_NE(std::string(e.what()).find("simulated"), std::string::npos);
  }
  EXPECT_THROW(bus.advance_by(1000), can::BusError);
}

// An injected drive fault goes out as EMCY within the wire's time.
TEST(SimulatedBus, InjectedDriveFaultSendsEmcy) {
  SimulatedBus bus;
  drain(bus, 1000);
  bus.raise_drive_fault(5, co::emcy::k_overcurrent);
  co::Frame f{};
  ASSERT_EQ(bus.receive(f, 1ms), can::RxStatus::Frame);
  co::emcy::Message m{};
  ASSERT_EQ(co::emcy::decode(f, m), Status::Ok);
  EXPECT_EQ(m.node, 6);
  EXPECT_EQ(m.error_code, co::emcy::k_overcurrent);
  EXPECT_NE(m.error_register & co::emcy::k_er_current, 0);
  EXPECT_EQ(bus.drive(5).state(), co::cia402::State::Fault);  // it was not moving
}

}  // namespace
}  // namespace tendril::sim::lingxtend
