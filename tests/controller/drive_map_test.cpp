// The output stage's drive map (controller/drive_map.hpp): its precomputed constants give the
// two current regimes as derived from the physics (slopes s1, s2 over a PWM period), and the
// duty it asks for gives back the voltage that was requested.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tendril/controller/drive_map.hpp"

namespace tendril::controller {
namespace {

// The mean current written the long way (docs of drive_map.hpp): continuous and
// discontinuous regimes from the rise and fall slopes, the larger of the two.
double oracle_current(const DriveModel<double>& m, double d, int dir, double emf) {
  if (!(d > 0) || dir == 0) return 0;
  d = std::min(d, 1.0);
  const double e = dir > 0 ? emf : -emf;
  const double vdrv = m.supply_v - m.drive_drop_v;
  if (!(vdrv > e)) return 0;
  double i = (d * vdrv - (1 - d) * m.return_v - e) / (m.motor_r_ohm + d * m.drive_r_ohm);
  if (d < 1 && m.return_v + e > 0) {
    const double s1 = (vdrv - e) / m.motor_l_h, s2 = (m.return_v + e) / m.motor_l_h;
    const double ton = d * m.pwm_period_s;
    i = std::max(i, s1 * ton * ton * (1 + s1 / s2) / (2 * m.pwm_period_s));
  }
  i = std::max(i, 0.0);
  return dir > 0 ? i : -i;
}

TEST(DriveMap, MeanCurrentIsTheLargerRegimeInDoubleAndFloat) {
  const DriveModel<double> md = l298n_fast_decay(24.0, 6.07);
  const DriveModel<float> mf = l298n_fast_decay(24.0f, 6.07f);
  const DriveMap<double> kd = make_drive_map(md);
  const DriveMap<float> kf = make_drive_map(mf);
  int discontinuous = 0, continuous = 0;
  for (int a = 0; a <= 100; ++a) {
    const double d = a / 100.0;
    for (int b = -20; b <= 20; ++b) {
      const double emf = b * 0.75;
      for (int dir : {-1, 1}) {
        const double want = oracle_current(md, d, dir, emf);
        EXPECT_NEAR(mean_current(kd, d, static_cast<i8>(dir), emf), want, 1e-12 + 1e-12 * std::fabs(want))
            << d << " " << dir << " " << emf;
        EXPECT_NEAR(mean_current(kf, static_cast<float>(d), static_cast<i8>(dir), static_cast<float>(emf)),
                    want, 2e-5 + 2e-5 * std::fabs(want))
            << d << " " << dir << " " << emf;
        const double e = dir > 0 ? emf : -emf;
        const double cont = (d * 22.6 - (1 - d) * 25.8 - e) / (6.07 + d * 1.65);
        if (want != 0) (std::fabs(std::fabs(want) - cont) < 1e-9 ? continuous : discontinuous)++;
      }
    }
  }
  EXPECT_GT(continuous, 100);  // both regimes are swept
  EXPECT_GT(discontinuous, 100);
}

TEST(DriveMap, TheDutyForAVoltageGivesThatVoltageBack) {
  const DriveMap<double> k = make_drive_map(l298n_fast_decay(24.0, 6.07));
  int checked = 0;
  for (int a = -40; a <= 40; ++a) {
    const double volts = a * 0.5;
    for (int b = -10; b <= 10; ++b) {
      const double emf = b * 1.0;
      const DriveCommand<double> c = drive_for_voltage(k, volts, emf, 0.002);
      if (c.dir == 0) {
        EXPECT_LE(std::fabs(volts - emf) / 6.07, 0.002 + 1e-12) << volts << " " << emf;
        continue;
      }
      EXPECT_EQ(c.dir, volts > emf ? 1 : -1);
      if (c.duty >= 1) continue;  // saturated: the most the bridge can do
      EXPECT_NEAR(mean_voltage(k, c.duty, c.dir, emf), volts, 1e-9) << volts << " " << emf;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  // The DriveModel overloads are the same map.
  const DriveModel<double> m = l298n_fast_decay(24.0, 6.07);
  EXPECT_EQ(mean_voltage(m, 0.7, 1, 3.0), mean_voltage(k, 0.7, 1, 3.0));
  EXPECT_EQ(drive_for_voltage(m, 5.0, 1.0, 0.002).duty, drive_for_voltage(k, 5.0, 1.0, 0.002).duty);
}

// The controller takes the request for the voltage a command applies below full duty: the
// duty's rounding to the 20 kHz PWM's counts moves that voltage by under 0.03 V.
TEST(DriveMap, RoundingTheDutyToCountsMovesTheVoltageByUnder30mV) {
  const DriveMap<double> k = make_drive_map(l298n_fast_decay(24.0, 6.07));
  const u16 top = control::k_pwm_top_20khz;
  double worst = 0;
  for (int a = -400; a <= 400; ++a) {
    const double volts = a * 0.05;
    for (int b = -20; b <= 20; ++b) {
      const double emf = b * 0.5;
      const DriveCommand<double> c = drive_for_voltage(k, volts, emf, 0.002);
      if (c.dir == 0 || !(c.duty < 1)) continue;
      const control::HBridgeCommand cmd = bridge_command(c, top, false);
      if (cmd.duty == 0) continue;
      const DriveCommand<double> back = from_bridge_command<double>(cmd, top, false);
      EXPECT_EQ(back.dir, c.dir);
      worst = std::max(worst, std::fabs(mean_voltage(k, back.duty, back.dir, emf) - volts));
    }
  }
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(worst, 0.005);  // the rounding is there to be seen
}

}  // namespace
}  // namespace tendril::controller
