// The virtual CiA 402 drive on the simulated bus, driven by a master written by hand with the
// core codec: boot-up, the bring-up SDO writes, abort codes, the state machine, the modes, the
// PDO exchange at SYNC, heartbeats, EMCY and the fault reaction.
#include "tendril/sim/lingxtend/drive.hpp"

#include <gtest/gtest.h>

#include "bus_testing.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/lingxtend_units.hpp"
#include "tendril/canopen/objects.hpp"

namespace tendril::sim::lingxtend {
namespace {

using namespace test;
using co::cia402::State;

// Power-on: each drive sends its boot-up message, then heartbeats every 50 ms in
// pre-operational.
TEST(Drive, BootsAndSendsHeartbeats) {
  SimulatedBus bus;
  const auto frames = drain(bus, 120'000);
  int boot[7] = {}, beats[7] = {};
  for (const co::Frame& f : frames) {
    std::uint8_t node = 0;
    co::nmt::State s{};
    if (co::nmt::decode_heartbeat(f, node, s) != Status::Ok) continue;
    ASSERT_LE(node, 6);
    if (s == co::nmt::State::BootUp) ++boot[node];
    if (s == co::nmt::State::PreOperational) ++beats[node];
  }
  for (int n = 1; n <= 6; ++n) {
    EXPECT_EQ(boot[n], 1) << n;
    EXPECT_EQ(beats[n], 2) << n;  // at 50 and 100 ms
  }
}

// The master's bring-up writes (lingxtend_setup.hpp) are all accepted, by every drive.
TEST(Drive, AcceptsTheBringUpWrites) {
  SimulatedBus bus;
  for (std::uint8_t node = 1; node <= 6; ++node) {
    const auto aborts = bring_up(bus, node);
    EXPECT_TRUE(aborts.empty()) << "node " << int(node) << " aborted " << std::hex
                                << (aborts.empty() ? 0 : aborts[0]);
  }
}

// Wrong requests get CiA 301's abort codes.
TEST(Drive, AbortsWrongRequestsWithTheirCodes) {
  SimulatedBus bus;
  struct Case {
    co::Frame request;
    co::sdo::Abort expected;
  };
  const std::uint8_t n = 3;
  const Case cases[] = {
      {co::sdo::upload_request(n, 0x2000, 0), co::sdo::Abort::NoObject},
      {co::sdo::download_request(n, 0x2000, 0, 1, 1), co::sdo::Abort::NoObject},
      {co::sdo::download_request(n, co::od::k_controlword, 0, 6, 4), co::sdo::Abort::TooLong},
      {co::sdo::download_request(n, co::od::k_target_position, 0, 6, 2), co::sdo::Abort::TooShort},
      {co::sdo::download_request(n, co::od::k_statusword, 0, 6, 2), co::sdo::Abort::ReadOnly},
      {co::sdo::upload_request(n, co::od::k_statusword, 1), co::sdo::Abort::NoSubindex},
      {co::sdo::download_request(n, co::od::k_modes_of_operation, 0, 1, 1),
       co::sdo::Abort::InvalidValue},  // profile position: not served
      {co::sdo::download_request(n, co::od::k_quick_stop_option, 0, 6, 2),
       co::sdo::Abort::InvalidValue},
      // Mapping an enabled PDO, mapping an object outside the layout, a foreign COB-ID.
      {co::sdo::download_request(n, 0x1A00, 0, 0, 1), co::sdo::Abort::CannotStoreState},
      {co::sdo::download_request(n, 0x1800, 1, 0x80000184u, 4), co::sdo::Abort::InvalidValue},
      {co::sdo::download_request(n, 0x1800, 2, 254, 1), co::sdo::Abort::InvalidValue},
  };
  for (const Case& c : cases) {
    const co::sdo::Response r = sdo(bus, n, c.request);
    EXPECT_EQ(r.kind, co::sdo::ResponseKind::Abort) << std::hex << co::get_u16(&c.request.data[1]);
    EXPECT_EQ(r.value, static_cast<std::uint32_t>(c.expected))
        << std::hex << co::get_u16(&c.request.data[1]) << ": " << co::sdo::abort_text(r.value);
  }
  // With the TPDO disabled and its count cleared, an unmappable entry is refused.
  EXPECT_EQ(sdo(bus, n, co::sdo::download_request(n, 0x1800, 1, 0x80000183u, 4)).kind,
            co::sdo::ResponseKind::Downloaded);
  EXPECT_EQ(sdo(bus, n, co::sdo::download_request(n, 0x1A00, 0, 0, 1)).kind,
            co::sdo::ResponseKind::Downloaded);
  const co::sdo::Response r = sdo(
      bus, n, co::sdo::download_request(n, 0x1A00, 1, co::pdo::mapping_entry(0x6077, 0, 16), 4));
  EXPECT_EQ(r.value, static_cast<std::uint32_t>(co::sdo::Abort::NotMappable));
  // Enabling it with no mapping is refused too.
  EXPECT_EQ(sdo(bus, n, co::sdo::download_request(n, 0x1800, 1, 0x183u, 4)).value,
            static_cast<std::uint32_t>(co::sdo::Abort::ParameterIncompatible));
}

// Reads return the objects with their sizes: identity, rated values, position.
TEST(Drive, AnswersReads) {
  SimulatedBus bus;
  const co::sdo::Response dt = sdo(bus, 1, co::sdo::upload_request(1, co::od::k_device_type, 0));
  EXPECT_EQ(dt.kind, co::sdo::ResponseKind::Uploaded);
  EXPECT_EQ(dt.value & 0xFFFF, 402u);
  const co::sdo::Response rt = sdo(bus, 3, co::sdo::upload_request(3, co::od::k_rated_torque, 0));
  EXPECT_EQ(rt.value, 20000u);  // mN m
  const co::sdo::Response pos =
      sdo(bus, 1, co::sdo::upload_request(1, co::od::k_position_actual, 0));
  EXPECT_EQ(pos.size, 4);
  EXPECT_EQ(static_cast<std::int32_t>(pos.value), bus.drive(0).servo().state().position_counts);
  const co::sdo::Response sw = sdo(bus, 1, co::sdo::upload_request(1, co::od::k_statusword, 0));
  EXPECT_EQ(co::cia402::decode_state(static_cast<std::uint16_t>(sw.value)),
            State::SwitchOnDisabled);
}

// PDOs flow only in operational; after each SYNC come TPDO1 and TPDO2; the state machine
// walks to operation enabled one controlword per SYNC.
TEST(Drive, WalksTheStateMachineAtSync) {
  SimulatedBus bus;
  cycle(bus, 1, 0x0006, 8, 0);
  co::pdo::Tpdo1 t{};
  EXPECT_FALSE(last_tpdo1(drain(bus, 5000), 1, t));  // pre-operational: no PDOs
  EXPECT_EQ(bus.drive(0).state(), State::SwitchOnDisabled);
  ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Start, 0)));
  bus.advance_by(1000);
  const std::int32_t pos = bus.drive(0).servo().state().position_counts;
  const State expect[] = {State::ReadyToSwitchOn, State::SwitchedOn, State::OperationEnabled};
  const std::uint16_t cws[] = {0x0006, 0x0007, 0x000F};
  for (int i = 0; i < 3; ++i) {
    cycle(bus, 1, cws[i], 8, pos);
    drain(bus, 5000);
    EXPECT_EQ(bus.drive(0).state(), expect[i]);
  }
  cycle(bus, 1, 0x000F, 8, pos);
  const auto frames = drain(bus, 5000);
  ASSERT_TRUE(last_tpdo1(frames, 1, t));
  EXPECT_EQ(co::cia402::decode_state(t.statusword), State::OperationEnabled);
  EXPECT_EQ(t.mode_display, 8);
  EXPECT_NEAR(t.position_actual, pos, 3);
  bool tpdo2 = false;
  for (const co::Frame& f : frames) tpdo2 = tpdo2 || f.id == 0x281;
  EXPECT_TRUE(tpdo2);
}

// CSP: targets sent each cycle move the axis; CSV and CST change the mode display and move it
// as their setpoints say.
TEST(Drive, FollowsTargetsInTheThreeModes) {
  SimulatedBus bus;
  const std::int32_t p0 = enable(bus, 1);
  const std::int32_t step = co::lingxtend_bus::to_counts<double>(0, 0.0002);  // 0.2 mm/cycle
  std::int32_t target = p0;
  for (int i = 0; i < 50; ++i) {  // 50 cycles of 5 ms: 10 mm at 40 mm/s
    target += step;
    cycle(bus, 1, 0x000F, 8, target, co::lingxtend_bus::to_counts<double>(0, 0.04));
    drain(bus, 5000);
  }
  for (int i = 0; i < 40; ++i) {  // then hold, without feed-forward
    cycle(bus, 1, 0x000F, 8, target);
    drain(bus, 5000);
  }
  EXPECT_NEAR(bus.drive(0).servo().state().position_counts, p0 + 50 * step, 3);
  // CSV at 50 mm/s for 0.2 s.
  const double x1 = bus.drive(0).servo().state().measured_position;
  for (int i = 0; i < 40; ++i) {
    cycle(bus, 1, 0x000F, 9, 0, co::lingxtend_bus::to_counts<double>(0, 0.05));
    drain(bus, 5000);
  }
  EXPECT_EQ(bus.drive(0).servo().state().mode, DriveMode::Velocity);
  EXPECT_NEAR(bus.drive(0).servo().state().measured_position - x1, 0.05 * 0.2, 1.5e-3);
  // CST: 100 N forward accelerates the carriage.
  for (int i = 0; i < 10; ++i) {
    cycle(bus, 1, 0x000F, 10, 0, 0, co::lingxtend_bus::to_torque_per_mille<double>(0, 100.0));
    drain(bus, 5000);
  }
  EXPECT_EQ(bus.drive(0).servo().state().mode, DriveMode::Torque);
  EXPECT_GT(bus.drive(0).servo().state().load_velocity, 0.2);
}

// A quick stop ramps down, then the drive falls to switch on disabled with the brake on.
TEST(Drive, QuickStopEndsSwitchedOffWithTheBrake) {
  SimulatedBus bus;
  enable(bus, 2, 9);
  for (int i = 0; i < 40; ++i) {
    cycle(bus, 2, 0x000F, 9, 0, co::lingxtend_bus::to_counts<double>(1, 0.5));
    drain(bus, 5000);
  }
  cycle(bus, 2, 0x0002, 9, 0);
  drain(bus, 5000);
  EXPECT_EQ(bus.drive(1).state(), State::QuickStopActive);
  for (int i = 0; i < 40; ++i) {
    cycle(bus, 2, 0x0002, 9, 0);
    drain(bus, 5000);
  }
  EXPECT_EQ(bus.drive(1).state(), State::SwitchOnDisabled);
  EXPECT_TRUE(bus.drive(1).servo().state().brake_engaged);
  EXPECT_EQ(bus.drive(1).servo().state().load_velocity, 0.0);
}

// An injected over-temperature: EMCY 0x4310 with the temperature bit, the fault reaction ramps
// the axis down, Fault in the statusword; a fault reset (rising edge of bit 7) clears it with
// EMCY 0x0000.
TEST(Drive, FaultSendsEmcyRampsDownAndResets) {
  SimulatedBus bus;
  enable(bus, 4, 9);  // theta2
  for (int i = 0; i < 20; ++i) {
    cycle(bus, 4, 0x000F, 9, 0, co::lingxtend_bus::to_counts<double>(3, 1.0));
    drain(bus, 5000);
  }
  bus.raise_drive_fault(3, co::emcy::k_drive_overtemp);
  std::vector<co::Frame> frames;
  for (int i = 0; i < 40; ++i) {
    cycle(bus, 4, 0x000F, 9, 0, co::lingxtend_bus::to_counts<double>(3, 1.0));
    for (const co::Frame& f : drain(bus, 5000)) frames.push_back(f);
  }
  co::emcy::Message m{};
  bool got = false;
  for (const co::Frame& f : frames) {
    if (co::emcy::decode(f, m) == Status::Ok && m.node == 4) got = true;
    if (got) break;
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(m.error_code, co::emcy::k_drive_overtemp);
  EXPECT_NE(m.error_register & co::emcy::k_er_temperature, 0);
  co::pdo::Tpdo1 t{};
  ASSERT_TRUE(last_tpdo1(frames, 4, t));
  EXPECT_EQ(co::cia402::decode_state(t.statusword), State::Fault);
  EXPECT_TRUE(bus.drive(3).servo().state().brake_engaged);
  EXPECT_EQ(bus.drive(3).servo().state().load_velocity, 0.0);
  // The target velocity still asked for does not restart it: reset, then the states again.
  cycle(bus, 4, 0x0000, 9, 0);
  drain(bus, 5000);
  cycle(bus, 4, 0x0080, 9, 0);
  frames = drain(bus, 5000);
  EXPECT_EQ(bus.drive(3).state(), State::SwitchOnDisabled);
  got = false;
  for (const co::Frame& f : frames) {
    if (co::emcy::decode(f, m) == Status::Ok && m.node == 4 && co::emcy::is_reset(m)) got = true;
  }
  EXPECT_TRUE(got);
}

// A following error detected by the drive itself (the axis jammed) arrives as EMCY 0x8611.
TEST(Drive, FollowingErrorArrivesAsEmcy) {
  SimulatedBus bus;
  const std::int32_t p0 = enable(bus, 3);  // theta1
  bus.drive(2).servo().set_external_effort(-500);
  std::vector<co::Frame> frames;
  for (int i = 0; i < 40; ++i) {
    cycle(bus, 3, 0x000F, 8, p0 + co::lingxtend_bus::to_counts<double>(2, 0.01 * i));
    for (const co::Frame& f : drain(bus, 5000)) frames.push_back(f);
  }
  co::emcy::Message m{};
  bool got = false;
  for (const co::Frame& f : frames) {
    if (!got && co::emcy::decode(f, m) == Status::Ok && m.node == 3) got = true;
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(m.error_code, co::emcy::k_following_error);
}

// A master that stops sending SYNC: the drive faults (0x8130) and stops its axis.
TEST(Drive, StopsWhenTheSyncsStop) {
  SimulatedBus bus;
  enable(bus, 1, 9);
  for (int i = 0; i < 20; ++i) {
    cycle(bus, 1, 0x000F, 9, 0, co::lingxtend_bus::to_counts<double>(0, 0.3));
    drain(bus, 5000);
  }
  drain(bus, 400'000);
  EXPECT_EQ(bus.drive(0).state(), State::Fault);
  EXPECT_EQ(bus.drive(0).error_code(), co::emcy::k_heartbeat_error);
  EXPECT_EQ(bus.drive(0).servo().state().load_velocity, 0.0);
}

// NMT stop silences PDOs and SDO; reset node boots again (boot-up message, pre-operational).
TEST(Drive, NmtStopAndReset) {
  SimulatedBus bus;
  drain(bus, 1000);
  ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::Stop, 5)));
  bus.advance_by(1000);
  EXPECT_EQ(bus.drive(4).nmt_state(), co::nmt::State::Stopped);
  ASSERT_TRUE(bus.send(co::sdo::upload_request(5, co::od::k_statusword, 0)));
  for (const co::Frame& f : drain(bus, 10'000)) EXPECT_NE(f.id, 0x585u);
  ASSERT_TRUE(bus.send(co::nmt::command_frame(co::nmt::Command::ResetNode, 5)));
  bool boot = false;
  for (const co::Frame& f : drain(bus, 10'000)) boot = boot || (f.id == 0x705 && f.data[0] == 0);
  EXPECT_TRUE(boot);
  EXPECT_EQ(bus.drive(4).nmt_state(), co::nmt::State::PreOperational);
}

}  // namespace
}  // namespace tendril::sim::lingxtend
