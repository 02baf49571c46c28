// The worm-arm controller's safety monitors, each triggered by a fault injected into the fake
// plant: every one ends with the outputs off, the alarm latched and announced with its code
// and detail (joint or motor, value, limit), and motion refused until clear.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "fake_arm.hpp"

namespace tendril::controller {
namespace {

using protocol::State;
using protocol::Verb;

template <typename T>
class ControllerMonitor : public ::testing::Test {};
TYPED_TEST_SUITE(ControllerMonitor, test::Scalars);

// The alarm is latched with `code`, the outputs are off and the last event announced it.
template <typename T>
void expect_alarm(test::Rig<T>& rig, Status code) {
  EXPECT_EQ(rig.ctl.state(), State::Alarm);
  EXPECT_EQ(rig.ctl.status().fault, code);
  EXPECT_FALSE(rig.hal.enabled);
  ASSERT_FALSE(rig.events.empty());
  EXPECT_EQ(rig.events.back().kind, protocol::EventKind::AlarmRaised);
  EXPECT_EQ(rig.events.back().status, code);
  const auto r = rig.send(Verb::Move, {475, 0, 600});
  EXPECT_EQ(r.status, Status::AlarmLatched);
  EXPECT_EQ(r.detail.value, T(status_code(code)));
  rig.run(0.05);
  EXPECT_FALSE(rig.hal.enabled);  // stays off
}

template <typename T>
bool alarmed(const test::Rig<T>& rig) {
  return rig.ctl.state() == State::Alarm;
}

// The other monitors out of the way, so that the one under test is the one that trips.
template <typename T>
void isolate(test::Rig<T>& rig) {
  ASSERT_EQ(rig.set("follow_err_deg", 90).status, Status::Ok);
  ASSERT_EQ(rig.set("collision_v", 44).status, Status::Ok);
  ASSERT_EQ(rig.set("stall_ms", 5000).status, Status::Ok);
}

TYPED_TEST(ControllerMonitor, SoftLimitWhileJoggingPastTheRange) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.set("j1_max_deg", 10).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Jog, {50}, 1, +1).status, Status::Ok);
  ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 2));
  expect_alarm(rig, Status::SoftLimit);
  const auto d = rig.ctl.status().fault_detail;
  EXPECT_EQ(d.index, 1);
  EXPECT_GT(d.value, 11);  // past 10 deg + the 1 deg margin
  EXPECT_LT(d.value, 11.2);
  EXPECT_NEAR(d.limit, 10, 1e-3);
  // Clear once the motor has coasted to rest; jogging back inside is allowed.
  rig.run(0.5);
  EXPECT_EQ(rig.send(Verb::Clear).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Idle);
  ASSERT_EQ(rig.send(Verb::Jog, {30}, 1, -1).status, Status::Ok);
  rig.run(0.3);
  EXPECT_EQ(rig.ctl.state(), State::Jogging);
  EXPECT_EQ(rig.send(Verb::Stop).status, Status::Ok);
}

TYPED_TEST(ControllerMonitor, SoftLimitWhenSomethingPushesAHeldJointOut) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  isolate(rig);
  ASSERT_EQ(rig.set("j1_max_deg", 10).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Point, {1}, 0).status, Status::Ok);  // holding at the canonical pose
  rig.run(0.2);
  rig.hal.axis[0].forced = true;
  rig.hal.axis[0].forced_omega = 0.3;  // rad/s, against the controller
  ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 2));
  expect_alarm(rig, Status::SoftLimit);
  EXPECT_EQ(rig.ctl.status().fault_detail.index, 1);
  EXPECT_NEAR(rig.ctl.status().fault_detail.value, 11, 0.05);
}

TYPED_TEST(ControllerMonitor, SpeedLimitOnAnAxisAndAtTheEndpoint) {
  {
    test::Rig<TypeParam> rig;
    rig.calibrated();
    isolate(rig);
    ASSERT_EQ(rig.send(Verb::Point, {1}, 0).status, Status::Ok);
    rig.run(0.2);
    rig.hal.axis[1].forced = true;
    rig.hal.axis[1].forced_omega = 2.2;  // past the motors' 1.759 rad/s + 10 %
    ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 1));
    expect_alarm(rig, Status::SpeedLimit);
    const auto d = rig.ctl.status().fault_detail;
    EXPECT_EQ(d.index, 2);
    EXPECT_NEAR(d.value, 2.2 * 180 / M_PI, 2.0);  // deg/s, one count's worth of rounding
    EXPECT_NEAR(d.limit, 1.7593 * 180 / M_PI, 0.05);
  }
  {
    test::Rig<TypeParam> rig;
    rig.calibrated();
    isolate(rig);
    ASSERT_EQ(rig.set("max_speed_mm_s", 100).status, Status::Ok);
    ASSERT_EQ(rig.send(Verb::Point, {1}, 0).status, Status::Ok);
    rig.run(0.2);
    rig.hal.axis[0].forced = true;
    rig.hal.axis[0].forced_omega = 0.5;  // the base turning: 0.476 m x 0.5 rad/s = 238 mm/s
    ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 1));
    expect_alarm(rig, Status::SpeedLimit);
    const auto d = rig.ctl.status().fault_detail;
    EXPECT_EQ(d.index, 0);
    EXPECT_NEAR(d.value, 238, 10);
    EXPECT_NEAR(d.limit, 100, 1e-3);
  }
}

TYPED_TEST(ControllerMonitor, FollowingErrorWhenAnAxisIsHeldBack) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.set("collision_v", 44).status, Status::Ok);
  ASSERT_EQ(rig.set("stall_ms", 5000).status, Status::Ok);
  ASSERT_EQ(rig.send(Verb::Move, {475, 0, 450, 200}).status, Status::Ok);
  rig.run(0.3);
  rig.hal.axis[1].blocked = true;
  ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 2));
  expect_alarm(rig, Status::FollowingError);
  const auto d = rig.ctl.status().fault_detail;
  EXPECT_EQ(d.index, 2);
  EXPECT_GT(std::fabs(double(d.value)), 5);
  EXPECT_LT(std::fabs(double(d.value)), 5.2);
  EXPECT_NEAR(d.limit, 5, 1e-3);
}

TYPED_TEST(ControllerMonitor, StallWhenADrivenMotorDoesNotTurn) {
  {  // position control
    test::Rig<TypeParam> rig;
    rig.calibrated();
    isolate(rig);
    ASSERT_EQ(rig.set("stall_ms", 250).status, Status::Ok);
    rig.hal.axis[0].blocked = true;
    ASSERT_EQ(rig.send(Verb::Move, {475, 100, 600, 200}).status, Status::Ok);
    ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 3));
    expect_alarm(rig, Status::Stall);
    const auto d = rig.ctl.status().fault_detail;
    EXPECT_EQ(d.index, 1);
    EXPECT_GE(d.value, 50);
    EXPECT_NEAR(d.limit, 50, 1e-3);
  }
  {  // jogging
    test::Rig<TypeParam> rig;
    rig.calibrated();
    rig.hal.axis[2].blocked = true;
    ASSERT_EQ(rig.send(Verb::Jog, {80}, 3, -1).status, Status::Ok);
    rig.run(0.2);
    EXPECT_EQ(rig.ctl.state(), State::Jogging);  // not yet: 250 ms
    ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 1));
    expect_alarm(rig, Status::Stall);
    EXPECT_EQ(rig.ctl.status().fault_detail.index, 3);
    EXPECT_NEAR(rig.ctl.status().fault_detail.value, 80, 0.5);
  }
}

// A contact during the stored XY circle: the axes are stopped by an obstacle `after_s` into
// the tracking phase. Returns the time from contact to alarm (s).
template <typename T>
double contact_during_circle(test::Rig<T>& rig, double after_s, std::initializer_list<int> axes) {
  EXPECT_EQ(rig.send(Verb::Run, {}, static_cast<u8>(protocol::RunShape::CircleXy)).status,
            Status::Ok);
  EXPECT_TRUE(rig.run_until([&] { return rig.ctl.state() == State::Tracking; }, 3));
  rig.run(after_s);
  EXPECT_EQ(rig.ctl.state(), State::Tracking);
  for (int i : axes) rig.hal.axis[i].blocked = true;
  const std::uint32_t t0 = rig.now;
  EXPECT_TRUE(rig.run_until([&] { return alarmed(rig); }, 1));
  return (rig.now - t0) * 1e-6;
}

TYPED_TEST(ControllerMonitor, CollisionDetectedWithinTwentyMilliseconds) {
  for (double after : {0.3, 0.8, 1.4}) {
    test::Rig<TypeParam> rig;
    rig.calibrated();
    const double latency = contact_during_circle(rig, after, {0, 1, 2});
    expect_alarm(rig, Status::Collision);
    EXPECT_LE(latency, 0.020) << "contact " << after << " s into the circle";
    const auto d = rig.ctl.status().fault_detail;
    EXPECT_GE(d.index, 1);
    EXPECT_GT(std::fabs(double(d.value)), 5);
    EXPECT_NEAR(d.limit, 5, 1e-3);
  }
  {  // one axis held
    test::Rig<TypeParam> rig;
    rig.calibrated();
    const double latency = contact_during_circle(rig, 0.8, {1});
    expect_alarm(rig, Status::Collision);
    EXPECT_EQ(rig.ctl.status().fault_detail.index, 2);
    EXPECT_LE(latency, 0.020);
  }
}

TYPED_TEST(ControllerMonitor, CollisionFromTheMeasuredCurrent) {
  test::Rig<TypeParam> rig;
  rig.hal.current_fitted = true;
  rig.calibrated();
  ASSERT_EQ(rig.set("current_sense", 1).status, Status::Ok);
  ASSERT_EQ(rig.set("motor_r_ohm", 4.4).status, Status::Ok);
  const double latency = contact_during_circle(rig, 0.8, {0, 1, 2});
  expect_alarm(rig, Status::Collision);
  EXPECT_LE(latency, 0.020);
}

TYPED_TEST(ControllerMonitor, CollisionNeverTripsOnTheStoredShapesAtEitherRate) {
  for (double hz : {100.0, 1000.0}) {
    for (auto shape :
         {protocol::RunShape::CircleXy, protocol::RunShape::CircleYz, protocol::RunShape::Square}) {
      test::Rig<TypeParam> rig;
      rig.calibrated();
      ASSERT_EQ(rig.set("loop_hz", hz).status, Status::Ok);
      ASSERT_EQ(rig.send(Verb::Run, {}, static_cast<u8>(shape)).status, Status::Ok);
      double peak = 0;
      ASSERT_TRUE(rig.run_until(
          [&] {
            for (int i = 0; i < 3; ++i)
              peak = std::max(peak, std::fabs(double(rig.ctl.collision_residual_v(i))));
            return rig.idle() || alarmed(rig);
          },
          10));
      EXPECT_EQ(rig.ctl.status().fault, Status::Ok) << hz << " Hz, shape " << int(shape);
      EXPECT_LT(peak, 2.5) << hz << " Hz, shape " << int(shape);  // half the threshold
    }
  }
}

TYPED_TEST(ControllerMonitor, LinkTimeoutStopsAMoveThenLatches) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 100, 600, 20}).status, Status::Ok);  // 5 s long
  rig.host_alive = false;
  rig.run(0.9);
  EXPECT_EQ(rig.ctl.state(), State::Moving);
  ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 2));
  expect_alarm(rig, Status::LinkTimeout);
  const auto d = rig.ctl.status().fault_detail;
  EXPECT_GE(d.value, 1000);
  EXPECT_NEAR(d.limit, 1000, 1e-3);
  EXPECT_LT(rig.true_endpoint()[1], 0.05);  // stopped well short of the target
  EXPECT_EQ(rig.count(protocol::EventKind::MotionComplete), 0);
}

TYPED_TEST(ControllerMonitor, LinkTimeoutStopsAJogAtOnceAndCanBeTurnedOff) {
  {
    test::Rig<TypeParam> rig;
    rig.calibrated();
    ASSERT_EQ(rig.send(Verb::Jog, {20}, 1, +1).status, Status::Ok);
    rig.host_alive = false;
    ASSERT_TRUE(rig.run_until([&] { return alarmed(rig); }, 2));
    EXPECT_NEAR(rig.now * 1e-6, 0.15 + 1.0, 0.002);  // 1 s after the jog request
    expect_alarm(rig, Status::LinkTimeout);
  }
  {
    test::Rig<TypeParam> rig;
    rig.calibrated();
    ASSERT_EQ(rig.set("link_timeout_ms", 0).status, Status::Ok);
    ASSERT_EQ(rig.send(Verb::Move, {475, 100, 600, 50}).status, Status::Ok);
    rig.host_alive = false;
    ASSERT_TRUE(rig.run_until([&] { return rig.idle() || alarmed(rig); }, 5));
    EXPECT_EQ(rig.ctl.state(), State::Idle);
  }
}

TYPED_TEST(ControllerMonitor, EncoderJumpIsImplausibleAndLosesTheCalibration) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  ASSERT_EQ(rig.send(Verb::Move, {475, 100, 600, 200}).status, Status::Ok);
  rig.run(0.2);
  rig.hal.glitch[1] = 200;  // a motor can make ~12 counts in 1 ms
  rig.run(0.002);
  expect_alarm(rig, Status::EncoderImplausible);
  const auto d = rig.ctl.status().fault_detail;
  EXPECT_EQ(d.index, 2);
  EXPECT_NEAR(d.value, 200, 12);
  EXPECT_NEAR(d.limit, 2 * 5749.3 * 1e-3 + 4, 0.1);
  EXPECT_EQ(rig.send(Verb::Clear).status, Status::Ok);
  EXPECT_EQ(rig.ctl.state(), State::Uncalibrated);
  EXPECT_EQ(rig.send(Verb::Move, {475, 0, 600}).status, Status::NotCalibrated);
}

// The collision monitor keeps its filter gain and 1 / dt for the last dt and filter time: a
// change of either must be taken at once. The residual is checked against the first-order
// filter computed here step by step.
TYPED_TEST(ControllerMonitor, CollisionFilterFollowsChangesOfTheTimeStepAndFilter) {
  using T = TypeParam;
  CollisionMonitor<T> mon;
  CollisionParams<T> p{T(100), T(0.01), T(2), T(0.05), false, T(3)};
  const Vec3<T> zero{};
  mon.reset(zero);
  const i16 ma[3] = {0, 0, 0};
  double r = 0, a_prev = 0, a = 0;
  struct Step {
    double dt, filter;
  };
  for (const Step& k : {Step{0.001, 0.01}, Step{0.001, 0.01}, Step{0.002, 0.01}, Step{0.002, 0.01},
                        Step{0.002, 0.03}, Step{0.001, 0.03}}) {
    p.filter_s = T(k.filter);
    a += 0.0005;  // the axis turns: w = 0.0005 / dt
    const Vec3<T> axes{{T(a), T(0), T(0)}}, v{{T(1.5), T(0), T(0)}};
    mon.update(v, axes, zero, ma, p, T(k.dt));
    const double w = (a - a_prev) / k.dt;
    r += k.dt / (k.filter + k.dt) * ((1.5 - 2 * w) - r);
    a_prev = a;
    const double tol = std::is_same<T, float>::value ? 1e-4 : 1e-10;
    EXPECT_NEAR(mon.residual_v(0), r, tol * (std::fabs(r) + 1)) << "dt " << k.dt;
  }
}

TYPED_TEST(ControllerMonitor, SoftBoundsTripOutsideTheMarginAndNameTheSoftBound) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  const T margin = T(2 * M_PI / 180);
  const SoftBounds<T> b = make_soft_bounds(m, margin);
  worm3dof::Joints<T> q = worm3dof::complete(m, T(0), T(M_PI / 2), T(-M_PI / 2));
  EXPECT_FALSE(check_soft_limits(b, q).raised());
  // theta1 just inside and just outside its range widened by the margin.
  q[0] = m.joint_rad[0].max + margin * T(0.99);
  EXPECT_FALSE(check_soft_limits(b, q).raised());
  q[0] = m.joint_rad[0].max + margin * T(1.01);
  const Fault<T> f = check_soft_limits(b, q);
  EXPECT_EQ(f.status, Status::SoftLimit);
  EXPECT_EQ(f.detail.index, 1);
  EXPECT_NEAR(f.detail.limit, static_cast<double>(m.joint_rad[0].max) * 180 / M_PI, 1e-3)
      << "the soft bound, not the bound widened by the margin";
  // theta4's range follows from theta2's and theta3's.
  const worm3dof::Range<T> r4 = worm3dof::theta4_range(m);
  EXPECT_EQ(b.range[3].min, r4.min);
  EXPECT_EQ(b.trip[3].max, r4.max + margin);
}

TYPED_TEST(ControllerMonitor, UnitChecksNameTheirJointAndLimit) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  const worm3dof::Joints<T> in = worm3dof::complete(m, T(0), T(M_PI / 2), T(-M_PI / 2));
  EXPECT_FALSE(check_soft_limits(m, in, T(0)).raised());
  worm3dof::Joints<T> out = in;
  out[1] = T(150 * M_PI / 180);
  out[3] = -out[1] - out[2];
  const Fault<T> f = check_soft_limits(m, out, T(M_PI / 180));
  EXPECT_EQ(f.status, Status::SoftLimit);
  EXPECT_EQ(f.detail.index, 2);
  EXPECT_NEAR(f.detail.limit, 145, 1e-3);
  const Vec3<T> a{{T(0.1), T(0), T(0)}}, b{{T(0), T(0.2), T(0)}};
  const Fault<T> fe = check_following_error(a, b, T(0.15));
  EXPECT_EQ(fe.detail.index, 2);
  EXPECT_NEAR(fe.detail.value, -0.2 * 180 / M_PI, 1e-3);
  const i32 p[3] = {0, 0, 0}, n[3] = {3, -40, 5};
  const Fault<T> ej = check_encoder_jumps(p, n, T(15));
  EXPECT_EQ(ej.detail.index, 2);
  EXPECT_EQ(ej.detail.value, T(-40));
  // Counts near the i32 wrap are differences, not jumps.
  const i32 w0[3] = {2147483647, 0, 0}, w1[3] = {-2147483647 - 1, 0, 0};
  EXPECT_FALSE(check_encoder_jumps(w0, w1, T(15)).raised());
}

}  // namespace
}  // namespace tendril::controller
