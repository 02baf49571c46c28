// Gain scheduling: segment selection with hysteresis and range reporting, and the LingXtend
// rail's segmented PID carrying a slider through its 10 mm and 500 mm boundaries without an
// output bump.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "control_testing.hpp"
#include "tendril/control/gain_schedule.hpp"

namespace tendril::control {
namespace {

template <typename T>
class ControlGainSchedule : public ::testing::Test {};
TYPED_TEST_SUITE(ControlGainSchedule, test::Scalars);

TYPED_TEST(ControlGainSchedule, LingXtendScheduleIsValidAndInMetres) {
  using T = TypeParam;
  constexpr GainSchedule<T, 3> s = lingxtend_rail_schedule<T>();
  EXPECT_EQ(validate(s), Status::Ok);
  EXPECT_EQ(s.edge[0], T(0));
  EXPECT_EQ(s.edge[1], T(0.010));
  EXPECT_EQ(s.edge[2], T(0.500));
  EXPECT_EQ(s.edge[3], T(1.212));
  for (const PidGains<T>& g : s.gains) {
    EXPECT_EQ(g.out_max, s.gains[0].out_max);  // shared limits: no jump from a limit change
    EXPECT_EQ(g.out_min, s.gains[0].out_min);
    EXPECT_EQ(g.rate_limit_per_s, s.gains[0].rate_limit_per_s);
  }
}

TYPED_TEST(ControlGainSchedule, SelectsTheSegmentContainingTheValue) {
  using T = TypeParam;
  GainSchedule<T, 3> s = lingxtend_rail_schedule<T>();
  s.hysteresis = 0;
  struct Case {
    double x;
    usize segment;
    bool out_of_range;
  };
  for (const Case& c :
       {Case{0.0, 0, false}, Case{0.005, 0, false}, Case{0.010, 1, false}, Case{0.3, 1, false},
        Case{0.5, 2, false}, Case{1.212, 2, false}, Case{1.3, 2, true}, Case{-0.01, 0, true}}) {
    for (usize current : {usize(0), usize(1), usize(2), usize(3)}) {
      const SegmentSelection sel = select_segment(s, static_cast<T>(c.x), current);
      EXPECT_EQ(sel.segment, c.segment) << c.x << " from " << current;
      EXPECT_EQ(sel.out_of_range, c.out_of_range) << c.x;
      EXPECT_EQ(sel.status, Status::Ok);
    }
  }
  const SegmentSelection nan = select_segment(s, std::numeric_limits<T>::quiet_NaN(), 1);
  EXPECT_EQ(nan.status, Status::InvalidArgument);
  EXPECT_EQ(nan.segment, usize(1));
}

TYPED_TEST(ControlGainSchedule, HysteresisKeepsTheSegmentNearAnEdge) {
  using T = TypeParam;
  const GainSchedule<T, 3> s = lingxtend_rail_schedule<T>();     // h = 1 mm
  EXPECT_EQ(select_segment(s, T(0.0105), 0).segment, usize(0));  // 0.5 mm past: kept
  EXPECT_EQ(select_segment(s, T(0.0115), 0).segment, usize(1));  // 1.5 mm past: switched
  EXPECT_EQ(select_segment(s, T(0.0095), 1).segment, usize(1));
  EXPECT_EQ(select_segment(s, T(0.0085), 1).segment, usize(0));
  EXPECT_EQ(select_segment(s, T(0.4995), 2).segment, usize(2));
  EXPECT_EQ(select_segment(s, T(0.4985), 2).segment, usize(1));
  // A reading dithering by +-0.8 mm on the 10 mm edge: no chatter with 1 mm, one switch per
  // crossing without.
  for (T h : {T(0.001), T(0)}) {
    GainSchedule<T, 3> sh = s;
    sh.hysteresis = h;
    usize seg = select_segment(sh, T(0.0092), 3).segment, switches = 0;
    for (int k = 0; k < 1000; ++k) {
      const T x = T(0.010) + T(0.0008) * T(k % 2 ? 1 : -1);
      const usize next = select_segment(sh, x, seg).segment;
      switches += next != seg;
      seg = next;
    }
    EXPECT_EQ(switches, h > 0 ? usize(0) : usize(999));  // every sample after the first
  }
}

TYPED_TEST(ControlGainSchedule, ValidationRefusesBadSchedules) {
  using T = TypeParam;
  GainSchedule<T, 3> s = lingxtend_rail_schedule<T>();
  s.edge[2] = T(0.005);  // not increasing
  EXPECT_EQ(validate(s), Status::InvalidArgument);
  s = lingxtend_rail_schedule<T>();
  s.hysteresis = T(0.010);  // as wide as the docking segment
  EXPECT_EQ(validate(s), Status::InvalidArgument);
  s = lingxtend_rail_schedule<T>();
  s.gains[1].kp = -1;
  EXPECT_EQ(validate(s), Status::InvalidArgument);
  ScheduledPid<T, 3> pid(s, T(0.1));
  EXPECT_EQ(pid.step(T(0.1), T(0.2), T(0.1), T(0.01)), T(0));
  EXPECT_EQ(pid.last_status(), Status::InvalidArgument);
  s = lingxtend_rail_schedule<T>();
  s.edge[3] = std::numeric_limits<T>::infinity();
  EXPECT_EQ(validate(s), Status::InvalidArgument);
}

TYPED_TEST(ControlGainSchedule, OutOfRangeUsesTheEndSegmentAndSaysSo) {
  using T = TypeParam;
  ScheduledPid<T, 3> pid(lingxtend_rail_schedule<T>(), T(0.6));
  EXPECT_EQ(pid.segment(), usize(2));
  pid.step(T(1.25), T(1.2), T(1.25), T(0.01));  // past the 1212 mm end
  EXPECT_EQ(pid.segment(), usize(2));
  EXPECT_TRUE(pid.last_selection().out_of_range);
  EXPECT_EQ(pid.last_status(), Status::Ok);
  pid.step(T(1.0), T(1.0), T(1.0), T(0.01));
  EXPECT_FALSE(pid.last_selection().out_of_range);
  const T u = pid.pid().output();
  EXPECT_EQ(pid.step(std::numeric_limits<T>::quiet_NaN(), T(1), T(1), T(0.01)), u);
  EXPECT_EQ(pid.last_status(), Status::InvalidArgument);
  EXPECT_EQ(pid.step(T(1), T(1), T(1), T(-1)), u);
  EXPECT_EQ(pid.last_status(), Status::InvalidArgument);
}

// A LingXtend slider: its servo follows the velocity command with a 20 ms lag (assumed; the
// paper gives none). x is both the scheduled value and the measurement.
struct RailRun {
  std::vector<double> u;           // output per cycle (m/s)
  std::vector<usize> segment;      // segment per cycle
  std::vector<double> naive_jump;  // at each switch: what swapping the gains alone would do
  double final_m;
};

template <typename T>
RailRun rail_move(double dt, double from_m, double to_m, bool feed_forward) {
  GainSchedule<T, 3> s = lingxtend_rail_schedule<T>();
  for (PidGains<T>& g : s.gains) g.rate_limit_per_s = 0;  // the rate limit would hide a bump
  ScheduledPid<T, 3> pid(s, static_cast<T>(from_m));
  test::MotorPlant slider{0.02, 1.0, from_m};
  const double move_s = 2.0;
  RailRun run{};
  test::simulate(
      slider, 4.0, dt,
      [&](double t, double& p, double& v) {  // cosine blend: smooth start and stop
        const double tau = std::fmin(t / move_s, 1.0);
        p = from_m + (to_m - from_m) * (1 - std::cos(M_PI * tau)) / 2;
        v = t < move_s ? (to_m - from_m) * M_PI / (2 * move_s) * std::sin(M_PI * tau) : 0;
        if (!feed_forward) v = 0;
      },
      [&](double, double r, double y, double v) {
        const usize before = pid.segment();
        const PidTerms<T> tr = pid.pid().terms();
        const double u = static_cast<double>(pid.step(T(y), T(r), T(y), T(dt), T(v)));
        if (pid.segment() != before) {
          const PidGains<T>& g0 = s.gains[before];
          const PidGains<T>& g1 = s.gains[pid.segment()];
          run.naive_jump.push_back(std::fabs(static_cast<double>(tr.p * (g1.kp / g0.kp - 1) +
                                                                 tr.d * (g1.kd / g0.kd - 1) +
                                                                 tr.ff * (g1.kff / g0.kff - 1))));
        }
        run.u.push_back(u);
        run.segment.push_back(pid.segment());
        return u;
      });
  run.final_m = slider.theta;
  return run;
}

TYPED_TEST(ControlGainSchedule, SliderCrossesTenAndFiveHundredMillimetresWithoutABump) {
  using T = TypeParam;
  for (double dt : {1.0 / 60, 0.001}) {  // the paper's 60 Hz loop, and 1 kHz
    for (bool ff : {false, true}) {
      for (int dir = 0; dir < 2; ++dir) {
        SCOPED_TRACE(::testing::Message() << "dt " << dt << " ff " << ff << " dir " << dir);
        const double from = dir ? 0.8 : 0.004, to = dir ? 0.004 : 0.8;
        const RailRun run = rail_move<T>(dt, from, to, ff);
        // Settled 2 s after the move: within 0.1 mm with the feed-forward; without it the
        // integral has had to supply the velocity and overshoots (about 40 mm) first.
        EXPECT_NEAR(run.final_m, to, ff ? 1e-4 : 1e-3);
        // Every segment was used, each boundary crossed once.
        std::vector<usize> switches;
        for (std::size_t k = 1; k < run.segment.size(); ++k) {
          if (run.segment[k] != run.segment[k - 1]) switches.push_back(k);
        }
        ASSERT_EQ(switches.size(), 2u);
        ASSERT_EQ(run.naive_jump.size(), 2u);
        for (std::size_t i = 0; i < switches.size(); ++i) {
          const std::size_t k = switches[i];
          const double jump = std::fabs(run.u[k] - run.u[k - 1]);
          // The steps around it: the output's own rate of change.
          double natural = 0;
          for (std::size_t j = k - 5; j <= k + 5; ++j) {
            if (j != k) natural = std::fmax(natural, std::fabs(run.u[j] - run.u[j - 1]));
          }
          EXPECT_LE(jump, 1.5 * natural + 1e-6) << "switch " << i;
          if (!ff) {
            EXPECT_GT(run.naive_jump[i], 2 * jump) << "switch " << i;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace tendril::control
