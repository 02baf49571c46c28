// LingXtend drive units (lingxtend_units.hpp, lingxtend_bus.hpp): the scale factors from the
// drive train, rounding half away from zero against std::round (float and double, including
// the float cases where x + 0.5 rounds wrongly), saturation, NaN and infinity.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>

#include "support/sweep.hpp"
#include "tendril/canopen/lingxtend_units.hpp"

namespace tendril::canopen::lingxtend_bus {
namespace {

constexpr u8 k_slider = 0;
constexpr u8 k_joint = 2;

TEST(LingxtendUnits, ScaleFactorsFollowFromTheDriveTrain) {
  // 131072 counts per 40 mm of belt.
  EXPECT_DOUBLE_EQ(counts_per_unit(k_slider), 3276800.0);
  EXPECT_DOUBLE_EQ(counts_per_unit(1), 3276800.0);
  // 131072 x 50 counts per joint turn.
  EXPECT_NEAR(counts_per_unit(k_joint), 6553600.0 / (2 * M_PI), 1e-6);
  EXPECT_EQ(counts_per_unit(5), counts_per_unit(k_joint));
  EXPECT_EQ(to_counts<double>(k_slider, 0.001), 3277);   // 1 mm = 3276.8 counts
  EXPECT_EQ(to_counts<double>(k_slider, -0.001), -3277);
  EXPECT_EQ(to_counts<double>(k_joint, M_PI), 3276800);  // half a joint turn
  EXPECT_EQ(to_counts<float>(k_joint, static_cast<float>(M_PI)), 3276800);
  EXPECT_NEAR(from_counts<double>(k_slider, 3276800), 1.0, 1e-15);
  EXPECT_NEAR(from_counts<double>(k_joint, 6553600), 2 * M_PI, 1e-12);
}

TEST(LingxtendUnits, RoundsHalfAwayFromZero) {
  using detail::round_saturate;
  const i32 lo = k_i32_min, hi = k_i32_max;
  EXPECT_EQ(round_saturate<double>(2.5, lo, hi), 3);
  EXPECT_EQ(round_saturate<double>(-2.5, lo, hi), -3);
  EXPECT_EQ(round_saturate<double>(2.4999999, lo, hi), 2);
  EXPECT_EQ(round_saturate<double>(-0.5, lo, hi), -1);
  EXPECT_EQ(round_saturate<double>(0.49999999999999994, lo, hi), 0);
  EXPECT_EQ(round_saturate<double>(-0.49999999999999994, lo, hi), 0);
  EXPECT_EQ(round_saturate<float>(0.49999997f, lo, hi), 0);  // 0.49999997f + 0.5f == 1.0f
  // Above 2^23 every float is an integer; adding 0.5 would round an odd one to the next even.
  EXPECT_EQ(round_saturate<float>(8388609.0f, lo, hi), 8388609);
  EXPECT_EQ(round_saturate<float>(-8388609.0f, lo, hi), -8388609);
  EXPECT_EQ(round_saturate<float>(16777215.0f, lo, hi), 16777215);
  EXPECT_EQ(round_saturate<float>(4194304.5f, lo, hi), 4194305);
}

TEST(LingxtendUnits, SaturatesAtTheIntegerRangeAndMapsNanToZero) {
  using detail::round_saturate;
  const i32 lo = k_i32_min, hi = k_i32_max;
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(round_saturate<double>(2147483647.4, lo, hi), hi);
  EXPECT_EQ(round_saturate<double>(2147483647.5, lo, hi), hi);
  EXPECT_EQ(round_saturate<double>(2147483648.0, lo, hi), hi);
  EXPECT_EQ(round_saturate<double>(2147483646.5, lo, hi), hi);
  EXPECT_EQ(round_saturate<double>(2147483646.4, lo, hi), hi - 1);
  EXPECT_EQ(round_saturate<double>(-2147483648.4, lo, hi), lo);
  EXPECT_EQ(round_saturate<double>(-2147483648.5, lo, hi), lo);
  EXPECT_EQ(round_saturate<double>(-2147483649.0, lo, hi), lo);
  EXPECT_EQ(round_saturate<double>(-2147483647.4, lo, hi), lo + 1);
  EXPECT_EQ(round_saturate<float>(2147483648.0f, lo, hi), hi);
  EXPECT_EQ(round_saturate<float>(2147483520.0f, lo, hi), 2147483520);  // largest float < 2^31
  EXPECT_EQ(round_saturate<float>(-2147483648.0f, lo, hi), lo);
  EXPECT_EQ(round_saturate<double>(32767.5, k_i16_min, k_i16_max), k_i16_max);
  EXPECT_EQ(round_saturate<double>(-32768.6, k_i16_min, k_i16_max), k_i16_min);
  EXPECT_EQ(round_saturate<double>(32766.5, k_i16_min, k_i16_max), 32767);

  EXPECT_EQ(to_counts<double>(k_slider, 1e6), hi);  // a kilometre of rail
  EXPECT_EQ(to_counts<double>(k_slider, -1e6), lo);
  EXPECT_EQ(to_counts<double>(k_joint, inf), hi);
  EXPECT_EQ(to_counts<double>(k_joint, -inf), lo);
  EXPECT_EQ(to_counts<double>(k_joint, std::nan("")), 0);
  EXPECT_EQ(to_counts<float>(k_slider, std::numeric_limits<float>::infinity()), hi);
  EXPECT_EQ(to_counts<float>(k_slider, std::nanf("")), 0);
  EXPECT_EQ(to_counts<float>(k_slider, 1e30f), hi);  // overflows float to inf in the product
}

TEST(LingxtendUnits, RoundingMatchesStdRoundOverEveryMagnitude) {
  std::mt19937_64 rng(test::sweep_seed());
  std::uniform_real_distribution<double> exponent(-3.0, 9.6);
  std::uniform_int_distribution<int> halves(0, 3);
  for (long n = 0; n < test::sweep_count(200000); ++n) {
    double x = std::pow(10.0, exponent(rng)) * (rng() & 1 ? 1 : -1);
    // Every fourth value an exact half, the case rounding gets wrong most easily.
    if (halves(rng) == 0) x = std::floor(x) + 0.5;
    const double want_d = std::fmax(-2147483648.0, std::fmin(2147483647.0, std::round(x)));
    ASSERT_EQ(detail::round_saturate<double>(x, k_i32_min, k_i32_max), static_cast<i32>(want_d))
        << std::setprecision(17) << x;
    const float xf = static_cast<float>(x);
    const double want_f =
        std::fmax(-2147483648.0, std::fmin(2147483647.0, static_cast<double>(std::round(xf))));
    ASSERT_EQ(detail::round_saturate<float>(xf, k_i32_min, k_i32_max), static_cast<i32>(want_f))
        << std::setprecision(9) << xf;
  }
}

TEST(LingxtendUnits, PositionsRoundTripWithinHalfACount) {
  std::mt19937_64 rng(test::sweep_seed() + 1);
  std::uniform_real_distribution<double> slider(-1.3, 1.3), joint(-7.0, 7.0);
  for (long n = 0; n < test::sweep_count(100000); ++n) {
    const double s = slider(rng), q = joint(rng);
    EXPECT_LE(std::fabs(from_counts<double>(k_slider, to_counts<double>(k_slider, s)) - s),
              0.5 / counts_per_unit(k_slider) + 1e-15);
    EXPECT_LE(std::fabs(from_counts<double>(k_joint, to_counts<double>(k_joint, q)) - q),
              0.5 / counts_per_unit(k_joint) + 1e-15);
  }
}

TEST(LingxtendUnits, TorqueAndCurrentPerMille) {
  EXPECT_EQ(to_torque_per_mille<double>(k_slider, 100.0), 500);   // of 200 N
  EXPECT_EQ(to_torque_per_mille<double>(k_joint, 20.0), 1000);    // of 20 N m
  EXPECT_EQ(to_torque_per_mille<double>(k_joint, -0.03), -2);     // -1.5 per mille
  EXPECT_EQ(to_torque_per_mille<double>(k_joint, 1000.0), 32767); // 50 000 per mille
  EXPECT_EQ(to_torque_per_mille<double>(k_joint, -1e9), -32768);
  EXPECT_EQ(to_torque_per_mille<float>(k_slider, std::nanf("")), 0);
  EXPECT_DOUBLE_EQ(torque_from_per_mille<double>(k_joint, 500), 10.0);
  EXPECT_DOUBLE_EQ(torque_from_per_mille<double>(k_slider, -250), -50.0);
  EXPECT_EQ(to_current_per_mille<double>(2.5), 500);  // of 5 A
  EXPECT_EQ(to_current_per_mille<double>(1e6), 32767);
  EXPECT_DOUBLE_EQ(current_from_per_mille<double>(1000), 5.0);
  EXPECT_DOUBLE_EQ(current_from_per_mille<double>(-32768), -163.84);
}

TEST(LingxtendUnits, ServoModesAndTheirCia402Codes) {
  using controller::ServoMode;
  EXPECT_EQ(mode_of(ServoMode::Position), cia402::Mode::CyclicSyncPosition);
  EXPECT_EQ(mode_of(ServoMode::Velocity), cia402::Mode::CyclicSyncVelocity);
  EXPECT_EQ(mode_of(ServoMode::Torque), cia402::Mode::CyclicSyncTorque);
  for (ServoMode m : {ServoMode::Position, ServoMode::Velocity, ServoMode::Torque}) {
    ServoMode back = ServoMode::Torque;
    ASSERT_TRUE(servo_mode_of(static_cast<i8>(mode_of(m)), back));
    EXPECT_EQ(back, m);
  }
  ServoMode untouched = ServoMode::Velocity;
  for (int code : {0, 1, 3, 6, 7, 11, -1})
    EXPECT_FALSE(servo_mode_of(static_cast<i8>(code), untouched)) << code;
  EXPECT_EQ(untouched, ServoMode::Velocity);
}

}  // namespace
}  // namespace tendril::canopen::lingxtend_bus
