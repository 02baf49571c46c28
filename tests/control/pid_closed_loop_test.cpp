// The joint controller in the loop with a worm-arm axis (plant.hpp): step response, ramp
// tracking with feed-forward, load rejection and windup, at 1 kHz and at the paper's 100 Hz.
// The plant is simulated exactly in 1e-4 s sub-steps; the bounds are stated in each test and
// in docs/control.md, and each test also shows that gains or settings without the feature
// under test break the bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control_testing.hpp"
#include "tendril/control/pid.hpp"

namespace tendril::control {
namespace {

using test::MotorPlant;
using test::Sample;
using test::StepMetrics;

template <typename T>
class ControlPidClosedLoop : public ::testing::Test {};
TYPED_TEST_SUITE(ControlPidClosedLoop, test::Scalars);

constexpr double k_rates_s[] = {0.001, 0.01};  // 1 kHz and the paper's 100 Hz

// The step the bounds are stated for: 0.1 rad (5.7 deg) at the axis, which asks kp * 0.1 =
// 20 V of the 22 V available, so the response is (just) linear.
constexpr double k_step_rad = 0.1;
constexpr double k_max_overshoot = 0.02;   // 2 %
constexpr double k_max_settling_s = 0.30;  // into +-2 % of the step

template <typename T>
StepMetrics step_response(const PidGains<T>& g, double dt, double load_v = 0) {
  Pid<T> pid(g);
  MotorPlant plant = test::worm_axis_plant();
  plant.u_load = load_v;
  const auto s = test::run_pid(pid, plant, 3.0, dt, test::constant(k_step_rad));
  return test::step_metrics(s, 0, k_step_rad);
}

bool meets_bounds(const StepMetrics& m) {
  return m.overshoot < k_max_overshoot && m.settling_s < k_max_settling_s;
}

TYPED_TEST(ControlPidClosedLoop, PdStepMeetsOvershootAndSettlingBounds) {
  using T = TypeParam;
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    const StepMetrics m = step_response<T>(test::worm_test_pd_gains<T>(), dt);
    // Measured: 0.66 % and 0.240 s at 1 kHz, 0.70 % and 0.227 s at 100 Hz.
    EXPECT_LT(m.overshoot, k_max_overshoot);
    EXPECT_LT(m.settling_s, k_max_settling_s);
    EXPECT_NEAR(m.final_error, 0.0, 1e-5);
  }
}

TYPED_TEST(ControlPidClosedLoop, PidStepUnderLoadMeetsTheBoundsAndRemovesTheOffset) {
  using T = TypeParam;
  // A 2 V input-referred load (a lifted payload): the integral must supply it.
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    const StepMetrics m = step_response<T>(test::worm_test_gains<T>(), dt, 2.0);
    // Measured: 0.94 % and 0.255 s at 1 kHz, 0.96 % and 0.244 s at 100 Hz.
    EXPECT_LT(m.overshoot, k_max_overshoot);
    EXPECT_LT(m.settling_s, k_max_settling_s);
    EXPECT_NEAR(m.final_error, 0.0, 1e-4);
    // The PD leaves load / kp = 10 mrad, 10 % of the step: never settles into 2 %.
    const StepMetrics pd = step_response<T>(test::worm_test_pd_gains<T>(), dt, 2.0);
    EXPECT_NEAR(pd.final_error, -2.0 / 200.0, 1e-4);
    EXPECT_FALSE(meets_bounds(pd));
  }
}

TYPED_TEST(ControlPidClosedLoop, TheStepBoundsRejectBadGains) {
  using T = TypeParam;
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    PidGains<T> no_damping = test::worm_test_gains<T>();  // kd = 0, kp doubled
    no_damping.kd = 0;
    no_damping.kp = 400;
    const StepMetrics a = step_response<T>(no_damping, dt, 2.0);
    EXPECT_GT(a.overshoot, 0.10);  // 15 % at 1 kHz, 18 % at 100 Hz
    EXPECT_FALSE(meets_bounds(a));
    PidGains<T> sluggish = test::worm_test_pd_gains<T>();
    sluggish.kp = 60;
    EXPECT_FALSE(meets_bounds(step_response<T>(sluggish, dt)));  // about 0.7 s
    PidGains<T> too_much_integral = test::worm_test_gains<T>();
    too_much_integral.ki = 1000;
    EXPECT_FALSE(meets_bounds(step_response<T>(too_much_integral, dt, 2.0)));
  }
}

// Mean |reference - theta| over the last `window_s` of a run, the reference taken at each
// sample's own time (the controller holds it through its period).
double tail_error(const std::vector<Sample>& s, double window_s, const test::Reference& ref) {
  const double t_end = s.back().t_s;
  double sum = 0;
  long n = 0;
  for (const Sample& x : s) {
    if (x.t_s > t_end - window_s) {
      double p = 0, v = 0;
      ref(x.t_s, p, v);
      sum += std::fabs(p - x.theta);
      ++n;
    }
  }
  return sum / static_cast<double>(n);
}

TYPED_TEST(ControlPidClosedLoop, RampTrackingWithFeedForward) {
  using T = TypeParam;
  const double v = 0.5;  // rad/s, below the axis's 1.76 rad/s
  const test::Reference ramp = [v](double t, double& p, double& vel) {
    p = v * t;
    vel = v;
  };
  const double k = test::worm_axis_plant().gain;  // (rad/s)/V
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    // PD: without feed-forward the ramp needs u = v / K from a standing error, and the
    // derivative term's -kd v on top: e = v (1/K + kd) / kp = 49 mrad.
    PidGains<T> g = test::worm_test_pd_gains<T>();
    {
      Pid<T> pid(g);
      MotorPlant plant = test::worm_axis_plant();
      const double e = tail_error(test::run_pid(pid, plant, 2.0, dt, ramp), 0.5, ramp);
      EXPECT_NEAR(e, v * (1 / k + 6) / 200, 1e-3);
    }
    // With kff = 1/K + kd the steady error is gone.
    g.kff = static_cast<T>(1 / k + 6);
    {
      Pid<T> pid(g);
      MotorPlant plant = test::worm_axis_plant();
      EXPECT_LT(tail_error(test::run_pid(pid, plant, 2.0, dt, ramp), 0.5, ramp), 1e-5);
    }
    // PID: the integral removes the ramp error too, but only with its slow time constant
    // kp / ki = 1 s; with the feed-forward only the start-up transient is left for it. Over
    // 2.5 - 3 s: 2.8 mrad without, 0.11 mrad with.
    PidGains<T> gi = test::worm_test_gains<T>();
    double without = 0, with = 0;
    for (int ff = 0; ff < 2; ++ff) {
      gi.kff = ff ? static_cast<T>(1 / k + 6) : T(0);
      Pid<T> pid(gi);
      MotorPlant plant = test::worm_axis_plant();
      (ff ? with : without) = tail_error(test::run_pid(pid, plant, 3.0, dt, ramp), 0.5, ramp);
    }
    EXPECT_LT(with, 2e-4);
    EXPECT_GT(without, 2e-3);
    EXPECT_GT(without, 10 * with);
  }
}

// Largest |theta| after the axis is released, and the final |theta|.
struct Excursion {
  double max_rad;
  double final_rad;
};

// The axis is blocked (an obstacle, a stalled motor) for 2 s with the target 0.5 rad away, so
// the output saturates; then the obstacle is gone and the target is back where the axis is.
// An unprotected integral has summed 200 V/(rad s) * 0.5 rad * 2 s = 200 V meanwhile and
// drives the axis the wrong way until it has unwound.
template <typename T>
Excursion blocked_then_reversed(PidGains<T> g, double dt) {
  Pid<T> pid(g);
  MotorPlant plant = test::worm_axis_plant();
  const auto s = test::run_pid(
      pid, plant, 5.0, dt,
      [](double t, double& p, double& v) {
        p = t < 2 ? 0.5 : 0.0;
        v = 0;
      },
      [](double t, MotorPlant& p) { p.blocked = t < 2; });
  Excursion x{0, std::fabs(s.back().theta)};
  for (const Sample& a : s) {
    if (a.t_s > 2) x.max_rad = std::max(x.max_rad, std::fabs(a.theta));
  }
  return x;
}

TYPED_TEST(ControlPidClosedLoop, NoWindupWhileBlockedThenReversed) {
  using T = TypeParam;
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    PidGains<T> g = test::worm_test_gains<T>();
    for (T kt : {T(0), T(10), T(1000)}) {  // clamping only; with back-calculation; deadbeat
      g.kt_per_s = kt;
      const Excursion x = blocked_then_reversed(g, dt);
      EXPECT_LT(x.max_rad, 1e-3) << "kt " << kt;
      EXPECT_LT(x.final_rad, 1e-4) << "kt " << kt;
    }
    g.unprotected_integrator = true;
    const Excursion bad = blocked_then_reversed(g, dt);
    EXPECT_GT(bad.max_rad, 0.5);  // measured 0.80 rad
  }
}

TYPED_TEST(ControlPidClosedLoop, NoWindupOnASaturatingStep) {
  using T = TypeParam;
  // 1 rad with a 2 V load: 22 V for most of the 0.6 s the move takes at full speed.
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    PidGains<T> g = test::worm_test_gains<T>();
    g.kt_per_s = 10;
    Pid<T> pid(g);
    MotorPlant plant = test::worm_axis_plant();
    plant.u_load = 2;
    StepMetrics m =
        test::step_metrics(test::run_pid(pid, plant, 6.0, dt, test::constant(1.0)), 0, 1.0);
    EXPECT_LT(m.overshoot, 0.01);  // measured 0.17 %
    EXPECT_LT(m.settling_s, 1.0);  // measured 0.76 s; the move alone takes 0.6 s
    g.unprotected_integrator = true;
    Pid<T> bad(g);
    plant = test::worm_axis_plant();
    plant.u_load = 2;
    m = test::step_metrics(test::run_pid(bad, plant, 6.0, dt, test::constant(1.0)), 0, 1.0);
    EXPECT_GT(m.overshoot, 0.2);  // measured 34 %
  }
}

TYPED_TEST(ControlPidClosedLoop, RateLimitHoldsInTheLoop) {
  using T = TypeParam;
  for (double dt : k_rates_s) {
    SCOPED_TRACE(dt);
    PidGains<T> g = test::worm_test_gains<T>();
    g.rate_limit_per_s = 100;  // V/s: 0 to 22 V in 0.22 s
    Pid<T> pid(g);
    MotorPlant plant = test::worm_axis_plant();
    const auto s = test::run_pid(pid, plant, 2.0, dt, test::constant(0.5));
    double worst = 0;
    for (std::size_t i = 1; i < s.size(); ++i)
      worst = std::max(worst, std::fabs(s[i].u - s[i - 1].u));
    EXPECT_LE(worst, 100 * dt * (1 + 1e-5));
    EXPECT_NEAR(s.back().theta, 0.5, 1e-3);
  }
}

}  // namespace
}  // namespace tendril::control
