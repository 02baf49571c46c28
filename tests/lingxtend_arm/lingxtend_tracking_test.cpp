// The paper's A -> B tracking test (section IV.C) on the virtual arm (sim/lingxtend_arm): the
// controller, the servo-bus master and the six simulated drives with their loops, compliance
// and friction. The RMS distance of the true tool tip (FK of the drives' load positions) from
// the planned line while the motion runs, with the paper's ten linear points and with our
// continuous S-curve, with the latency compensation (lingxtend_controller_cycle.hpp,
// "Latency") and without it, at 1 kHz on the in-process bus (5 ms sync) and at the paper's
// 60 Hz with a 60 Hz sync.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "tendril/arms/lingxtend.hpp"
#include "tendril/host/experiments/lingxtend.hpp"
#include "tendril/sim/virtual_lingxtend.hpp"

namespace tendril::sim::test {
namespace {

using protocol::State;

// The paper's A and B (m), and a B off the rail's direction, across and down.
constexpr double k_a[3] = {0.3, 0.2, 0.4};
constexpr double k_b[3] = {0.58, 0.2, 0.4};
constexpr double k_b_diagonal[3] = {0.5, 0.32, 0.33};

// Distance (mm) of the tip p (m) from the segment a-b: the experiments' own measure.
double from_line_mm(const Vec3<double>& p, const double (&a)[3], const double (&b)[3]) {
  using host::experiments::Vec3d;
  return 1000 * host::experiments::lx::distance_to_segment(Vec3d{p[0], p[1], p[2]},
                                                           Vec3d{a[0], a[1], a[2]},
                                                           Vec3d{b[0], b[1], b[2]});
}

// The last line of the output after `line`, running up to 0.2 s for it.
std::string reply(VirtualLingxtend& arm, const std::string& line) {
  arm.take_output();
  arm.send_line(line);
  for (int i = 0; i < 200; ++i) {
    std::istringstream in(arm.pending_output());
    std::string last;
    for (std::string l; std::getline(in, l);) {
      while (!l.empty() && (l.back() == '\r' || l.back() == '\n')) l.pop_back();
      if (!l.empty()) last = l;
    }
    if (last == "ok" || last.rfind("error", 0) == 0) return last;
    arm.run_for(0.001);
  }
  return "";
}

bool run_until_idle(VirtualLingxtend& arm, double max_s) {
  for (double t = 0; t < max_s; t += 0.001) {
    arm.run_for(0.001);
    if (arm.controller().state() != State::Moving) return true;
  }
  return false;
}

struct Config {
  double loop_hz;
  std::uint32_t sync_us;
  const char* delay_ms;
  const char* lag_ms;
};

double track(const char* mode, const Config& s, const double (&b)[3] = k_b) {
  VirtualLingxtendOptions o;
  o.loop_hz = s.loop_hz;
  o.sync_period_us = s.sync_us;
  o.calibrated = true;
  VirtualLingxtend arm(o);
  EXPECT_EQ(reply(arm, std::string("set servo_delay_ms ") + s.delay_ms), "ok");
  EXPECT_EQ(reply(arm, std::string("set slider_lag_ms ") + s.lag_ms), "ok");
  EXPECT_EQ(reply(arm, "move 300 200 400"), "ok");
  EXPECT_TRUE(run_until_idle(arm, 20));
  arm.run_for(1.0);
  double sum = 0, ax[6] = {}, at_rest = 0;
  long n = 0;
  bool moving = false;
  arm.on_cycle([&](const LxCycleView& v) {
    if (v.bus == nullptr) return;
    tendril::lingxtend::Inputs<double> q{};
    for (u8 i = 0; i < 6; ++i) q[i] = v.bus->drive(i).servo().state().load_position;
    const double d = from_line_mm(tendril::lingxtend::forward(v.controller.model(), q).p_m, k_a, b);
    if (!moving) {
      at_rest = d;
      return;
    }
    sum += d * d;
    for (int i = 0; i < 6; ++i) {
      auto qs = v.controller.setpoint();
      qs[i] = q[i];
      const double di =
          from_line_mm(tendril::lingxtend::forward(v.controller.model(), qs).p_m, k_a, b);
      ax[i] += di * di;
    }
    ++n;
  });
  arm.run_for(0.02);
  std::printf("  %s: the tip at rest at A %.4f mm from the line;", mode, at_rest);
  char to[64];
  std::snprintf(to, sizeof(to), "move %.1f %.1f %.1f ", b[0] * 1000, b[1] * 1000, b[2] * 1000);
  EXPECT_EQ(reply(arm, std::string(to) + mode), "ok");
  moving = true;
  EXPECT_TRUE(run_until_idle(arm, 30));
  moving = false;
  std::printf(" each axis's error alone, RMS (mm)");
  for (int i = 0; i < 6; ++i) std::printf(" %.4f", std::sqrt(ax[i] / n));
  arm.run_for(1.0);
  std::printf("; at rest at B %.4f mm\n", at_rest);  // at_rest: the last cycle's
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0;
}

// Both methods, compensated and not, at the two rates. The compensation removes the axes'
// lag from both; what is left (some 0.05 mm) is the same for both and is there at rest too:
// theta3's harmonic gear deflected by the tool's weight (the drive closes its loop on the
// motor's encoder), which no interpolation changes. So the continuous line is not 3 times
// better than the ten points here; this test holds what is true: both within the paper's
// 0.38 mm, the compensated line within 0.1 mm and at least 3 times better than uncompensated.
TEST(LxArmTracking, LatencyCompensationRemovesTheAxesLagFromBothMethods) {
  struct Case {
    Config on, off;
  };
  for (const Case& c : {Case{Config{1000, 5000, "10", "2"}, Config{1000, 5000, "0", "0"}},
                        Case{Config{60, 16667, "33.3", "2"}, Config{60, 16667, "0", "0"}}}) {
    const double lin = track("linear10", c.on), sc = track("scurve", c.on);
    const double lin_off = track("linear10", c.off), sc_off = track("scurve", c.off);
    std::printf(
        "virtual arm, A->B at %g Hz (sync %u us), RMS from the line: compensated linear10 %.4f "
        "mm, scurve %.4f mm; uncompensated %.4f, %.4f mm\n",
        c.on.loop_hz, c.on.sync_us, lin, sc, lin_off, sc_off);
    EXPECT_LT(lin, 0.38);
    EXPECT_LT(sc, 0.1);
    EXPECT_LT(3 * sc, sc_off);
    EXPECT_LT(lin, lin_off);
  }
}

// Off the rail's direction, A to (500, 320, 330) mm: ten points bow off the line between their
// points (joint-space segments), the continuous line does not, but here the sliders' own
// error no longer moves the tip along the line: the continuous line is closer than the ten
// points, not 3 times (1.9 times at 1 kHz, 1.25 at 60 Hz; the sliders' error, 0.25 and 0.44 mm
// RMS at 1 kHz, does not change with slider_lag_ms from 2 to 15 ms: it is not their lag).
TEST(LxArmTracking, OffTheRailDirectionTheContinuousLineIsCloserThanTenPoints) {
  for (const Config& c : {Config{1000, 5000, "10", "2"}, Config{60, 16667, "33.3", "2"}}) {
    const double lin = track("linear10", c, k_b_diagonal), sc = track("scurve", c, k_b_diagonal);
    std::printf(
        "virtual arm, A->(500, 320, 330) at %g Hz (sync %u us), compensated: linear10 %.4f mm, "
        "scurve %.4f mm\n",
        c.loop_hz, c.sync_us, lin, sc);
    EXPECT_LT(sc, lin);
    EXPECT_LT(lin, 1.0);
  }
}

}  // namespace
}  // namespace tendril::sim::test
