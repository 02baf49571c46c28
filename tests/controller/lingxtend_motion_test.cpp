// The LingXtend controller's motions on six fake first-order servos, checked on the plant with
// the forward kinematics: `move` reaching its target in both modes, the paper's A -> B line
// tracked by linear10 (its ten points) and by our continuous S-curve (both deviations
// reported), `rotate` keeping the tool tip where it is, `duck` passing under a bar without
// touching it, and `hold` keeping the tool's world pose while `base` updates arrive.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "lingxtend_rig.hpp"
#include "tendril/arms/lingxtend_duck.hpp"

namespace tendril::controller::test {
namespace {

using protocol::State;

template <typename T>
class LxMotion : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LxMotion, Scalars);

template <typename T>
double dist_mm(const Vec3<T>& a, double x, double y, double z) {
  return 1000 * std::sqrt(std::pow(a[0] - x, 2) + std::pow(a[1] - y, 2) + std::pow(a[2] - z, 2));
}

// Distance (mm) of p from the segment a-b (m).
double from_segment_mm(const double (&p)[3], const double (&a)[3], const double (&b)[3]) {
  double ab[3], ap[3], l2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) {
    ab[i] = b[i] - a[i];
    ap[i] = p[i] - a[i];
    l2 += ab[i] * ab[i];
    t += ap[i] * ab[i];
  }
  t = l2 > 0 ? std::fmin(1.0, std::fmax(0.0, t / l2)) : 0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(ap[i] - t * ab[i], 2);
  return 1000 * std::sqrt(d2);
}

TYPED_TEST(LxMotion, MoveReachesItsTargetInBothModes) {
  using T = TypeParam;
  for (const char* mode : {"scurve", "linear10"}) {
    LxRig<T> r;
    ASSERT_EQ(r.reply("calibrate"), "ok");
    ASSERT_EQ(r.reply(std::string("move 450 250 380 ") + mode), "ok") << mode;
    ASSERT_TRUE(r.run_until_idle(20, 1.5)) << mode;
    EXPECT_TRUE(r.has_line("event motion_complete"));
    EXPECT_LT(dist_mm(r.tip(), 0.45, 0.25, 0.38), 0.5) << mode;
    // The tool kept its pitch and roll.
    EXPECT_NEAR(r.plant()[4], 0, 2e-3);
    EXPECT_NEAR(r.plant()[5], 0, 2e-3);
  }
  // With a pitch and roll asked for.
  LxRig<T> r;
  r.reply("calibrate");
  ASSERT_EQ(r.reply("move 420 180 330 -20 15"), "ok");
  ASSERT_TRUE(r.run_until_idle(20, 1.5));
  EXPECT_LT(dist_mm(r.tip(), 0.42, 0.18, 0.33), 0.5);
  EXPECT_NEAR(r.plant()[4] * 180 / 3.14159265358979, -20, 0.1);
  EXPECT_NEAR(r.plant()[5] * 180 / 3.14159265358979, 15, 0.1);
}

// The paper's tracking test (section IV.C, Fig. 17): A (300, 200, 400) mm to B (580, 200, 400)
// mm. How far the plant's tool tip strays from the straight line A-B while it goes, with the
// paper's ten linear points and with one continuous S-curve, at 60 Hz (the paper's loop) and
// 1000 Hz.
struct Tracking {
  double rms_mm, max_mm, time_s, end_mm;
};

Tracking track_ab(const char* mode, const char* hz) {
  LxRig<double> r;
  EXPECT_EQ(r.reply(std::string("set loop_hz ") + hz), "ok");
  EXPECT_EQ(r.reply("calibrate"), "ok");
  EXPECT_EQ(r.reply("move 300 200 400"), "ok");
  EXPECT_TRUE(r.run_until_idle(20, 1.5));
  const double a[3] = {0.3, 0.2, 0.4}, b[3] = {0.58, 0.2, 0.4};
  EXPECT_EQ(r.reply(std::string("move 580 200 400 ") + mode), "ok");
  double sum = 0, worst = 0;
  long n = 0;
  const u32 t0 = r.now;
  const bool done = r.run_until_idle(30, 0, [&] {
    const Vec3<double> p = r.tip();
    const double pp[3] = {p[0], p[1], p[2]};
    const double d = from_segment_mm(pp, a, b);
    sum += d * d;
    worst = std::fmax(worst, d);
    ++n;
  });
  EXPECT_TRUE(done);
  const double time_s = static_cast<double>(r.now - t0) * 1e-6;
  r.run(1.5);
  return Tracking{std::sqrt(sum / static_cast<double>(n)), worst, time_s,
                  dist_mm(r.tip(), 0.58, 0.2, 0.4)};
}

TEST(LxTracking, Linear10AgainstTheContinuousSCurveFromAToB) {
  for (const char* hz : {"60", "1000"}) {
    const Tracking lin = track_ab("linear10", hz);
    const Tracking sc = track_ab("scurve", hz);
    std::printf(
        "A->B at %s Hz: linear10 rms %.3f mm max %.3f mm in %.2f s; scurve rms %.3f mm "
        "max %.3f mm in %.2f s\n",
        hz, lin.rms_mm, lin.max_mm, lin.time_s, sc.rms_mm, sc.max_mm, sc.time_s);
    ::testing::Test::RecordProperty(std::string("linear10_rms_mm_") + hz,
                                    std::to_string(lin.rms_mm));
    ::testing::Test::RecordProperty(std::string("scurve_rms_mm_") + hz, std::to_string(sc.rms_mm));
    EXPECT_LT(lin.end_mm, 0.5) << hz;
    EXPECT_LT(sc.end_mm, 0.5) << hz;
    // Both stay within 2 mm of the line; the continuous S-curve strays less at its worst and,
    // not stopping at ten points, gets there sooner.
    EXPECT_LT(lin.max_mm, 2.0) << hz;
    EXPECT_LT(sc.max_mm, lin.max_mm) << hz;
    EXPECT_LT(sc.time_s, lin.time_s) << hz;
  }
}

TYPED_TEST(LxMotion, RotateKeepsTheToolTipFixed) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");  // at the reference pose: the tool level, pointing across the rail
  const Vec3<T> p0 = r.tip();
  const T heading0 = r.plant()[2] + r.plant()[3];
  ASSERT_EQ(r.reply("rotate 30"), "ok");
  EXPECT_EQ(r.c.motion_kind(), lx::MotionKind::Rotate);
  double worst = 0;
  ASSERT_TRUE(r.run_until_idle(
      20, 1.5, [&] { worst = std::fmax(worst, dist_mm(r.tip(), p0[0], p0[1], p0[2])); }));
  std::printf("rotate 30 deg: the tip strays at most %.3f mm\n", worst);
  EXPECT_LT(worst, 2.0);
  EXPECT_LT(dist_mm(r.tip(), p0[0], p0[1], p0[2]), 0.5);
  EXPECT_NEAR((r.plant()[2] + r.plant()[3] - heading0) * 180 / 3.14159265358979, 30, 0.2);
  // Too far: the sweep leaves the family, and the refusal names the limit.
  const std::string no = r.reply("rotate 300");
  EXPECT_EQ(no.rfind("error 20", 0), 0u) << no;
}

TYPED_TEST(LxMotion, DuckPassesUnderTheBar) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");
  // A bar 350 mm up over [800, 900] mm of the rail; the goal beyond it, low.
  const double under = 0.35, x0 = 0.8, x1 = 0.9;
  ASSERT_EQ(r.reply("duck 1000 200 300 350 800 900"), "ok");
  double top = 0, lowest_apex = 1;
  ASSERT_TRUE(r.run_until_idle(30, 1.5, [&] {
    const lingxtend::HeightWithin<T> h =
        lingxtend::highest_within(r.c.model(), r.plant(), T(x0), T(x1));
    if (h.any) top = std::fmax(top, h.top_m);
    const lingxtend::Linkage<T> l = lingxtend::linkage(r.c.model(), r.plant()[0], r.plant()[1]);
    lowest_apex = std::fmin(lowest_apex, l.apex_m[2]);
  }));
  std::printf("duck: highest point over the bar's extent %.1f mm, underside %.1f mm\n", top * 1000,
              under * 1000);
  EXPECT_LT(top, under);
  EXPECT_LT(lowest_apex, 0.33 + 1e-3);
  EXPECT_LT(dist_mm(r.tip(), 1.0, 0.2, 0.3), 0.5);
  // A bar lower than the arm can go: refused, naming the arm's lowest top and the ceiling.
  EXPECT_EQ(r.reply("duck 400 200 300 150 600 700").rfind("error 300 infeasible: arm top at", 0),
            0u);
}

// The base travels along the rail (and turns a little) while `base` updates arrive at 50 Hz;
// the tool stays where it was in the world.
TYPED_TEST(LxMotion, HoldKeepsTheWorldPoseWhileTheBaseMoves) {
  using T = TypeParam;
  LxRig<T> r;
  r.reply("calibrate");  // at the reference pose
  ASSERT_EQ(r.reply("base 0 0 0"), "ok");
  ASSERT_EQ(r.reply("hold"), "ok");
  EXPECT_EQ(r.c.state(), State::Holding);
  const Vec3<T> p0 = r.tip();  // world = arm frame with the base at 0
  const double v = 0.1;        // m/s along x
  const double w = 0.05;       // rad/s of yaw
  double worst = 0, steady = 0;
  for (int k = 1; k <= 100; ++k) {  // 2 s
    r.run(0.02);
    const double t = 0.02 * k;
    const double bx = v * t, yaw = w * t;
    // The plant's tip in the world: the base's pose composed with the arm's.
    const Vec3<T> a = r.tip();
    const double wx = bx + std::cos(yaw) * a[0] - std::sin(yaw) * a[1];
    const double wy = std::sin(yaw) * a[0] + std::cos(yaw) * a[1];
    const double d = dist_mm(Vec3<T>{{T(wx), T(wy), a[2]}}, p0[0], p0[1], p0[2]);
    worst = std::fmax(worst, d);
    if (t > 1.0) steady = std::fmax(steady, d);
    char line[80];
    std::snprintf(line, sizeof(line), "base %.3f 0 %.4f", bx * 1000, yaw * 180 / 3.14159265358979);
    ASSERT_EQ(r.reply(line), "ok");
    ASSERT_EQ(r.c.state(), State::Holding) << k;
  }
  std::printf(
      "hold: the tool strays at most %.3f mm in the world while the base sets off at "
      "100 mm/s and 2.9 deg/s, %.3f mm after the first second\n",
      worst, steady);
  // The base starts at full speed: the sliders' loop catches up within a second (the segmented
  // PID's integral), then holds the tool within a fraction of a millimetre. The start's catch-up
  // is the larger for the drives' 10 ms setpoint delay (4.9 mm; 4.1 mm without it).
  EXPECT_LT(worst, 6.0);
  EXPECT_LT(steady, 0.5);
  EXPECT_EQ(r.reply("stop"), "ok");
  EXPECT_EQ(r.c.state(), State::Idle);
  // The base falls silent: the hold ends in an alarm rather than run on.
  ASSERT_EQ(r.reply("hold"), "ok");
  r.run(0.6);
  EXPECT_EQ(r.c.state(), State::Alarm);
  EXPECT_EQ(r.c.fault().status, Status::LinkTimeout);
}

}  // namespace
}  // namespace tendril::controller::test
