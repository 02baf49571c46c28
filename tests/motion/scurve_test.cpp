// Single-axis S-curves: closed-form cases, a seeded sweep of at least a million random
// profiles, prescribed durations, and every input error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "scurve_reference.hpp"
#include "scurve_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/motion/scurve.hpp"

namespace tendril::motion {
namespace {

AxisInput<double> rest_to_rest(double dp, double V, double A, double J) {
  return AxisInput<double>{{0, 0, 0}, dp, 0, {V, A, J}};
}

TEST(SCurve, RestToRestWithoutReachingLimits) {
  // Jerk +J, -J, -J, +J for t1 each: h = 2 J t1^3. h = 2, J = 1: t1 = 1, T = 4.
  const AxisResult<double> r = time_optimal(rest_to_rest(2.0, 100, 100, 1.0));
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_NEAR(r.profile.duration, 4.0, 1e-12);
  EXPECT_NEAR(r.peak_velocity, 1.0, 1e-12);
}

TEST(SCurve, RestToRestWithCruise) {
  // V = A = J = 1: 2 s to reach V covering 1, the same to stop, 8 s of cruise for h = 10.
  const AxisResult<double> r = time_optimal(rest_to_rest(10.0, 1, 1, 1));
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_NEAR(r.profile.duration, 12.0, 1e-12);
  EXPECT_NEAR(r.profile.t[3], 8.0, 1e-12);
  EXPECT_NEAR(r.profile.at(6.0).v, 1.0, 1e-12);
  EXPECT_NEAR(r.profile.at(6.0).p, 5.0, 1e-12);
}

TEST(SCurve, RestToRestWithAccelerationHold) {
  // V = 4, A = 1, J = 1: reaching 4 takes 1 s ramp, 3 s hold, 1 s ramp (5 s, distance 10).
  const AxisResult<double> r = time_optimal(rest_to_rest(30.0, 4, 1, 1));
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_NEAR(r.profile.t[1], 3.0, 1e-12);
  EXPECT_NEAR(r.profile.t[3], (30.0 - 20.0) / 4.0, 1e-12);
  EXPECT_NEAR(r.profile.duration, 12.5, 1e-12);
}

TEST(SCurve, NegativeMoveMirrorsThePositiveOne) {
  const AxisResult<double> a = time_optimal(rest_to_rest(3.0, 1.5, 2, 5));
  const AxisResult<double> b = time_optimal(rest_to_rest(-3.0, 1.5, 2, 5));
  ASSERT_EQ(a.status, Status::Ok);
  ASSERT_EQ(b.status, Status::Ok);
  EXPECT_NEAR(a.profile.duration, b.profile.duration, 1e-12);
  for (double t = 0; t < a.profile.duration; t += 0.01)
    ASSERT_NEAR(a.profile.at(t).p, -b.profile.at(t).p, 1e-12);
}

TEST(SCurve, ZeroMoveTakesNoTime) {
  const AxisResult<double> r = time_optimal(rest_to_rest(0.0, 1, 1, 1));
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_NEAR(r.profile.duration, 0.0, 1e-15);
}

TEST(SCurve, MovingStartOvershootsAndComesBack) {
  // Heading away from the target at full speed: stop, come back, stop.
  AxisInput<double> in{{0, 1.0, 0}, -1.0, 0, {1, 1, 1}};
  const AxisResult<double> r = time_optimal(in);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_LT(r.peak_velocity, 0.0);
  EXPECT_TRUE(test::check_profile(in, r.profile, 1e-12, 1e-10, 0));
}

TEST(SCurve, AlreadyAtTheTargetTakesNoTime) {
  // At rest, moving, and at either velocity limit: nothing to do.
  for (double v : {0.0, 0.7, -1.0, 1.0}) {
    const AxisInput<double> in{{0.3, v, 0}, 0.3, v, {1, 2, 3}};
    const AxisResult<double> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << v;
    EXPECT_EQ(r.profile.duration, 0.0) << v;
    EXPECT_TRUE(test::check_profile(in, r.profile, 1e-12, 1e-15, 0)) << v;
    // Any longer duration is blocked while moving (it would drift off), met at rest.
    EXPECT_EQ(with_duration(in, 0.5).status, v == 0 ? Status::Ok : Status::Infeasible) << v;
  }
}

TEST(SCurve, ZeroDistanceWhileMovingTurnsBack) {
  // Moving at 0.5 with the target where it starts, at the same velocity: it must reverse and
  // come back up to speed.
  const AxisInput<double> in{{0, 0.5, 0.2}, 0, 0.5, {1, 1, 1}};
  const AxisResult<double> r = time_optimal(in);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_LT(r.peak_velocity, 0.0);
  EXPECT_TRUE(test::check_profile(in, r.profile, 1e-12, 1e-12, 0));
  EXPECT_NEAR(r.profile.duration, test::reference::time_optimal(in).time, 1e-12);
}

TEST(SCurve, TinyDistanceAtSpeedIsCruised) {
  // 1e-12 to go at 0.8 and the same target velocity: the peak that would cover it with a
  // dip of velocity is 1e-25 from 0.8, which double cannot tell from 0.8 itself; a cruise of
  // 1.25e-12 s covers it, and lands within rounding of the target.
  for (double dp : {1e-12, 1e-10, 3e-9}) {
    const AxisInput<double> in{{1.0, 0.8, 0}, 1.0 + dp, 0.8, {1, 1, 1}};
    const AxisResult<double> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << dp;
    const double to_go = in.target_p - in.start.p;  // dp as the positions round it
    EXPECT_NEAR(r.profile.duration, to_go / 0.8, 1e-6 * to_go / 0.8) << dp;
    EXPECT_TRUE(test::check_profile(in, r.profile, 1e-12, 1e-15, 0)) << dp;
  }
}

TEST(SCurve, StartBrakingOntoTheVelocityLimit) {
  // v0 + a0^2 / (2J) = V: ramping a0 down to zero lands exactly on V, then it cruises.
  const AxisInput<double> in{{0, 0.875, 0.5}, 10, 0, {1, 1, 1}};
  const AxisResult<double> r = time_optimal(in);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.profile.t[0], 0.0);
  EXPECT_NEAR(r.profile.t[2], 0.5, 1e-15);
  EXPECT_NEAR(r.profile.knot[3].v, 1.0, 1e-15);
  EXPECT_GT(r.profile.t[3], 0.0);
  EXPECT_TRUE(test::check_profile(in, r.profile, 1e-12, 1e-12, 0));
  EXPECT_NEAR(r.profile.duration, test::reference::time_optimal(in).time, 1e-12);
}

TEST(SCurve, StartJustAboveTheVelocityLimitBrakes) {
  // Fed back states may pass V by rounding: within the input tolerance the start is clamped
  // onto V, and braking (a0 < 0) or not, the profile stays within the limits.
  const double eps = std::numeric_limits<double>::epsilon();
  for (double a0 : {0.0, -0.5, -2.0}) {
    const AxisInput<double> in{{0, 1.5 * (1 + 16 * eps), a0}, -3, 0, {1.5, 2, 4}};
    const AxisResult<double> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << a0;
    EXPECT_TRUE(test::check_profile(in, r.profile, 1e-12, 1e-12, 0)) << a0;
    const AxisResult<double> w = with_duration(in, r.profile.duration * 1.5);
    ASSERT_EQ(w.status, Status::Ok) << a0;
    EXPECT_TRUE(test::check_profile(in, w.profile, 1e-12, 1e-12, 0)) << a0;
  }
}

TEST(SCurve, SamplingIsContinuousAtEveryPhaseBoundary) {
  AxisInput<double> in{{0.3, -0.2, 0.4}, 2.0, 0.3, {1, 2, 3}};
  const AxisResult<double> r = time_optimal(in);
  ASSERT_EQ(r.status, Status::Ok);
  double t = 0;
  for (int k = 0; k < 7; ++k) {
    t += r.profile.t[k];
    const AxisState<double> before = r.profile.at(t - 1e-9), after = r.profile.at(t + 1e-9);
    EXPECT_NEAR(before.p, after.p, 1e-8);
    EXPECT_NEAR(before.v, after.v, 1e-8);
    EXPECT_NEAR(before.a, after.a, 1e-8);
  }
}

template <typename T>
void sweep(long count, double rel, double abs_tol) {
  std::mt19937_64 rng(test::sweep_seed());
  for (long n = 0; n < count; ++n) {
    const AxisInput<T> in = test::random_axis_input<T>(rng, n);
    const AxisResult<T> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << "sample " << n << ": " << axis_fault_text(r.fault);
    ASSERT_TRUE(test::check_profile(in, r.profile, rel, abs_tol, n));
  }
}

// Limits never exceeded by more than 1e-9 relative, final state within 1e-8.
TEST(SCurve, MillionRandomProfilesDouble) { sweep<double>(test::sweep_count(1000000), 1e-9, 1e-8); }

TEST(SCurve, RandomProfilesFloat) { sweep<float>(test::sweep_count(100000) / 2, 1e-4, 2e-3); }

// At the family's edges (test::edge_axis_input) in float: within the limits, and at the
// target to float's rounding of the distances involved.
TEST(SCurve, EdgeProfilesFloat) {
  std::mt19937_64 rng(test::sweep_seed() + 5);
  for (long n = 0; n < test::sweep_count(100000) / 2; ++n) {
    const AxisInput<float> in = test::edge_axis_input<float>(rng);
    const AxisResult<float> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << "sample " << n << ": " << axis_fault_text(r.fault);
    const double t = r.profile.duration, V = in.limits.v_max, A = in.limits.a_max;
    const double scale = std::fabs(in.start.p) + std::fabs(in.target_p) + (V + A * t) * t;
    ASSERT_TRUE(test::check_profile(in, r.profile, 1e-4, 1e-3 * (1 + scale), n));
  }
}

TEST(SCurve, PrescribedDurationsRestToRest) {
  // Rest to rest, every duration at or above the optimum can be met.
  const AxisInput<double> in = rest_to_rest(2.0, 1, 1, 1);
  const double t_opt = time_optimal(in).profile.duration;
  for (double f : {1.0, 1.001, 1.1, 2.0, 10.0}) {
    const AxisResult<double> r = with_duration(in, t_opt * f);
    ASSERT_EQ(r.status, Status::Ok) << f;
    EXPECT_NEAR(r.profile.duration, t_opt * f, 1e-9) << f;
    EXPECT_TRUE(test::check_profile(in, r.profile, 1e-9, 1e-8, 0));
  }
  EXPECT_EQ(with_duration(in, t_opt * 0.99).status, Status::Infeasible);
}

TEST(SCurve, PrescribedDurationsRandom) {
  std::mt19937_64 rng(test::sweep_seed() + 3);
  std::uniform_real_distribution<double> stretch(1.0, 3.0);
  long met = 0;
  for (long n = 0; n < 100000; ++n) {
    const AxisInput<double> in = test::random_axis_input<double>(rng, n);
    const double t = time_optimal(in).profile.duration * stretch(rng);
    const AxisResult<double> r = with_duration(in, t);
    if (r.status != Status::Ok) {
      // Only axes that start or end moving have blocked durations.
      ASSERT_TRUE(in.start.v != 0 || in.start.a != 0 || in.target_v != 0) << n;
      continue;
    }
    ++met;
    ASSERT_NEAR(r.profile.duration, t, 1e-9 * (1 + t)) << n;
    ASSERT_TRUE(test::check_profile(in, r.profile, 1e-9, 1e-8, n));
  }
  EXPECT_GT(met, 90000);
}

TEST(SCurve, InvalidInputNamesTheProblem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto fault = [](AxisInput<double> in) {
    const AxisResult<double> r = time_optimal(in);
    EXPECT_EQ(r.status, Status::InvalidArgument);
    return r.fault;
  };
  EXPECT_EQ(fault({{0, 0, 0}, 1, 0, {-1, 1, 1}}), AxisFault::LimitNotPositive);
  EXPECT_EQ(fault({{0, 0, 0}, 1, 0, {1, 0, 1}}), AxisFault::LimitNotPositive);
  EXPECT_EQ(fault({{0, 0, 0}, nan, 0, {1, 1, 1}}), AxisFault::NotFinite);
  EXPECT_EQ(fault({{0, 0, 0}, 1, 0, {1, 1, std::numeric_limits<double>::infinity()}}),
            AxisFault::NotFinite);
  EXPECT_EQ(fault({{0, 1.5, 0}, 1, 0, {1, 1, 1}}), AxisFault::StartVelocityAboveLimit);
  EXPECT_EQ(fault({{0, 0, -2}, 1, 0, {1, 1, 1}}), AxisFault::StartAccelerationAboveLimit);
  EXPECT_EQ(fault({{0, 0, 0}, 1, 1.2, {1, 1, 1}}), AxisFault::TargetVelocityAboveLimit);
  // At full speed and still accelerating: the velocity limit will be passed whatever we do.
  EXPECT_EQ(fault({{0, 1.0, 0.5}, 1, 0, {1, 1, 1}}), AxisFault::StartOvershoots);
  EXPECT_EQ(with_duration(AxisInput<double>{{0, 0, 0}, 1, 0, {1, 1, 1}}, -1.0).status,
            Status::InvalidArgument);
}

}  // namespace
}  // namespace tendril::motion
