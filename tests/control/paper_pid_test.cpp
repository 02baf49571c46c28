// The worm-drive paper's PID (section 7.9) as transcribed in paper_pid.hpp: what its three
// flaws do, so that docs/control.md's claims are checked.
#include <gtest/gtest.h>

#include <cmath>

#include "control_testing.hpp"
#include "tendril/control/paper_pid.hpp"

namespace tendril::control {
namespace {

template <typename T>
class ControlPaperPid : public ::testing::Test {};
TYPED_TEST_SUITE(ControlPaperPid, test::Scalars);

TYPED_TEST(ControlPaperPid, PdAtOneHundredHertzTracksAStep) {
  using T = TypeParam;
  // The baseline works with the sign corrected: the paper's PD at 100 Hz, its output clamped
  // to the bridge's 22 V here as the L298N would.
  PaperPid<T> pd(T(200), T(0), T(6));
  const double h = static_cast<double>(paper_loop_period_s<T>());
  test::MotorPlant plant = test::worm_axis_plant();
  const auto s =
      test::simulate(plant, 2.0, h, test::constant(0.1), [&](double, double r, double y, double) {
        const double u = static_cast<double>(pd.step(T(r), T(y), T(h)));
        return std::fmax(-22.0, std::fmin(22.0, u));
      });
  EXPECT_NEAR(s.back().theta, 0.1, 1e-4);
}

TYPED_TEST(ControlPaperPid, PrintedErrorSignIsPositiveFeedback) {
  using T = TypeParam;
  // e = theta_M - Phi with positive gains drives a positive-forward motor away from the
  // target: the axis runs to the end of the simulated 0.5 s at full voltage.
  PaperPid<T> pd(T(200), T(0), T(6));
  test::MotorPlant plant = test::worm_axis_plant();
  const auto s = test::simulate(
      plant, 0.5, 0.01, test::constant(0.1), [&](double, double r, double y, double) {
        const double u = -static_cast<double>(pd.step(T(r), T(y), T(0.01)));
        return std::fmax(-22.0, std::fmin(22.0, u));
      });
  EXPECT_LT(s.back().theta, -0.5);
}

TYPED_TEST(ControlPaperPid, IntegralWithoutTheTimeStepScalesWithTheLoopRate) {
  using T = TypeParam;
  // A constant error of 0.01 rad for 1 s: the sum is 0.01 * cycles, not 0.01 * 1 s.
  for (double h : {0.01, 0.001}) {
    PaperPid<T> pi(T(0), T(1), T(0));
    T u = 0;
    const long n = std::lround(1.0 / h);
    for (long k = 0; k < n; ++k) u = pi.step(T(0.01), T(0), T(h));
    EXPECT_NEAR(static_cast<double>(u), 0.01 * static_cast<double>(n), test::tol<T>(10) * 10);
  }
}

TYPED_TEST(ControlPaperPid, RefusesABadTimeStep) {
  using T = TypeParam;
  PaperPid<T> pd(T(1), T(0), T(1));
  const T u = pd.step(T(1), T(0), T(0.01));
  EXPECT_EQ(pd.step(T(2), T(0), T(0)), u);
  EXPECT_EQ(pd.last_status(), Status::InvalidArgument);
}

}  // namespace
}  // namespace tendril::control
