// The worm-arm controller's parameters: the table, `set` with its validation, the stored
// image (magic, version, CRC) and what happens at power-up with a good, corrupt, old or
// missing image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "fake_arm.hpp"
#include "tendril/controller/param_store.hpp"

namespace tendril::controller {
namespace {

using protocol::State;
using protocol::Verb;

template <typename T>
class ControllerParams : public ::testing::Test {};
TYPED_TEST_SUITE(ControllerParams, test::Scalars);

TEST(ControllerParamTable, NamesAreShortUniqueAndDefaultsInRange) {
  const auto m = worm3dof::default_model<double>();
  std::set<std::string> names;
  for (usize i = 0; i < k_param_count; ++i) {
    const ParamDesc& d = param_desc(static_cast<ParamId>(i));
    EXPECT_LE(std::strlen(d.name), protocol::k_max_name) << d.name;
    EXPECT_TRUE(names.insert(d.name).second) << d.name;
    const ParamBounds<double> b = param_bounds(static_cast<ParamId>(i), m);
    EXPECT_LE(b.min, b.def) << d.name;
    EXPECT_LE(b.def, b.max) << d.name;
    ParamId id;
    ASSERT_TRUE(find_param_id(d.name, id));
    EXPECT_EQ(static_cast<usize>(id), i);
  }
  ParamId id;
  EXPECT_FALSE(find_param_id("pid1_k", id));
  EXPECT_FALSE(find_param_id("pid1_kpx", id));
  // The soft limits default to the model's ranges and cannot be set wider.
  const ParamBounds<double> j2min = param_bounds(ParamId::J2MinDeg, m);
  EXPECT_DOUBLE_EQ(j2min.def, 35);
  EXPECT_DOUBLE_EQ(j2min.min, 35);
  EXPECT_DOUBLE_EQ(j2min.max, 145);
  EXPECT_DOUBLE_EQ(param_bounds(ParamId::J3MaxDeg, m).def, -35);
  EXPECT_DOUBLE_EQ(param_bounds(ParamId::J1MinDeg, m).def, -45);
  // The default gains are those tuned on the simulated drive train at 1 kHz
  // (docs/controller.md): 20 V/deg = 1146 V/rad, 100 V/(deg s), 0.1 V s/deg, and the
  // feed-forward K_e + kd = 13.64 + 5.73 V s/rad.
  const Params<double> p = default_params(m);
  EXPECT_NEAR(p[ParamId::Pid1Kp] * 180 / M_PI, 1146, 1);
  EXPECT_NEAR(p[ParamId::Pid1Ki] * 180 / M_PI, 5730, 1);
  const double ke = control::worm_velocity_feedforward_v_s_per_rad(m);
  EXPECT_NEAR(p[ParamId::Pid2Kff] * 180 / M_PI, ke + p[ParamId::Pid2Kd] * 180 / M_PI, 0.2);
  EXPECT_EQ(p[ParamId::ReducedSpeedMmS], 250);
  EXPECT_EQ(p[ParamId::LoopHz], 1000);
}

TEST(ControllerParamStore, CrcIsCcittFalse) {
  const char* s = "123456789";
  EXPECT_EQ(crc16_ccitt(reinterpret_cast<const u8*>(s), 9), 0x29B1);
}

TYPED_TEST(ControllerParams, ImageRoundTripsAndEveryKindOfDamageIsTold) {
  using T = TypeParam;
  const auto m = worm3dof::default_model<T>();
  Params<T> p = default_params(m);
  p[ParamId::Pid2Kp] = T(2.25);
  p[ParamId::J1MaxDeg] = T(30);
  u8 img[k_param_image_size];
  serialize_params(p, img);
  EXPECT_EQ(img[0], 'T');
  EXPECT_EQ(img[2], k_param_version);
  Params<T> q{};
  EXPECT_EQ(parse_params(img, true, m, q).outcome, LoadOutcome::Loaded);
  for (usize i = 0; i < k_param_count; ++i) EXPECT_EQ(q.v[i], T(static_cast<float>(p.v[i]))) << i;

  u8 bad[k_param_image_size];
  std::memcpy(bad, img, sizeof bad);
  bad[10] ^= 0x01;  // one bit
  EXPECT_EQ(parse_params(bad, true, m, q).outcome, LoadOutcome::Corrupt);
  EXPECT_EQ(q[ParamId::Pid2Kp], param_bounds(ParamId::Pid2Kp, m).def);  // defaults
  std::memcpy(bad, img, sizeof bad);
  bad[0] = 'X';
  EXPECT_EQ(parse_params(bad, true, m, q).outcome, LoadOutcome::Corrupt);
  std::memcpy(bad, img, sizeof bad);
  bad[2] = k_param_version + 1;
  const LoadResult<T> v = parse_params(bad, true, m, q);
  EXPECT_EQ(v.outcome, LoadOutcome::Version);
  EXPECT_EQ(v.stored_version, k_param_version + 1);
  // A value outside its range with a valid CRC (written by other firmware) is corrupt too.
  Params<T> wide = p;
  wide[ParamId::J1MaxDeg] = T(60);
  serialize_params(wide, bad);
  const LoadResult<T> r = parse_params(bad, true, m, q);
  EXPECT_EQ(r.outcome, LoadOutcome::Corrupt);
  EXPECT_EQ(r.index, static_cast<u16>(ParamId::J1MaxDeg));
  // An image cut short after its magic (the rest erased, 0xFF): its version byte was never
  // written, so it is corrupt, not another version. Every shorter cut too.
  for (usize kept = 1; kept < k_param_image_size; ++kept) {
    std::memset(bad, 0xFF, sizeof bad);
    std::memcpy(bad, img, kept);
    EXPECT_EQ(parse_params(bad, true, m, q).outcome, LoadOutcome::Corrupt) << kept << " bytes";
  }
  // Erased or unreadable storage: nothing stored, defaults without an alarm.
  std::memset(bad, 0xFF, sizeof bad);
  EXPECT_EQ(parse_params(bad, true, m, q).outcome, LoadOutcome::Empty);
  std::memset(bad, 0x00, sizeof bad);
  EXPECT_EQ(parse_params(bad, true, m, q).outcome, LoadOutcome::Empty);
  EXPECT_EQ(parse_params(img, false, m, q).outcome, LoadOutcome::Empty);
}

TYPED_TEST(ControllerParams, SetValidatesAgainstTheRange) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  protocol::ParamInfo<TypeParam> info{};
  ASSERT_TRUE(rig.ctl.find_param("pid2_kd", info));
  EXPECT_STREQ(info.unit, "V*s/deg");
  EXPECT_EQ(rig.set("pid2_kd", 0.2).status, Status::Ok);
  ASSERT_TRUE(rig.ctl.find_param("pid2_kd", info));
  EXPECT_NEAR(info.value, 0.2, 1e-6);
  auto r = rig.set("pid2_kd", 11);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_NEAR(r.detail.value, 11, 1e-6);
  EXPECT_NEAR(r.detail.limit, 10, 1e-6);
  r = rig.set("j1_max_deg", 50);  // wider than the mechanism
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_NEAR(r.detail.limit, 45, 1e-3);
  r = rig.set("j2_min_deg", 150);
  EXPECT_EQ(r.status, Status::InvalidArgument);
  r = rig.set("j2_max_deg", 120);
  EXPECT_EQ(r.status, Status::Ok);
  r = rig.set("j2_min_deg", 120);  // not below its maximum
  EXPECT_EQ(r.status, Status::InvalidArgument);
  EXPECT_NEAR(r.detail.limit, 120, 1e-3);
  EXPECT_EQ(rig.set("loop_hz", 100.5).status, Status::InvalidArgument);  // a whole number
  EXPECT_EQ(rig.set("loop_hz", 10).status, Status::InvalidArgument);
  EXPECT_EQ(rig.set("loop_hz", NAN).status, Status::InvalidArgument);
  EXPECT_EQ(rig.set("no_such_param", 1).status, Status::UnknownParameter);
  EXPECT_EQ(rig.send(Verb::Set, {}, 0, 0, "pid1_kp").status, Status::InvalidArgument);  // no value
  EXPECT_EQ(rig.set("loop_hz", 100).status, Status::Ok);
  EXPECT_EQ(rig.ctl.loop_period_us(), 10000u);
  EXPECT_EQ(rig.ctl.loop_hz(), TypeParam(100));
  EXPECT_EQ(rig.ctl.param_count(), k_param_count);
  EXPECT_STREQ(rig.ctl.param(0).name, "pid1_kp");
}

TYPED_TEST(ControllerParams, SetIsStoredAtOnceAndKeptAcrossARestart) {
  test::Rig<TypeParam> rig;
  rig.calibrated();
  EXPECT_TRUE(rig.hal.store.empty());  // nothing stored until something is set
  ASSERT_EQ(rig.set("speed_mm_s", 180).status, Status::Ok);
  ASSERT_EQ(rig.set("loop_hz", 500).status, Status::Ok);
  ASSERT_EQ(rig.hal.store.size(), k_param_image_size);

  test::Rig<TypeParam> again;
  again.hal.store = rig.hal.store;
  again.begin();
  ASSERT_EQ(again.events.size(), 1u);
  EXPECT_EQ(again.events[0].kind, protocol::EventKind::Boot);
  EXPECT_EQ(again.events[0].status, Status::Ok);
  EXPECT_EQ(again.ctl.state(), State::Uncalibrated);
  EXPECT_EQ(again.ctl.params()[ParamId::SpeedMmS], TypeParam(180));
  EXPECT_EQ(again.ctl.loop_period_us(), 2000u);

  // A failed write changes nothing.
  again.hal.store_fails = true;
  EXPECT_EQ(again.set("speed_mm_s", 90).status, Status::ParamsCorrupt);
  EXPECT_EQ(again.ctl.params()[ParamId::SpeedMmS], TypeParam(180));
}

TYPED_TEST(ControllerParams, ACorruptImageLoadsDefaultsAndLatchesTheAlarm) {
  test::Rig<TypeParam> rig;
  rig.begin();
  rig.set("speed_mm_s", 180);
  test::Rig<TypeParam> again;
  again.hal.store = rig.hal.store;
  again.hal.store[20] ^= 0x40;
  again.begin();
  ASSERT_GE(again.events.size(), 2u);
  EXPECT_EQ(again.events[0].kind, protocol::EventKind::Boot);
  EXPECT_EQ(again.events[0].status, Status::ParamsCorrupt);
  EXPECT_EQ(again.events[1].kind, protocol::EventKind::AlarmRaised);
  EXPECT_EQ(again.ctl.state(), State::Alarm);
  EXPECT_EQ(again.ctl.status().fault, Status::ParamsCorrupt);
  EXPECT_FALSE(again.hal.enabled);
  EXPECT_EQ(again.ctl.params()[ParamId::SpeedMmS], TypeParam(100));  // the default
  EXPECT_EQ(again.send(Verb::Jog, {}, 1, +1).status, Status::AlarmLatched);
  // Clear acknowledges it and stores the defaults: the next start is clean.
  EXPECT_EQ(again.send(Verb::Clear).status, Status::Ok);
  EXPECT_EQ(again.ctl.state(), State::Uncalibrated);
  test::Rig<TypeParam> third;
  third.hal.store = again.hal.store;
  third.begin();
  EXPECT_EQ(third.events[0].status, Status::Ok);
  EXPECT_EQ(third.ctl.state(), State::Uncalibrated);
}

TYPED_TEST(ControllerParams, AnImageOfAnotherVersionLoadsDefaultsWithItsOwnCode) {
  test::Rig<TypeParam> rig;
  rig.begin();
  rig.set("speed_mm_s", 180);
  test::Rig<TypeParam> again;
  again.hal.store = rig.hal.store;
  again.hal.store[2] = 0;  // version 0
  again.begin();
  EXPECT_EQ(again.events[0].status, Status::ParamsVersion);
  EXPECT_EQ(again.ctl.state(), State::Alarm);
  EXPECT_EQ(again.ctl.status().fault, Status::ParamsVersion);
  EXPECT_EQ(again.ctl.status().fault_detail.value, TypeParam(0));
  EXPECT_EQ(again.ctl.status().fault_detail.limit, TypeParam(k_param_version));
  EXPECT_EQ(again.ctl.params()[ParamId::SpeedMmS], TypeParam(100));
}

}  // namespace
}  // namespace tendril::controller
