// The virtual LingXtend arm end to end in simulated time: the line protocol in, the controller,
// the servo-bus master and the six simulated drives with their physics; and the same over the
// emulated SLCAN adapter on a pty (the hardware path).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tendril/arms/lingxtend.hpp"
#include "tendril/canopen/cia402.hpp"
#include "lingxtend_arm_testing.hpp"
#include "tendril/sim/virtual_lingxtend.hpp"

namespace tendril::sim::test {
namespace {

using protocol::State;

// Sends a line and runs until its final reply (ok / error ...); returns every line since.
std::vector<std::string> send(VirtualLingxtend& arm, const std::string& line) {
  arm.take_output();
  arm.send_line(line);
  std::vector<std::string> got;
  for (int i = 0; i < 200; ++i) {
    const std::vector<std::string> l = lines_of(arm.pending_output());
    if (!l.empty() && (l.back() == "ok" || l.back().rfind("error", 0) == 0)) return l;
    arm.run_for(0.001);
  }
  return lines_of(arm.take_output());
}

std::string reply(VirtualLingxtend& arm, const std::string& line) {
  const std::vector<std::string> l = send(arm, line);
  return l.empty() ? "" : l.back();
}

bool run_until_idle(VirtualLingxtend& arm, double max_s) {
  for (double t = 0; t < max_s; t += 0.01) {
    arm.run_for(0.01);
    if (arm.controller().state() != State::Moving) return true;
  }
  return false;
}

// The drives' true inputs (m, rad), from the simulated axes.
::tendril::lingxtend::Inputs<double> true_inputs(VirtualLingxtend& arm) {
  tendril::lingxtend::Inputs<double> q{};
  arm.with_bus([&](lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 6; ++i) q[i] = bus.drive(i).servo().state().load_position;
  });
  return q;
}

bool any_contains(const std::vector<std::string>& v, const std::string& part) {
  for (const std::string& l : v)
    if (l.find(part) != std::string::npos) return true;
  return false;
}

TEST(VirtualLingxtend, PowersUpWithEveryDriveEnabledAndUncalibrated) {
  VirtualLingxtend arm;
  arm.run_for(0.1);
  EXPECT_EQ(arm.controller().state(), State::Uncalibrated);
  arm.with_bus([](lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 6; ++i) {
      EXPECT_EQ(bus.drive(i).state(), canopen::cia402::State::OperationEnabled) << int(i);
    }
  });
  EXPECT_TRUE(any_contains(lines_of(arm.take_output()), "event boot lingxtend"));
  // The master syncs at its 5 ms period however fast the 1 kHz loop runs.
  EXPECT_EQ(arm.controller().loop_period_us(), 1000u);
  EXPECT_GT(arm.master().stats().syncs, 15u);
}

TEST(VirtualLingxtend, CalibratesAndMovesTheDrivesToAJointTarget) {
  VirtualLingxtend arm;
  arm.run_for(0.05);
  ASSERT_EQ(reply(arm, "calibrate"), "ok");
  EXPECT_EQ(arm.controller().state(), State::Idle);
  // Slider 1 from 200 to 300 mm, theta1 0 -> 20 deg.
  ASSERT_EQ(reply(arm, "joints 300 700 20 90 0 0"), "ok");
  ASSERT_TRUE(run_until_idle(arm, 20.0));
  // The sliders' PID settles within about a second after the S-curve ends.
  arm.run_for(2.0);
  const tendril::lingxtend::Inputs<double> q = true_inputs(arm);
  EXPECT_NEAR(q[0], 0.300, 0.0005);
  EXPECT_NEAR(q[1], 0.700, 0.0005);
  EXPECT_NEAR(q[2], 20.0 * M_PI / 180.0, 0.002);
  EXPECT_NEAR(q[3], M_PI / 2, 0.002);
  EXPECT_TRUE(any_contains(lines_of(arm.take_output()), "event motion_complete"));
}

TEST(VirtualLingxtend, MovesTheToolTipToAPoint) {
  VirtualLingxtendOptions o;
  o.calibrated = true;
  VirtualLingxtend arm(o);
  const Vec3<double> p0 =
      tendril::lingxtend::forward(arm.controller().model(), true_inputs(arm)).p_m;
  char line[96];
  std::snprintf(line, sizeof line, "move %.1f %.1f %.1f", p0[0] * 1e3 + 60, p0[1] * 1e3,
                p0[2] * 1e3 - 40);
  ASSERT_EQ(reply(arm, line), "ok");
  ASSERT_TRUE(run_until_idle(arm, 20.0));
  arm.run_for(2.0);
  const Vec3<double> p =
      tendril::lingxtend::forward(arm.controller().model(), true_inputs(arm)).p_m;
  EXPECT_NEAR(p[0], p0[0] + 0.060, 0.001);
  EXPECT_NEAR(p[1], p0[1], 0.001);
  EXPECT_NEAR(p[2], p0[2] - 0.040, 0.001);
  // The status line reports the measured tip in mm.
  const std::vector<std::string> st = send(arm, "status");
  ASSERT_GE(st.size(), 2u);
  char want[64];
  std::snprintf(want, sizeof want, " p=%.1f", p[0] * 1e3);
  EXPECT_NE(st[st.size() - 2].find(std::string(want).substr(0, 6)), std::string::npos)
      << st[st.size() - 2];
}

TEST(VirtualLingxtend, ASilencedServoStopsTheArmWithAnAlarmNamingIt) {
  VirtualLingxtendOptions o;
  o.calibrated = true;
  VirtualLingxtend arm(o);
  ASSERT_EQ(reply(arm, "joints 400 700 0 90 0 0"), "ok");
  arm.run_for(0.2);
  arm.with_bus([](lingxtend::SimulatedBus& bus) { bus.silence_node(4, true); });  // theta2
  arm.run_for(0.3);
  EXPECT_EQ(arm.controller().state(), State::Alarm);
  EXPECT_EQ(arm.controller().fault().status, Status::ServoTimeout);
  const std::vector<std::string> out = lines_of(arm.take_output());
  EXPECT_TRUE(any_contains(out, "event alarm")) << (out.empty() ? "" : out.back());
  EXPECT_TRUE(any_contains(out, "theta2")) << (out.empty() ? "" : out.back());
  // Stopped: the other drives quick-stopped and still.
  arm.run_for(1.0);
  const tendril::lingxtend::Inputs<double> a = true_inputs(arm);
  arm.run_for(0.5);
  const tendril::lingxtend::Inputs<double> b = true_inputs(arm);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-4) << "axis " << i;
  arm.with_bus([](lingxtend::SimulatedBus& bus) {
    EXPECT_NE(bus.drive(0).state(), canopen::cia402::State::OperationEnabled);
  });
}

TEST(VirtualLingxtend, AMalformedLineIsAnErrorAndMovesNothing) {
  VirtualLingxtendOptions o;
  o.calibrated = true;
  VirtualLingxtend arm(o);
  arm.run_for(0.1);
  const tendril::lingxtend::Inputs<double> a = true_inputs(arm);
  EXPECT_EQ(reply(arm, "joints 300 700 banana 90 0 0").rfind("error", 0), 0u);
  EXPECT_EQ(reply(arm, "fly 1 2 3").rfind("error", 0), 0u);
  arm.run_for(0.5);
  const tendril::lingxtend::Inputs<double> b = true_inputs(arm);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 2e-5) << "axis " << i;
  EXPECT_EQ(arm.controller().state(), State::Idle);
}

TEST(VirtualLingxtend, RunsTheSameOverTheSlcanAdapterOnAPty) {
  VirtualLingxtendOptions o;
  o.bus_path = LxBusPath::SlcanPty;
  VirtualLingxtend arm(o);
  EXPECT_NE(arm.slcan_path(), "");
  EXPECT_NE(arm.can_bus().name().find("slcan"), std::string::npos) << arm.can_bus().name();
  // Wall time on this path: pace the controller to it.
  const auto start = std::chrono::steady_clock::now();
  auto pace = [&](double s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(s);
    while (std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      arm.advance_to(static_cast<u64>(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count()));
    }
  };
  auto paced_reply = [&](const std::string& line) {
    arm.take_output();
    arm.send_line(line);
    for (int i = 0; i < 2000; ++i) {
      const std::vector<std::string> l = lines_of(arm.pending_output());
      if (!l.empty() && (l.back() == "ok" || l.back().rfind("error", 0) == 0)) return l.back();
      pace(0.005);
    }
    return std::string("no reply to ") + line;
  };
  // Every drive enabled through the pty, then the same session as on the in-process bus.
  for (int i = 0; i < 200 && !arm.all_enabled(); ++i) pace(0.01);
  ASSERT_TRUE(arm.all_enabled());
  pace(0.1);
  ASSERT_EQ(paced_reply("calibrate"), "ok");
  ASSERT_EQ(paced_reply("joints 250 700 0 90 0 0"), "ok");
  for (int i = 0; i < 100 && arm.controller().state() != State::Idle; ++i) pace(0.1);
  pace(2.0);
  EXPECT_EQ(arm.controller().state(), State::Idle) << arm.pending_output();
  EXPECT_NEAR(true_inputs(arm)[0], 0.250, 0.001);
}

}  // namespace
}  // namespace tendril::sim::test
