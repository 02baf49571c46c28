// The emulated SLCAN adapter on a real pty: Lawicel commands and replies as a terminal sees
// them, and can::SlcanBus (the transport a master uses for a USB-CAN stick) reaching the
// virtual drives through it; the adapter's faults (wrong bit rate, a garbled line, unplugged).
#include "tendril/sim/lingxtend/slcan_adapter.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "tendril/can/servo_bus_master.hpp"
#include "tendril/can/slcan_bus.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/objects.hpp"
#include "tendril/canopen/sdo.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::sim::lingxtend {
namespace {

using namespace std::chrono_literals;
namespace co = canopen;

// Writes `command` and reads what comes back within `wait`, less the drives' heartbeat lines
// ("t7nn1..") that stream in while the channel is open.
std::string ask(link::ByteStream& port, std::string_view command,
                std::chrono::milliseconds wait = 50ms) {
  port.write(command);
  std::string out;
  const auto end = std::chrono::steady_clock::now() + wait;
  char buf[256];
  while (std::chrono::steady_clock::now() < end) out.append(buf, port.read(buf, sizeof buf, 10ms));
  for (std::size_t at = out.find("t7"); at != std::string::npos; at = out.find("t7", at)) {
    const std::size_t cr = out.find('\r', at);
    out.erase(at, cr == std::string::npos ? std::string::npos : cr - at + 1);
  }
  return out;
}

// The first frame with identifier `id` within `wait`.
bool receive_id(can::Bus& bus, std::uint32_t id, co::Frame& out,
                std::chrono::milliseconds wait = 2000ms) {
  const auto end = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < end) {
    if (bus.receive(out, 10ms) == can::RxStatus::Frame && out.id == id) return true;
  }
  return false;
}

TEST(SlcanAdapter, AnswersLawicelCommands) {
  SimulatedBus bus;
  SlcanAdapter adapter(bus);
  link::SerialPort port(adapter.client_path());
  EXPECT_EQ(ask(port, "V\r"), "V1013\r");
  EXPECT_EQ(ask(port, "F\r"), "\a");      // channel closed
  EXPECT_EQ(ask(port, "t0000\r"), "\a");  // no frames while closed
  EXPECT_EQ(ask(port, "O\r"), "\a");      // no bit rate yet
  EXPECT_EQ(ask(port, "S9\r"), "\a");     // no such rate
  EXPECT_EQ(ask(port, "S8\r"), "\r");
  EXPECT_EQ(ask(port, "Z0\r"), "\r");
  EXPECT_EQ(ask(port, "O\r"), "\r");
  EXPECT_EQ(ask(port, "S8\r"), "\a");  // not while open
  EXPECT_EQ(ask(port, "F\r"), "F00\r");
  // An SDO read of node 1's device type: queued ("z"), then the answer as a frame line.
  const std::string r = ask(port, "t60184000100000000000\r", 300ms);
  EXPECT_EQ(r.substr(0, 2), "z\r");
  EXPECT_NE(r.find("t58184300100092010200\r"), std::string::npos) << r;
  EXPECT_EQ(ask(port, "C\r"), "\r");
  EXPECT_EQ(ask(port, "C\r"), "\a");
  EXPECT_EQ(ask(port, "X\r"), "\a");
}

// SlcanBus opens the emulated adapter (C, S8, Z0, O) and reaches the drives: NMT start, the
// SYNC, the TPDOs back; an SDO read answered.
TEST(SlcanAdapter, SlcanBusTalksToTheVirtualDrives) {
  SimulatedBus bus;
  SlcanAdapter adapter(bus);
  auto slcan = can::SlcanBus::open(adapter.client_path(), 1'000'000);
  EXPECT_TRUE(adapter.channel_open());
  ASSERT_TRUE(slcan->send(co::sdo::upload_request(3, co::od::k_rated_torque, 0)));
  co::Frame f{};
  ASSERT_TRUE(receive_id(*slcan, 0x583, f));
  co::sdo::Response r{};
  ASSERT_EQ(co::sdo::decode_response(f, r), Status::Ok);
  EXPECT_EQ(r.value, 20000u);
  ASSERT_TRUE(slcan->send(co::nmt::command_frame(co::nmt::Command::Start, 0)));
  std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(slcan->send(co::nmt::sync_frame()));
  ASSERT_TRUE(receive_id(*slcan, 0x186, f));
  EXPECT_EQ(f.dlc, 7);
  ASSERT_TRUE(receive_id(*slcan, 0x286, f));
  EXPECT_GT(adapter.stats().frames_out, 3u);
}

// A channel at the wrong bit rate hears nothing and its frames are refused (BELL).
TEST(SlcanAdapter, WrongBitRateHearsNothing) {
  SimulatedBus bus;
  SlcanAdapter adapter(bus);
  auto slcan = can::SlcanBus::open(adapter.client_path(), 500'000);
  ASSERT_TRUE(slcan->send(co::nmt::sync_frame()));
  co::Frame f{};
  EXPECT_FALSE(receive_id(*slcan, 0x701, f, 200ms));  // not even the heartbeats
  EXPECT_GE(slcan->refused_after_send(), 1u);
}

// A garbled line on the wire reaches SlcanBus as Malformed; an unplugged adapter makes it
// throw.
TEST(SlcanAdapter, GarbledLineAndUnplug) {
  SimulatedBus bus;
  SlcanAdapter adapter(bus);
  auto slcan = can::SlcanBus::open(adapter.client_path(), 1'000'000);
  adapter.with_bus([](SimulatedBus& b) { b.inject_malformed("t1G30102"); });
  co::Frame f{};
  bool malformed = false;
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (!malformed && std::chrono::steady_clock::now() < end) {
    malformed = slcan->receive(f, 10ms) == can::RxStatus::Malformed;
  }
  ASSERT_TRUE(malformed);
  EXPECT_NE(slcan->malformed_text().find("t1G30102"), std::string::npos) << slcan->malformed_text();
  adapter.with_bus([](SimulatedBus& b) { b.disconnect(); });
  EXPECT_THROW(
      {
        for (int i = 0; i < 300; ++i) slcan->receive(f, 10ms);
      },
      can::BusError);
}

// The servo-bus master over SlcanBus on the pty, as on a USB-CAN stick: bring-up of the six
// virtual drives, enabling, a few cycles on the wall clock at the 5 ms sync period, and a
// drive fault reported by name.
TEST(SlcanAdapter, MasterBringsUpTheDrivesThroughThePty) {
  SimulatedBus bus;
  SlcanAdapter adapter(bus);
  auto slcan = can::SlcanBus::open(adapter.client_path(), 1'000'000);
  can::MasterConfig config;
  config.sync_period = std::chrono::microseconds(5000);
  can::ServoBusMaster master(*slcan, config);
  const can::MasterResult r = master.bring_up(500ms);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] {
    return static_cast<u32>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0)
            .count());
  };
  can::ServoBusMaster::Command cmd[6]{};
  can::ServoBusMaster::Feedback fb[6]{};
  master.read(fb, now());
  for (int a = 0; a < 6; ++a) cmd[a] = {controller::ServoMode::Position, fb[a].position, 0, 0};
  master.enable(true, now());
  bool all = false;
  for (int i = 0; i < 400 && !all; ++i) {  // up to 2 s
    std::this_thread::sleep_for(5ms);
    const controller::BusReport rep = master.read(fb, now());
    ASSERT_EQ(rep.status, Status::Ok) << master.last_fault_message();
    master.write(cmd, now());
    all = true;
    for (int a = 0; a < 6; ++a) all = all && fb[a].enabled;
  }
  ASSERT_TRUE(all);
  adapter.with_bus([](SimulatedBus& b) { b.raise_drive_fault(2, co::emcy::k_device_overtemp); });
  controller::BusReport rep{Status::Ok, 6, 0};
  for (int i = 0; i < 200 && rep.status == Status::Ok; ++i) {
    std::this_thread::sleep_for(5ms);
    rep = master.read(fb, now());
    master.write(cmd, now());
  }
  EXPECT_EQ(rep.status, Status::ServoFault);
  EXPECT_EQ(rep.axis, 2);
  std::printf("over the pty: %s\n", master.last_fault_message());
}

}  // namespace
}  // namespace tendril::sim::lingxtend
