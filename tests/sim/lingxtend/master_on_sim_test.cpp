// The host's servo-bus master on the simulated bus, seen from the plant's side (the master's own
// tests are tests/can/servo_bus_sim_test.cpp): a move ends where it was sent at the carriage
// itself, not only at the encoder; a drive fault with the controller's quick stop ends with
// every axis at rest and the faulted one braked.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/sim/lingxtend/simulated_bus.hpp"

namespace tendril::sim::lingxtend {
namespace {

using namespace std::chrono_literals;
using can::ServoBusMaster;
using controller::ServoMode;

constexpr std::uint32_t k_cycle_us = 5000;  // the bus's sync period at 1 Mbit/s

struct Rig {
  SimulatedBus bus;
  ServoBusMaster master{bus, can::MasterConfig{std::chrono::microseconds(k_cycle_us)}};
  ServoBusMaster::Command cmd[6]{};
  ServoBusMaster::Feedback fb[6]{};

  // One controller cycle in lock-step with the bus: read, then write, then let a cycle pass.
  controller::BusReport cycle() {
    const auto now = static_cast<u32>(bus.now_us());
    const controller::BusReport r = master.read(fb, now);
    master.write(cmd, now);
    bus.advance_by(k_cycle_us);
    return r;
  }
  void hold_where_they_are() {
    for (u8 a = 0; a < 6; ++a) {
      cmd[a] = ServoBusMaster::Command{ServoMode::Position,
                                       bus.drive(a).servo().state().measured_position, 0, 0};
    }
  }
  // Brought up and enabled, holding the power-up positions.
  void start() {
    const can::MasterResult r = master.bring_up(200ms);
    ASSERT_TRUE(r.ok()) << r.message;
    hold_where_they_are();
    master.enable(true, static_cast<u32>(bus.now_us()));
    for (int i = 0; i < 20; ++i) {
      const controller::BusReport rep = cycle();
      ASSERT_EQ(rep.status, Status::Ok) << master.last_fault_message();
    }
    for (u8 a = 0; a < 6; ++a) ASSERT_TRUE(fb[a].enabled) << int(a);
  }
};

TEST(MasterOnSimulatedBus, BringsUpEnablesAndMovesASlider) {
  Rig rig;
  rig.start();
  // Slider 1 forward 50 mm at 0.1 m/s (0.5 s), the others holding.
  const double x0 = rig.cmd[0].position;
  for (int i = 1; i <= 100; ++i) {
    rig.cmd[0].position = x0 + 0.0005 * i;
    rig.cmd[0].velocity = 0.1;
    ASSERT_EQ(rig.cycle().status, Status::Ok) << rig.master.last_fault_message();
  }
  rig.cmd[0].velocity = 0;
  for (int i = 0; i < 60; ++i) ASSERT_EQ(rig.cycle().status, Status::Ok);
  EXPECT_NEAR(rig.fb[0].position, x0 + 0.050, 2e-6);
  EXPECT_NEAR(rig.bus.drive(0).servo().state().load_position, x0 + 0.050, 5e-5);
  EXPECT_EQ(rig.bus.stats().tx_dropped, 0u);
}

TEST(MasterOnSimulatedBus, DriveFaultEndsWithEveryAxisAtRest) {
  Rig rig;
  rig.start();
  rig.bus.raise_drive_fault(4, canopen::emcy::k_drive_overtemp);  // theta3
  controller::BusReport r{Status::Ok, 6, 0};
  for (int i = 0; i < 10 && r.status == Status::Ok; ++i) r = rig.cycle();
  EXPECT_EQ(r.status, Status::ServoFault);
  EXPECT_EQ(r.axis, 4);
  EXPECT_EQ(r.error_code, canopen::emcy::k_drive_overtemp);
  std::printf("master: %s\n", rig.master.last_fault_message());
  rig.master.quick_stop(static_cast<u32>(rig.bus.now_us()));
  for (int i = 0; i < 100; ++i) rig.cycle();
  for (u8 a = 0; a < 6; ++a) {
    EXPECT_EQ(rig.bus.drive(a).servo().state().load_velocity, 0.0) << int(a);
  }
  EXPECT_TRUE(rig.bus.drive(4).servo().state().brake_engaged);
}

}  // namespace
}  // namespace tendril::sim::lingxtend
