// Multi-axis synchronisation and the per-cycle update loop.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scurve_reference.hpp"
#include "scurve_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/motion/otg.hpp"

namespace tendril::motion {
namespace {

template <usize N>
Input<double, N> random_input(std::mt19937_64& rng, long n) {
  Input<double, N> in{};
  in.synchronize = true;
  for (usize i = 0; i < N; ++i) {
    const AxisInput<double> a = test::random_axis_input<double>(rng, n + static_cast<long>(i));
    in.current_position[i] = a.start.p;
    in.current_velocity[i] = a.start.v;
    in.current_acceleration[i] = a.start.a;
    in.target_position[i] = a.target_p;
    in.target_velocity[i] = a.target_v;
    in.max_velocity[i] = a.limits.v_max;
    in.max_acceleration[i] = a.limits.a_max;
    in.max_jerk[i] = a.limits.j_max;
  }
  return in;
}

TEST(Otg, SixAxesFinishTogether) {
  std::mt19937_64 rng(test::sweep_seed());
  long extended = 0;
  for (long n = 0; n < test::sweep_count(100000) / 5; ++n) {
    const Input<double, 6> in = random_input<6>(rng, n);
    Trajectory<double, 6> tr{};
    const CalculationError e = calculate(in, tr);
    ASSERT_EQ(e.status, Status::Ok) << "sample " << n << " axis " << int(e.axis) << ": "
                                    << axis_fault_text(e.fault);
    double slowest = 0;
    for (usize i = 0; i < 6; ++i) {
      const AxisInput<double> a = detail::axis_input(in, i);
      slowest = std::max(slowest, time_optimal(a).profile.duration);
      ASSERT_NEAR(tr.axis[i].duration, tr.duration, 1e-9 * (1 + tr.duration)) << n << " " << i;
      ASSERT_TRUE(test::check_profile(a, tr.axis[i], 1e-9, 1e-8, n));
    }
    // Never faster than the slowest axis allows; longer only where a duration was blocked.
    ASSERT_GE(tr.duration, slowest * (1 - 1e-12));
    if (tr.duration > slowest * (1 + 1e-9)) ++extended;
  }
  EXPECT_LT(extended, test::sweep_count(100000) / 5 / 10);
}

TEST(Otg, BlockedDurationIsExtendedToTheNextProfile) {
  // Axis 0 takes 9.492 s at best, and cannot take any duration between 9.548 s and
  // 11.873 s (its distance crosses the target twice inside one piece of its family: the
  // profiles there end the blocked interval). Axis 1 takes 10 s at best (rest to rest over 8
  // with all limits 1), so together they need 11.873 s.
  Input<double, 2> in{{0, 0},
                      {1.9791633739494343, 0},
                      {-0.19014591245137796, 0},
                      {0.49793004124098061, 8},
                      {-1.3193331759948088, 0},
                      {3.270418848769173, 1},
                      {0.49644925859185823, 1},
                      {0.15661560577673378, 1},
                      true};
  Trajectory<double, 2> tr{};
  ASSERT_EQ(calculate(in, tr).status, Status::Ok);
  EXPECT_NEAR(tr.duration, 11.8728859575, 1e-9);
  for (usize i = 0; i < 2; ++i) {
    EXPECT_NEAR(tr.axis[i].duration, tr.duration, 1e-9) << i;
    EXPECT_TRUE(test::check_profile(detail::axis_input(in, i), tr.axis[i], 1e-9, 1e-8, 0)) << i;
  }
  // The reference solver agrees that axis 0 is blocked all the way there.
  const AxisInput<double> a0 = detail::axis_input(in, 0);
  double vp;
  for (int k = 0; k <= 40; ++k) {
    const double t = 10.0 + (tr.duration - 10.0) * (k + 0.5) / 41;
    EXPECT_FALSE(test::reference::with_duration(a0, t, vp)) << t;
  }
  EXPECT_TRUE(test::reference::with_duration(a0, tr.duration, vp));
}

TEST(Otg, ExtendedDurationsAreTheShortest) {
  // Wherever synchronising had to extend the duration, every duration between the slowest
  // axis's and the one found is blocked for some axis, by the reference solver.
  std::mt19937_64 rng(test::sweep_seed() + 9);
  long extended = 0;
  for (long n = 0; n < test::sweep_count(100000) / 20; ++n) {
    const Input<double, 6> in = random_input<6>(rng, n);
    Trajectory<double, 6> tr{};
    ASSERT_EQ(calculate(in, tr).status, Status::Ok) << n;
    double slowest = 0;
    for (usize i = 0; i < 6; ++i)
      slowest = std::max(slowest, time_optimal(detail::axis_input(in, i)).profile.duration);
    if (tr.duration <= slowest * (1 + 1e-9)) continue;
    ++extended;
    for (int k = 1; k <= 16; ++k) {
      const double t = slowest + (tr.duration - slowest) * k / 17;
      bool all_fit = true;
      for (usize i = 0; i < 6 && all_fit; ++i) {
        double vp;
        all_fit = test::reference::with_duration(detail::axis_input(in, i), t, vp);
      }
      EXPECT_FALSE(all_fit) << "sample " << n << ": every axis can take " << t << " s, less than "
                            << tr.duration;
    }
  }
  EXPECT_GT(extended, 10);  // the sweep does meet blocked durations
}

TEST(Otg, RestToRestSynchronisedAxesStayProportional) {
  Input<double, 3> in{};
  in.synchronize = true;
  for (usize i = 0; i < 3; ++i) {
    in.max_velocity[i] = 1;
    in.max_acceleration[i] = 2;
    in.max_jerk[i] = 10;
  }
  in.target_position[0] = 1.0;
  in.target_position[1] = 0.5;
  in.target_position[2] = -0.25;
  Trajectory<double, 3> tr{};
  ASSERT_EQ(calculate(in, tr).status, Status::Ok);
  const double t_opt = time_optimal(detail::axis_input(in, 0)).profile.duration;
  EXPECT_NEAR(tr.duration, t_opt, 1e-12);
  double p[3], v[3], a[3];
  tr.at_time(tr.duration, p, v, a);
  EXPECT_NEAR(p[1], 0.5, 1e-10);
  EXPECT_NEAR(p[2], -0.25, 1e-10);
}

TEST(Otg, UnsynchronisedAxesEachTakeTheirOwnTime) {
  Input<double, 2> in{};
  in.synchronize = false;
  for (usize i = 0; i < 2; ++i) {
    in.max_velocity[i] = 1;
    in.max_acceleration[i] = 1;
    in.max_jerk[i] = 1;
  }
  in.target_position[0] = 10;
  in.target_position[1] = 2;
  Trajectory<double, 2> tr{};
  ASSERT_EQ(calculate(in, tr).status, Status::Ok);
  EXPECT_NEAR(tr.axis[0].duration, 12.0, 1e-12);
  EXPECT_NEAR(tr.axis[1].duration, 4.0, 1e-12);
  EXPECT_NEAR(tr.duration, 12.0, 1e-12);
}

TEST(Otg, UpdateLoopReachesTheTargetAtTheCycleRate) {
  Generator<double, 3> otg(0.001);
  Input<double, 3> in{};
  in.synchronize = true;
  for (usize i = 0; i < 3; ++i) {
    in.max_velocity[i] = 1.76;  // the worm arm's axes, rad/s
    in.max_acceleration[i] = 5;
    in.max_jerk[i] = 50;
    in.target_position[i] = 0.5 * (static_cast<double>(i) + 1);
  }
  Output<double, 3> out{};
  int cycles = 0;
  Result res;
  double last_p0 = 0;
  while ((res = otg.update(in, out)) == Result::Working) {
    ASSERT_EQ(out.new_calculation, cycles == 0);
    ASSERT_LE(std::fabs(out.new_velocity[2]), 1.76 * (1 + 1e-9));
    ASSERT_GE(out.new_position[0], last_p0 - 1e-12);  // monotone: no overshoot
    last_p0 = out.new_position[0];
    out.pass_to_input(in);
    ASSERT_LT(++cycles, 100000);
  }
  ASSERT_EQ(res, Result::Finished);
  EXPECT_NEAR(cycles * 0.001, out.trajectory.duration, 0.0011);
  for (usize i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(out.new_position[i], in.target_position[i]);
    EXPECT_EQ(out.new_velocity[i], 0.0);
  }
}

TEST(Otg, NewTargetMidMotionContinuesSmoothly) {
  Generator<double, 1> otg(0.001);
  Input<double, 1> in{{0}, {0}, {0}, {1.0}, {0}, {1}, {2}, {20}, true};
  Output<double, 1> out{};
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(otg.update(in, out), Result::Working);
    out.pass_to_input(in);
  }
  const double p = out.new_position[0], v = out.new_velocity[0], a = out.new_acceleration[0];
  in.target_position[0] = -0.5;  // change of mind: go back
  ASSERT_EQ(otg.update(in, out), Result::Working);
  EXPECT_TRUE(out.new_calculation);
  // One cycle later the state has moved by at most what the limits allow in 1 ms.
  EXPECT_NEAR(out.new_position[0], p + v * 0.001, 1e-5);
  EXPECT_NEAR(out.new_velocity[0], v + a * 0.001, 2 * 0.001 * 0.001 * 20 + 1e-9);
  int cycles = 0;
  while (otg.update(in, out) == Result::Working) {
    out.pass_to_input(in);
    ASSERT_LT(++cycles, 100000);
  }
  EXPECT_DOUBLE_EQ(out.new_position[0], -0.5);
}

TEST(Otg, InvalidInputIsReportedWithTheAxis) {
  Generator<double, 2> otg(0.001);
  Input<double, 2> in{};
  in.max_velocity[0] = in.max_velocity[1] = 1;
  in.max_acceleration[0] = in.max_acceleration[1] = 1;
  in.max_jerk[0] = 1;
  in.max_jerk[1] = -1;
  Output<double, 2> out{};
  EXPECT_EQ(otg.update(in, out), Result::Error);
  EXPECT_EQ(otg.error().status, Status::InvalidArgument);
  EXPECT_EQ(otg.error().axis, 1);
  EXPECT_EQ(otg.error().fault, AxisFault::LimitNotPositive);
}

}  // namespace
}  // namespace tendril::motion
