// The joint controller's pieces one by one: derivative on the measurement and its filter,
// limits, anti-windup, bumpless changes of gains and mode, and the refusal of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "control_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/control/paper_pid.hpp"
#include "tendril/control/pid.hpp"

namespace tendril::control {
namespace {

template <typename T>
class ControlPid : public ::testing::Test {};
TYPED_TEST_SUITE(ControlPid, test::Scalars);

template <typename T>
PidGains<T> gains() {
  return test::worm_test_gains<T>();
}

TYPED_TEST(ControlPid, ProportionalIntegralAndDerivativeByHand) {
  using T = TypeParam;
  PidGains<T> g{T(2), T(10), T(0.5), T(0), T(-100), T(100), T(0), T(0), T(3), false};
  Pid<T> pid(g);
  // First cycle: no derivative history, integral still 0.
  EXPECT_NEAR(pid.step(T(1), T(0), T(0.01), T(0.5)), 2 * 1 + 3 * 0.5, test::tol<T>(4));
  // Second: e = 0.8, I = 10 * 1 * 0.01 = 0.1, dy/dt = 0.2 / 0.01 = 20, D = -10.
  EXPECT_NEAR(pid.step(T(1), T(0.2), T(0.01)), 2 * 0.8 + 0.1 - 10, test::tol<T>(10));
  EXPECT_NEAR(pid.terms().p, 1.6, test::tol<T>(2));
  EXPECT_NEAR(pid.terms().i, 0.1, test::tol<T>(1));
  EXPECT_NEAR(pid.terms().d, -10, test::tol<T>(10));
  EXPECT_EQ(pid.last_status(), Status::Ok);
}

TYPED_TEST(ControlPid, SetpointStepDoesNotKickTheDerivative) {
  using T = TypeParam;
  for (double dt : {0.001, 0.01}) {
    Pid<T> pid(gains<T>());
    PaperPid<T> paper(T(200), T(0), T(6));
    for (int k = 0; k < 10; ++k) {  // at rest on the target
      pid.step(T(0), T(0), T(dt));
      paper.step(T(0), T(0), T(dt));
    }
    const T before = pid.output();
    const T after = pid.step(T(0.1), T(0), T(dt));
    // Only the proportional term moves: kp * 0.1 = 20 V; the derivative stays 0.
    EXPECT_NEAR(after - before, 20, test::tol<T>(20));
    EXPECT_EQ(pid.terms().d, T(0));
    // The paper's derivative on the error adds kd * 0.1 / h: 60 V at 100 Hz, 600 V at 1 kHz.
    const double kick = static_cast<double>(paper.step(T(0.1), T(0), T(dt)));
    EXPECT_NEAR(kick, 20 + 6 * 0.1 / dt, 1e-3 * (20 + 6 * 0.1 / dt));
  }
}

// The derivative filter's 1 / (tf + dt) is kept for the last dt: a new dt or a new tf must
// be taken at the next step, as the backward-Euler formula says.
TYPED_TEST(ControlPid, DerivativeFilterFollowsChangesOfTheTimeStepAndOfTf) {
  using T = TypeParam;
  PidGains<T> g{T(0), T(0), T(2), T(0.004), T(-1e6), T(1e6), T(0), T(0), T(0), false};
  Pid<T> pid(g);
  pid.step(T(0), T(0), T(0.001));
  double dy = 0, y = 0;
  auto expect = [&](double y_new, double dt, double tf) {
    dy = (tf * dy + (y_new - y)) / (tf + dt);
    y = y_new;
    return -2 * dy;
  };
  struct Step {
    double y, dt, tf;
  };
  for (const Step& k : {Step{0.01, 0.001, 0.004}, Step{0.03, 0.001, 0.004}, Step{0.04, 0.002, 0.004},
                        Step{0.05, 0.002, 0.004}, Step{0.07, 0.001, 0.004}, Step{0.08, 0.001, 0.010},
                        Step{0.02, 0.001, 0.010}}) {
    if (static_cast<T>(k.tf) != g.tf_s) {
      g.tf_s = static_cast<T>(k.tf);
      ASSERT_EQ(pid.set_gains(g), Status::Ok);
    }
    const double want = expect(k.y, k.dt, k.tf);
    pid.step(T(0), T(k.y), T(k.dt));
    EXPECT_NEAR(pid.terms().d, want, test::tol<T>(std::fabs(want) + 1)) << "dt " << k.dt << " tf " << k.tf;
  }
}

TYPED_TEST(ControlPid, DerivativeFilterAttenuatesMeasurementNoise) {
  using T = TypeParam;
  // White measurement noise n of std sigma at 1 kHz, target and plant at rest. The unfiltered
  // derivative is kd (n_k - n_k-1) / dt, std kd sigma sqrt(2) / dt. The backward-Euler
  // low-pass d_k = a d_k-1 + (1 - a) x_k, a = tf / (tf + dt), gives the variance
  // ((1 - a) / dt)^2 sigma^2 2 / (1 + a): it divides the std by sqrt(1 + a) / (1 - a),
  // 8.1 for tf = 5 ms at dt = 1 ms.
  const double dt = 0.001, tf = 0.005, sigma = 3e-4;  // about one encoder count (0.31 mrad)
  const double a = tf / (tf + dt);
  const double expected_ratio = (1 - a) / std::sqrt(1 + a);
  auto d_std = [&](double tf_s) {
    PidGains<T> g{T(0), T(0), T(6), T(tf_s), T(-1e6), T(1e6), T(0), T(0), T(0), false};
    Pid<T> pid(g);
    std::mt19937_64 rng(tendril::test::sweep_seed());
    std::normal_distribution<double> noise(0, sigma);
    double sum2 = 0;
    // A statistical estimate: at least 200000 samples, more if a long sweep is asked for.
    const long n = std::max(200000L, tendril::test::sweep_count(200000));
    for (long k = 0; k < n + 100; ++k) {
      pid.step(T(0), static_cast<T>(noise(rng)), T(dt));
      if (k >= 100) sum2 += std::pow(static_cast<double>(pid.terms().d), 2);
    }
    return std::sqrt(sum2 / static_cast<double>(n));
  };
  const double raw = d_std(0), filtered = d_std(tf);
  EXPECT_NEAR(raw, 6 * sigma * std::sqrt(2.0) / dt, 0.01 * raw);
  EXPECT_NEAR(filtered / raw, expected_ratio, 0.03 * expected_ratio);
  EXPECT_LT(filtered / raw, 0.13);
}

TYPED_TEST(ControlPid, OutputAndRateLimits) {
  using T = TypeParam;
  PidGains<T> g = gains<T>();
  g.rate_limit_per_s = 50;  // V/s
  Pid<T> pid(g);
  T last = 0;
  for (int k = 0; k < 1500; ++k) {
    const T u = pid.step(T(k < 500 ? 1 : -1), T(0), T(0.001));  // big steps up, then down
    EXPECT_LE(std::fabs(static_cast<double>(u - last)), 0.05 * (1 + 1e-5));
    EXPECT_LE(u, T(22));
    EXPECT_GE(u, T(-22));
    last = u;
  }
  EXPECT_LT(last, T(-22) + T(1e-3));  // 22 V to -22 V takes 880 of the last 1000 cycles
  EXPECT_TRUE(pid.terms().limited);
}

TYPED_TEST(ControlPid, ConditionalIntegrationStopsOnlyIntoTheLimit) {
  using T = TypeParam;
  Pid<T> pid(gains<T>());
  for (int k = 0; k < 100; ++k) pid.step(T(1), T(0), T(0.01));  // saturated high, e > 0
  EXPECT_EQ(pid.integral(), T(0));
  // Saturated high by the feed-forward (100 V), with errors of either sign.
  PidGains<T> g = gains<T>();
  g.kff = 100;
  Pid<T> ff(g);
  ff.step(T(0.01), T(0), T(0.01), T(1));  // e > 0 would push further up: paused
  EXPECT_EQ(ff.integral(), T(0));
  EXPECT_TRUE(ff.terms().limited);
  ff.step(T(-0.01), T(0), T(0.01), T(1));  // e < 0 pulls back out of the limit: integrates
  EXPECT_NEAR(ff.integral(), 200 * -0.01 * 0.01, test::tol<T>(1));
  EXPECT_TRUE(ff.terms().limited);
}

TYPED_TEST(ControlPid, BackCalculationUnwindsTowardsTheLimitButNotPastZero) {
  using T = TypeParam;
  PidGains<T> g = gains<T>();
  g.kp = 0;
  g.kd = 0;
  g.ki = 0;
  g.kt_per_s = 10;
  Pid<T> pid(g);
  ASSERT_EQ(pid.reset(T(0), T(15)), Status::Ok);  // an integral of 15 V after the first step
  EXPECT_NEAR(pid.step(T(0), T(0), T(0.01)), 15, test::tol<T>(15));
  EXPECT_NEAR(pid.integral(), 15, test::tol<T>(15));
  // Lower the limit to 10 V: the output drops to it, and the integral unwinds from 15 V to
  // 10 V with the time constant 1/kt = 0.1 s.
  g.out_max = 10;
  ASSERT_EQ(pid.set_gains(g), Status::Ok);
  for (int k = 0; k < 100; ++k) pid.step(T(0), T(0), T(0.01));
  EXPECT_NEAR(pid.integral(), 10 + 5 * std::pow(0.9, 100), test::tol<T>(15));
  EXPECT_EQ(pid.output(), T(10));
  // Clamping alone (kt = 0) leaves it at 15 V: nothing unwinds it while the error is zero.
  g.kt_per_s = 0;
  g.out_max = 22;
  Pid<T> clamp_only(g);
  clamp_only.reset(T(0), T(15));
  clamp_only.step(T(0), T(0), T(0.01));
  g.out_max = 10;
  clamp_only.set_gains(g);
  for (int k = 0; k < 100; ++k) clamp_only.step(T(0), T(0), T(0.01));
  EXPECT_NEAR(clamp_only.integral(), 15, test::tol<T>(15));
  // A proportional term beyond the limit does not drive the integral to the other side.
  PidGains<T> h = gains<T>();
  h.kt_per_s = 1000;
  Pid<T> p(h);
  for (int k = 0; k < 100; ++k) p.step(T(1), T(0), T(0.01));  // P = 200 V
  EXPECT_EQ(p.integral(), T(0));
}

TYPED_TEST(ControlPid, GainChangeIsBumpless) {
  using T = TypeParam;
  for (double dt : {0.001, 0.01}) {
    SCOPED_TRACE(dt);
    Pid<T> pid(gains<T>());
    test::MotorPlant plant = test::worm_axis_plant();
    plant.u_load = 2;
    PidGains<T> g2 = gains<T>();
    g2.kp = 100;
    g2.ki = 400;
    g2.kd = 9;
    double u_prev = 0, jump = 0, naive = 0, max_natural = 0;
    const long switch_at = std::lround(0.1 / dt);  // mid-transient: large error and speed
    test::simulate(plant, 0.4, dt, test::constant(0.1), [&](double t, double r, double y, double) {
      const long k = std::lround(t / dt);
      if (k == switch_at) {
        // What swapping the gains alone would do: the P, D and FF terms scale at once.
        const PidTerms<T> tr = pid.terms();
        naive = std::fabs(static_cast<double>(tr.p * (g2.kp / gains<T>().kp - 1) +
                                              tr.d * (g2.kd / gains<T>().kd - 1)));
        EXPECT_EQ(pid.set_gains(g2), Status::Ok);
      }
      const double u = static_cast<double>(pid.step(T(r), T(y), T(dt), T(0)));
      if (k == switch_at) jump = std::fabs(u - u_prev);
      if (k > 2 && k != switch_at) max_natural = std::max(max_natural, std::fabs(u - u_prev));
      u_prev = u;
      return u;
    });
    EXPECT_GT(naive, 2.0);  // volts
    EXPECT_LT(jump, 0.2 * naive);
    EXPECT_LE(jump, max_natural);
  }
}

TYPED_TEST(ControlPid, ManualToAutomaticIsBumpless) {
  using T = TypeParam;
  for (double dt : {0.001, 0.01}) {
    SCOPED_TRACE(dt);
    Pid<T> pid(gains<T>());
    ASSERT_EQ(pid.set_manual(T(5)), Status::Ok);
    EXPECT_EQ(pid.mode(), PidMode::Manual);
    test::MotorPlant plant = test::worm_axis_plant();
    double u_manual = 0, u_first_auto = 0;
    const long switch_at = std::lround(0.5 / dt);
    const auto s = test::simulate(
        plant, 6.5, dt, test::constant(0.3), [&](double t, double r, double y, double) {
          const long k = std::lround(t / dt);
          if (k == switch_at) pid.set_automatic();
          const double u = static_cast<double>(pid.step(T(r), T(y), T(dt)));
          if (k == switch_at - 1) u_manual = u;
          if (k == switch_at) u_first_auto = u;
          return u;
        });
    EXPECT_NEAR(u_manual, 5, test::tol<T>(5));
    // The axis moved about 0.17 rad at 5 V; kp e alone would ask 200 * 0.13 = 26 V at once.
    // The first automatic cycle moves the output only as much as the error changed during it,
    // kp * w * dt with w = K * 5 V.
    const double natural = 200 * test::worm_axis_plant().gain * 5 * dt;
    EXPECT_LT(std::fabs(u_first_auto - u_manual), 1.5 * natural);
    // The integral took over the 21 V that kp e would have added at once; it bleeds off with
    // the time constant kp / ki = 1 s, so the axis reaches the target only slowly.
    EXPECT_NEAR(s.back().theta, 0.3, 1e-3);
    EXPECT_EQ(pid.mode(), PidMode::Automatic);
  }
}

TYPED_TEST(ControlPid, ResetToARunningActuatorIsBumpless) {
  using T = TypeParam;
  Pid<T> pid(gains<T>());
  ASSERT_EQ(pid.reset(T(0.2), T(7.5)), Status::Ok);
  EXPECT_NEAR(pid.step(T(0.5), T(0.2), T(0.01)), 7.5, test::tol<T>(8));  // not kp e = 60 V
  EXPECT_NEAR(pid.step(T(0.5), T(0.2), T(0.01)), 7.5 + 200 * 0.3 * 0.01, test::tol<T>(8));
  EXPECT_EQ(pid.reset(T(0), std::numeric_limits<T>::quiet_NaN()), Status::InvalidArgument);
  pid.reset();
  EXPECT_EQ(pid.output(), T(0));
  EXPECT_NEAR(pid.step(T(0.05), T(0), T(0.01)), 10, test::tol<T>(10));  // fresh: kp e
}

TYPED_TEST(ControlPid, InvalidTimeStepHoldsTheOutputAndReportsIt) {
  using T = TypeParam;
  Pid<T> pid(gains<T>()), twin(gains<T>());
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (int k = 0; k < 20; ++k) {
    const T y = T(0.002) * T(k);
    const T u = pid.step(T(0.1), y, T(0.01));
    twin.step(T(0.1), y, T(0.01));
    for (T bad_dt : {T(0), T(-0.01), nan, inf}) {
      EXPECT_EQ(pid.step(T(0.1), y, bad_dt), u);
      EXPECT_EQ(pid.last_status(), Status::InvalidArgument);
    }
    EXPECT_EQ(pid.step(nan, y, T(0.01)), u);
    EXPECT_EQ(pid.step(T(0.1), inf, T(0.01)), u);
    EXPECT_EQ(pid.step(T(0.1), y, T(0.01), nan), u);
    EXPECT_EQ(pid.last_status(), Status::InvalidArgument);
  }
  // The refused cycles changed nothing.
  EXPECT_EQ(pid.step(T(0.1), T(0.05), T(0.01)), twin.step(T(0.1), T(0.05), T(0.01)));
  EXPECT_EQ(pid.last_status(), Status::Ok);
  EXPECT_TRUE(std::isfinite(static_cast<double>(pid.output())));
}

TYPED_TEST(ControlPid, InvalidGainsAreRefused) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  PidGains<T> bad = gains<T>();
  bad.out_min = 30;  // above out_max
  EXPECT_FALSE(valid(bad));
  Pid<T> pid(bad);
  EXPECT_EQ(pid.step(T(1), T(0), T(0.01)), T(0));
  EXPECT_EQ(pid.last_status(), Status::InvalidArgument);
  EXPECT_EQ(pid.set_gains(gains<T>()), Status::Ok);
  EXPECT_NE(pid.step(T(1), T(0), T(0.01)), T(0));
  EXPECT_EQ(pid.last_status(), Status::Ok);
  for (auto breaks : {+[](PidGains<T>& g) { g.kp = -1; }, +[](PidGains<T>& g) { g.ki = -1; },
                      +[](PidGains<T>& g) { g.kd = -1; }, +[](PidGains<T>& g) { g.tf_s = -1; },
                      +[](PidGains<T>& g) { g.rate_limit_per_s = -1; },
                      +[](PidGains<T>& g) { g.kt_per_s = -1; }}) {
    PidGains<T> g = gains<T>();
    breaks(g);
    EXPECT_FALSE(valid(g));
    EXPECT_EQ(pid.set_gains(g), Status::InvalidArgument);
  }
  PidGains<T> g = gains<T>();
  g.kff = nan;
  EXPECT_EQ(pid.set_gains(g), Status::InvalidArgument);
  EXPECT_EQ(pid.gains().kp, gains<T>().kp);  // the old gains stayed
  EXPECT_EQ(pid.set_manual(nan), Status::InvalidArgument);
  EXPECT_EQ(pid.mode(), PidMode::Automatic);
}

TYPED_TEST(ControlPid, DefaultControllerOutputsZero) {
  using T = TypeParam;
  Pid<T> pid;
  EXPECT_EQ(pid.step(T(1), T(0), T(0.01)), T(0));
  EXPECT_EQ(pid.last_status(), Status::Ok);
}

TYPED_TEST(ControlPid, PaperPdConfiguration) {
  using T = TypeParam;
  const PidGains<T> g = paper_pd_gains(T(200), T(6), T(22));
  EXPECT_TRUE(valid(g));
  EXPECT_EQ(g.ki, T(0));
  EXPECT_EQ(g.tf_s, T(0));
  EXPECT_EQ(g.out_max, T(22));
  EXPECT_EQ(g.out_min, T(-22));
  EXPECT_EQ(paper_loop_period_s<T>(), T(0.01));
  // Away from setpoint steps it is the paper's PD: same output for a moving measurement.
  Pid<T> ours(g);
  PaperPid<T> paper(T(200), T(0), T(6));
  ours.step(T(0.1), T(0), T(0.01));
  paper.step(T(0.1), T(0), T(0.01));
  for (int k = 1; k < 10; ++k) {
    const T y = T(0.005) * T(k);
    EXPECT_NEAR(ours.step(T(0.1), y, T(0.01)), paper.step(T(0.1), y, T(0.01)), test::tol<T>(20));
  }
}

}  // namespace
}  // namespace tendril::control
