// The continuous line's deviation and the latency compensation (lingxtend_controller_cycle.hpp,
// "Latency") on the fake drives (lingxtend_fake_servos.hpp, setpoints applied 10 ms after the
// write, as on the in-process CAN bus; slider_lag_ms set to the fake's 10 ms velocity loop): the
// paper's A -> B test (section IV.C) with its ten linear points and with our continuous S-curve, at
// 60 Hz and 1 kHz, the RMS distance of the plant's tool tip (FK) from the planned line over the
// motion; the same with the compensation off, and with drives slower than the controller assumes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "lingxtend_rig.hpp"

namespace tendril::controller::test {
namespace {

// The paper's A and B (m), and a B off the rail's direction, across and down.
constexpr double k_a[3] = {0.3, 0.2, 0.4};
constexpr double k_b[3] = {0.58, 0.2, 0.4};
constexpr double k_b_diagonal[3] = {0.5, 0.32, 0.33};

// Distance (mm) of the tip p (m) from the segment a-b.
double from_line_mm(const Vec3<double>& p, const double (&a)[3], const double (&b)[3]) {
  double ab[3], ap[3], l2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) {
    ab[i] = b[i] - a[i];
    ap[i] = p[i] - a[i];
    l2 += ab[i] * ab[i];
    t += ap[i] * ab[i];
  }
  t = std::fmin(1.0, std::fmax(0.0, t / l2));
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(ap[i] - t * ab[i], 2);
  return 1000 * std::sqrt(d2);
}

struct Tracked {
  double rms_mm;     // the plant's tip from the line
  double slider_mm;  // the sliders' largest |setpoint - plant|
};

struct Plant {
  double delay_ms = 10, slider_tau_ms = 10;
  bool compensate = true;
};

Tracked track(const char* mode, const char* hz, const Plant& p, const double (&b)[3] = k_b) {
  LxRig<double> r;
  r.hal.delay_us = static_cast<u32>(p.delay_ms * 1000 + 0.5);
  r.hal.tau_velocity_s = p.slider_tau_ms / 1000;
  EXPECT_EQ(r.reply(std::string("set loop_hz ") + hz), "ok");
  if (p.compensate) {
    EXPECT_EQ(r.reply("set slider_lag_ms 10"), "ok");
  } else {
    EXPECT_EQ(r.reply("set servo_delay_ms 0"), "ok");
    EXPECT_EQ(r.reply("set slider_lag_ms 0"), "ok");
  }
  EXPECT_EQ(r.reply("calibrate"), "ok");
  EXPECT_EQ(r.reply("move 300 200 400"), "ok");
  EXPECT_TRUE(r.run_until_idle(20, 1.5));
  char to[64];
  std::snprintf(to, sizeof(to), "move %.1f %.1f %.1f ", b[0] * 1000, b[1] * 1000, b[2] * 1000);
  EXPECT_EQ(r.reply(std::string(to) + mode), "ok");
  double sum = 0, slider = 0;
  long n = 0;
  EXPECT_TRUE(r.run_until_idle(30, 0, [&] {
    const double d = from_line_mm(lingxtend::forward(r.c.model(), r.plant()).p_m, k_a, b);
    sum += d * d;
    ++n;
    for (int i = 0; i < 2; ++i)
      slider = std::fmax(slider, 1000 * std::fabs(r.c.setpoint()[i] - r.plant()[i]));
  }));
  return Tracked{std::sqrt(sum / static_cast<double>(n)), slider};
}

TEST(LxTracking, TheContinuousLineStaysOnTheLineThreeTimesBetterThanTenPoints) {
  for (const char* hz : {"60", "1000"}) {
    const Tracked lin = track("linear10", hz, Plant{});
    const Tracked sc = track("scurve", hz, Plant{});
    Plant off;
    off.compensate = false;
    const Tracked lin_off = track("linear10", hz, off);
    const Tracked sc_off = track("scurve", hz, off);
    Plant slow;  // the drives slower than the parameters say: 12 ms bus, 12 ms slider loop
    slow.delay_ms = 12;
    slow.slider_tau_ms = 12;
    const Tracked lin_slow = track("linear10", hz, slow);
    const Tracked sc_slow = track("scurve", hz, slow);
    std::printf(
        "A->B at %s Hz, RMS from the line: compensated linear10 %.4f mm, scurve %.4f mm "
        "(sliders' error %.3f mm); uncompensated %.4f, %.4f mm (%.3f mm); drives slower than "
        "set %.4f, %.4f mm\n",
        hz, lin.rms_mm, sc.rms_mm, sc.slider_mm, lin_off.rms_mm, sc_off.rms_mm, sc_off.slider_mm,
        lin_slow.rms_mm, sc_slow.rms_mm);
    ::testing::Test::RecordProperty(std::string("linear10_rms_mm_") + hz,
                                    std::to_string(lin.rms_mm));
    ::testing::Test::RecordProperty(std::string("scurve_rms_mm_") + hz, std::to_string(sc.rms_mm));
    // The paper's method within its 0.38 mm; ours at least 3 times better (asserted 10).
    EXPECT_LT(lin.rms_mm, 0.38) << hz;
    EXPECT_LT(10 * sc.rms_mm, lin.rms_mm) << hz;
    // The compensation is what does it: without, the continuous line is no better.
    EXPECT_GT(sc_off.rms_mm, 10 * sc.rms_mm) << hz;
    EXPECT_GT(sc_off.slider_mm, 3 * sc.slider_mm) << hz;
    // Drives slower than the parameters say: still a third of the uncompensated deviation.
    EXPECT_LT(3 * sc_slow.rms_mm, sc_off.rms_mm) << hz;
  }
}

// The paper's line runs along the rail, so an error the two sliders share moves the tip along
// it, not off it. A line across and down the workspace, from A to (500, 320, 330) mm, sees
// every axis: ten points bow off it between their points (joint-space segments), the
// continuous line does not, and only with the compensation does that show.
TEST(LxTracking, OffTheRailDirectionTheContinuousLineIsFiveTimesBetter) {
  for (const char* hz : {"60", "1000"}) {
    Plant off;
    off.compensate = false;
    const Tracked lin = track("linear10", hz, Plant{}, k_b_diagonal);
    const Tracked sc = track("scurve", hz, Plant{}, k_b_diagonal);
    const Tracked lin_off = track("linear10", hz, off, k_b_diagonal);
    const Tracked sc_off = track("scurve", hz, off, k_b_diagonal);
    std::printf(
        "A->(500, 320, 330) at %s Hz, RMS from the line: compensated linear10 %.4f mm, scurve "
        "%.4f mm; uncompensated %.4f, %.4f mm\n",
        hz, lin.rms_mm, sc.rms_mm, lin_off.rms_mm, sc_off.rms_mm);
    EXPECT_LT(5 * sc.rms_mm, lin.rms_mm) << hz;
    EXPECT_LT(5 * sc.rms_mm, sc_off.rms_mm) << hz;
  }
}

}  // namespace
}  // namespace tendril::controller::test
