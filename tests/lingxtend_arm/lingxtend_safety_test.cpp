// The virtual LingXtend's fault paths through its protocol, with the truth from the simulated
// drives: measurements flow in every state, a frame storm stops the sliders through the drives'
// own watch of the master, `clear` resets what it can and refuses while the cause persists, a
// drive that returns stays off until asked, and a silent host stops a moving arm.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tendril/canopen/cia402.hpp"
#include "tendril/sim/virtual_lingxtend.hpp"

namespace tendril::sim::test {
namespace {

using protocol::State;
namespace cia = canopen::cia402;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && (l.back() == '\r' || l.back() == '\n')) l.pop_back();
    if (!l.empty()) v.push_back(l);
  }
  return v;
}

bool is_final(const std::string& l) { return l == "ok" || l.rfind("error", 0) == 0; }

// Sends a line and runs (as the host) until its final reply, at most 3 s; that reply.
std::string reply(VirtualLingxtend& arm, const std::string& line) {
  arm.take_output();
  arm.send_line(line);
  for (int i = 0; i < 3000; ++i) {
    for (const std::string& l : lines_of(arm.pending_output()))
      if (is_final(l)) return l;
    arm.run_for(0.001);
  }
  return "";
}

// The status line's measured inputs (mm, deg), through the protocol.
std::vector<double> status_q(VirtualLingxtend& arm) {
  arm.take_output();
  arm.send_line("status");
  arm.run_for(0.001);
  for (const std::string& l : lines_of(arm.take_output())) {
    const std::size_t at = l.find(" q=");
    if (l.rfind("status", 0) != 0 || at == std::string::npos) continue;
    std::vector<double> q;
    std::istringstream in(l.substr(at + 3));
    for (double x; q.size() < 6 && in >> x;) {
      q.push_back(x);
      in.ignore(1);
    }
    return q;
  }
  return {};
}

// The drives' true inputs in protocol units (mm, deg).
std::vector<double> true_q(VirtualLingxtend& arm) {
  std::vector<double> q(6);
  arm.with_bus([&](lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 6; ++i) {
      const double x = bus.drive(i).servo().state().load_position;
      q[i] = i < 2 ? x * 1e3 : x * 180.0 / M_PI;
    }
  });
  return q;
}

cia::State drive_state(VirtualLingxtend& arm, u8 axis) {
  cia::State s{};
  arm.with_bus([&](lingxtend::SimulatedBus& bus) { s = bus.drive(axis).state(); });
  return s;
}

VirtualLingxtendOptions calibrated() {
  VirtualLingxtendOptions o;
  o.calibrated = true;
  return o;
}

// A fault latched while the arm moves: the status keeps showing where the drives are while
// they come to rest (the faulty one on its fault reaction, the others quick-stopped).
TEST(LingxtendSafety, StatusFollowsTheDrivesWhileAFaultIsLatched) {
  VirtualLingxtend arm(calibrated());
  ASSERT_EQ(reply(arm, "set speed_pct 100"), "ok");
  ASSERT_EQ(reply(arm, "joints 700 1000 60 60 30 60"), "ok");
  arm.run_for(0.25);
  ASSERT_EQ(arm.controller().state(), State::Moving);
  const std::vector<double> at_fault = true_q(arm);
  arm.with_bus([](lingxtend::SimulatedBus& bus) { bus.raise_drive_fault(3, 0x4310); });
  arm.run_for(1.0);
  ASSERT_EQ(arm.controller().state(), State::Alarm);
  const std::vector<double> s = status_q(arm), t = true_q(arm);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_GT(std::fabs(t[0] - at_fault[0]), 1.0) << "slider 1 came to rest some way on";
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s[i], t[i], 0.1) << "axis " << i + 1;  // belt play
}

// A foreign node floods the bus for 3 s from the highest priority: nothing of the master's
// gets through, quick stops included. The drives here have no SYNC watch of their own (many
// have none unless configured): what stops the sliders is the watch of the master's heartbeat
// that bring-up configured (0x1016, 100 ms; 0x6007 fault). The truth from the simulated
// drives: at rest within the watch time and the quick-stop ramp; afterwards the status shows
// where they stopped. Without the watch they would run the whole 3 s at their last velocity.
TEST(LingxtendSafety, AFrameStormStopsTheSlidersThroughTheDrivesOwnWatch) {
  VirtualLingxtendOptions o = calibrated();
  o.drive_sync_timeout_us = 60'000'000;
  VirtualLingxtend arm(o);
  ASSERT_EQ(reply(arm, "set speed_pct 20"), "ok");
  ASSERT_EQ(reply(arm, "joints 700 1000 60 60 30 60"), "ok");
  arm.run_for(0.4);
  ASSERT_EQ(arm.controller().state(), State::Moving);
  const std::vector<double> at_storm = true_q(arm);
  double v0[2] = {0, 0};
  arm.with_bus([&](lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 2; ++i) v0[i] = std::fabs(bus.drive(i).servo().state().load_velocity);
    bus.start_storm(0x010, 3'000'000);
  });
  arm.run_for(1.0);
  const std::vector<double> mid = true_q(arm);
  arm.run_for(2.5);
  const std::vector<double> after = true_q(arm);
  EXPECT_EQ(arm.controller().state(), State::Alarm);
  u32 losses = 0;
  arm.with_bus([&](lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 6; ++i) losses += bus.drive(i).comm_losses();
  });
  EXPECT_EQ(losses, 6u) << "every drive lost the master once";
  for (int i = 0; i < 2; ++i) {
    ASSERT_GT(v0[i], 0.05) << "slider " << i + 1 << " moving when the storm began";
    // The watch's 100 ms plus a heartbeat period at v0, then the 10 m/s^2 quick-stop ramp.
    const double bound_mm = 1e3 * (v0[i] * 0.12 + v0[i] * v0[i] / (2 * 10.0)) + 1.0;
    const double travel_mm = std::fabs(after[i] - at_storm[i]);
    EXPECT_LT(travel_mm, bound_mm) << "slider " << i + 1;
    EXPECT_NEAR(after[i], mid[i], 0.01) << "slider " << i + 1 << " at rest within a second";
    RecordProperty("slider" + std::to_string(i + 1) + "_travel_mm", std::to_string(travel_mm));
  }
  const std::vector<double> s = status_q(arm);
  ASSERT_EQ(s.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s[i], after[i], 0.1) << "axis " << i + 1;  // belt play
}

// A silent drive refuses `clear` naming it; when it answers again it stays disabled until a
// `clear` asks for it.
TEST(LingxtendSafety, ASilentDriveRefusesClearAndStaysOffWhenItReturns) {
  VirtualLingxtend arm(calibrated());
  arm.with_bus([](lingxtend::SimulatedBus& bus) { bus.silence_node(1, true); });
  arm.run_for(0.2);
  ASSERT_EQ(arm.controller().state(), State::Alarm);
  const std::string r = reply(arm, "clear");
  EXPECT_EQ(r.rfind("error 600 servo_timeout: clear refused: slider 1", 0), 0u) << r;
  arm.with_bus([](lingxtend::SimulatedBus& bus) { bus.silence_node(1, false); });
  arm.run_for(0.5);
  EXPECT_EQ(arm.controller().state(), State::Alarm);
  EXPECT_NE(drive_state(arm, 0), cia::State::OperationEnabled);
  EXPECT_EQ(reply(arm, "clear"), "ok");
  EXPECT_EQ(arm.controller().state(), State::Idle);
  EXPECT_TRUE(arm.all_enabled());
}

// A drive's fault is reset by `clear`, which answers once every drive is enabled again: the
// next motion is accepted at once. The same after an emergency stop.
TEST(LingxtendSafety, ClearResetsADriveFaultAndLeavesTheArmReady) {
  VirtualLingxtend arm(calibrated());
  arm.with_bus([](lingxtend::SimulatedBus& bus) { bus.raise_drive_fault(2, 0x4310); });
  arm.run_for(0.2);
  ASSERT_EQ(arm.controller().state(), State::Alarm);
  EXPECT_EQ(drive_state(arm, 2), cia::State::Fault);
  EXPECT_EQ(reply(arm, "clear"), "ok");
  EXPECT_EQ(arm.controller().state(), State::Idle);
  EXPECT_TRUE(arm.all_enabled());
  EXPECT_EQ(reply(arm, "joints 300 800 10 80 5 5"), "ok");
  arm.run_for(0.3);
  EXPECT_EQ(reply(arm, "estop"), "ok");
  EXPECT_EQ(reply(arm, "clear"), "ok");
  EXPECT_EQ(arm.controller().state(), State::Idle);
  EXPECT_EQ(reply(arm, "joints 250 750 0 90 0 0"), "ok");
  for (int i = 0; i < 500 && arm.controller().state() == State::Moving; ++i) arm.run_for(0.01);
  EXPECT_EQ(arm.controller().state(), State::Idle)
      << arm.pending_output() << arm.master().last_fault_message();
  EXPECT_EQ(arm.controller().fault().status, Status::Ok);
}

// The host falls silent while the arm moves (advance_to: time passes, nothing is sent): a
// controlled stop along the path after link_timeout_ms, then alarm 515; the target is not
// reached.
TEST(LingxtendSafety, ASilentHostStopsAMovingArm) {
  VirtualLingxtend arm(calibrated());
  ASSERT_EQ(reply(arm, "set speed_pct 10"), "ok");
  ASSERT_EQ(reply(arm, "joints 500 1000 0 90 0 0"), "ok");
  const u64 t0 = arm.now_us();
  for (u64 t = t0; t < t0 + 3'000'000 && arm.controller().state() != State::Alarm; t += 1000) {
    arm.advance_to(t);
  }
  EXPECT_EQ(arm.controller().state(), State::Alarm);
  EXPECT_EQ(arm.controller().fault().status, Status::LinkTimeout);
  EXPECT_GE(arm.now_us() - t0, 1'000'000u);
  arm.run_for(0.5);
  EXPECT_LT(true_q(arm)[1], 990.0) << "stopped short of the target";
  bool announced = false;
  for (const std::string& l : lines_of(arm.take_output()))
    announced = announced || l.rfind("event alarm 515 link_timeout", 0) == 0;
  EXPECT_TRUE(announced);
}

}  // namespace
}  // namespace tendril::sim::test
