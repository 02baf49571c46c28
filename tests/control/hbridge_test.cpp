// From a motor voltage to the L298N's duty and direction: the numbers of hbridge.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control_testing.hpp"
#include "tendril/control/hbridge.hpp"

namespace tendril::control {
namespace {

template <typename T>
class ControlHBridge : public ::testing::Test {};
TYPED_TEST_SUITE(ControlHBridge, test::Scalars);

TYPED_TEST(ControlHBridge, VoltageDropCompensation) {
  using T = TypeParam;
  HBridgeParams<T> p = l298n_worm_arm_params<T>();  // 24 V, 2 V drop, top 799
  EXPECT_EQ(max_motor_voltage(p), T(22));
  // 5.5 V across the motor needs 5.5 / 22 = 25 % duty: 199.75 -> 200 counts.
  HBridgeResult r = hbridge_command(p, T(5.5));
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.command.duty, 200);
  EXPECT_TRUE(r.command.forward);
  EXPECT_FALSE(r.command.brake);
  EXPECT_FALSE(r.saturated);
  // Ignoring the drop would give 5.5 / 24 * 799 = 183 counts, 5.04 V at the motor.
  p.drop_v = 0;
  EXPECT_EQ(hbridge_command(p, T(5.5)).command.duty, 183);
  // At 490 Hz (top 255) with the drop: 11 V is half, 127.5 -> 128.
  p = l298n_worm_arm_params<T>();
  p.pwm_top = k_pwm_top_arduino_490hz;
  EXPECT_EQ(hbridge_command(p, T(11)).command.duty, 128);
  EXPECT_EQ(hbridge_command(p, T(22)).command.duty, 255);
}

TYPED_TEST(ControlHBridge, SignGivesTheDirection) {
  using T = TypeParam;
  HBridgeParams<T> p = l298n_worm_arm_params<T>();
  const HBridgeResult fwd = hbridge_command(p, T(11));
  const HBridgeResult rev = hbridge_command(p, T(-11));
  EXPECT_TRUE(fwd.command.forward);
  EXPECT_FALSE(rev.command.forward);
  EXPECT_EQ(fwd.command.duty, rev.command.duty);
  EXPECT_EQ(fwd.command.duty, 400);  // 399.5 rounds up
  p.reversed = true;                 // a motor wired the other way round
  EXPECT_FALSE(hbridge_command(p, T(11)).command.forward);
  EXPECT_TRUE(hbridge_command(p, T(-11)).command.forward);
  EXPECT_NEAR(motor_voltage(p, hbridge_command(p, T(-11)).command), -11, 0.02);
}

TYPED_TEST(ControlHBridge, SaturatesAtTop) {
  using T = TypeParam;
  const HBridgeParams<T> p = l298n_worm_arm_params<T>();
  for (T v : {T(22), T(22.01), T(24), T(1e6), T(-30)}) {
    const HBridgeResult r = hbridge_command(p, v);
    EXPECT_EQ(r.command.duty, 799) << v;
    EXPECT_EQ(r.saturated, std::fabs(v) > 22) << v;
  }
  EXPECT_EQ(hbridge_command(p, T(21.99)).command.duty, 799);  // 798.6 rounds to top
  EXPECT_EQ(hbridge_command(p, T(21.9)).command.duty, 795);
}

TYPED_TEST(ControlHBridge, DeadbandAndMinimumDuty) {
  using T = TypeParam;
  HBridgeParams<T> p = l298n_worm_arm_params<T>();  // deadband 0.1 V, min duty 40, brake
  for (T v : {T(0), T(0.05), T(-0.099)}) {
    const HBridgeResult r = hbridge_command(p, v);
    EXPECT_TRUE(r.command.brake) << v;
    EXPECT_EQ(r.command.duty, 799) << v;  // ENABLE high with IN1 = IN2: full brake
  }
  // 0.5 V would be 18 counts, too little to turn the motor: raised to 40.
  EXPECT_EQ(hbridge_command(p, T(0.5)).command.duty, 40);
  EXPECT_EQ(hbridge_command(p, T(-0.1)).command.duty, 40);
  EXPECT_FALSE(hbridge_command(p, T(-0.1)).command.brake);
  EXPECT_EQ(hbridge_command(p, T(1.5)).command.duty, 54);  // above the floor: exact mapping
  p.brake_when_idle = false;
  const HBridgeResult coast = hbridge_command(p, T(0.05));
  EXPECT_FALSE(coast.command.brake);
  EXPECT_EQ(coast.command.duty, 0);
  // With no deadband, exactly 0 V is still idle, not min_duty.
  p.deadband_v = 0;
  EXPECT_EQ(hbridge_command(p, T(0)).command.duty, 0);
  EXPECT_EQ(hbridge_command(p, T(1e-6)).command.duty, 40);
}

TYPED_TEST(ControlHBridge, RefusesNonFiniteRequestsAndBadParams) {
  using T = TypeParam;
  HBridgeParams<T> p = l298n_worm_arm_params<T>();
  const HBridgeResult r = hbridge_command(p, std::numeric_limits<T>::quiet_NaN());
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_TRUE(r.command.brake);
  p.drop_v = 24;  // nothing left for the motor
  EXPECT_FALSE(valid(p));
  EXPECT_EQ(hbridge_command(p, T(5)).status, Status::InvalidArgument);
  p = l298n_worm_arm_params<T>();
  p.min_duty = 800;
  EXPECT_FALSE(valid(p));
  p = l298n_worm_arm_params<T>();
  p.pwm_top = 0;
  EXPECT_FALSE(valid(p));
}

TYPED_TEST(ControlHBridge, MotorVoltageInvertsTheMapping) {
  using T = TypeParam;
  const HBridgeParams<T> p = l298n_worm_arm_params<T>();
  for (int mv = 1500; mv <= 22000; mv += 250) {  // above min_duty (1.1 V)
    const T v = static_cast<T>(mv) / 1000;
    // Within half a count: 22 V / 799 / 2 = 14 mV.
    EXPECT_NEAR(motor_voltage(p, hbridge_command(p, v).command), v, 0.0138 + test::tol<T>(22));
    EXPECT_NEAR(motor_voltage(p, hbridge_command(p, -v).command), -v, 0.0138 + test::tol<T>(22));
  }
}

}  // namespace
}  // namespace tendril::control
