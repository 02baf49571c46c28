// The parameter names and units (params.hpp, lingxtend_params.hpp): read through the
// program-memory accessor the protocol's printers use, each is the text the protocol has always
// sent; `params`/`get` lines show them so; a name finds its parameter; and the tables hold each
// text exactly once and no byte more.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

#include "fake_arm.hpp"
#include "tendril/controller/lingxtend_params.hpp"
#include "tendril/controller/params.hpp"
#include "tendril/protocol/format.hpp"

namespace tendril::controller {
namespace {

struct NameUnit {
  const char* name;
  const char* unit;
};

// docs/controller.md's table, in ParamId order.
const NameUnit k_worm[] = {
    {"pid1_kp", "V/deg"},
    {"pid1_ki", "V/deg/s"},
    {"pid1_kd", "V*s/deg"},
    {"pid1_kff", "V*s/deg"},
    {"pid1_limit_v", "V"},
    {"pid2_kp", "V/deg"},
    {"pid2_ki", "V/deg/s"},
    {"pid2_kd", "V*s/deg"},
    {"pid2_kff", "V*s/deg"},
    {"pid2_limit_v", "V"},
    {"pid3_kp", "V/deg"},
    {"pid3_ki", "V/deg/s"},
    {"pid3_kd", "V*s/deg"},
    {"pid3_kff", "V*s/deg"},
    {"pid3_limit_v", "V"},
    {"pid_tf_ms", "ms"},
    {"controller", ""},
    {"loop_hz", "Hz"},
    {"j1_min_deg", "deg"},
    {"j1_max_deg", "deg"},
    {"j2_min_deg", "deg"},
    {"j2_max_deg", "deg"},
    {"j3_min_deg", "deg"},
    {"j3_max_deg", "deg"},
    {"soft_margin_deg", "deg"},
    {"speed_mm_s", "mm/s"},
    {"max_speed_mm_s", "mm/s"},
    {"reduced_speed_mm_s", "mm/s"},
    {"joint_speed_deg_s", "deg/s"},
    {"path_accel_mm_s2", "mm/s^2"},
    {"path_jerk_mm_s3", "mm/s^3"},
    {"axis_accel_deg_s2", "deg/s^2"},
    {"axis_jerk_deg_s3", "deg/s^3"},
    {"follow_err_deg", "deg"},
    {"in_position_deg", "deg"},
    {"settle_ms", "ms"},
    {"speed_tol_pct", "%"},
    {"stall_duty_pct", "%"},
    {"stall_ms", "ms"},
    {"collision_v", "V"},
    {"collision_ms", "ms"},
    {"current_sense", ""},
    {"motor_r_ohm", "ohm"},
    {"motor_tau_ms", "ms"},
    {"link_timeout_ms", "ms"},
    {"gripper_open_us", "us"},
    {"gripper_close_us", "us"},
    {"jog_duty_pct", "%"},
};

const NameUnit k_lingxtend[] = {
    {"loop_hz", "Hz"},
    {"move_speed_mm_s", "mm/s"},
    {"path_accel_mm_s2", "mm/s^2"},
    {"path_jerk_mm_s3", "mm/s^3"},
    {"speed_pct", "%"},
    {"follow_slider_mm", "mm"},
    {"follow_joint_deg", "deg"},
    {"limit_margin_mm", "mm"},
    {"limit_margin_deg", "deg"},
    {"duck_clearance_mm", "mm"},
    {"base_timeout_ms", "ms"},
    {"ik_policy", ""},
    {"stop_ms", "ms"},
    {"seg1_kp", "1/s"},
    {"seg1_ki", "1/s^2"},
    {"seg1_kd", ""},
    {"seg2_kp", "1/s"},
    {"seg2_ki", "1/s^2"},
    {"seg2_kd", ""},
    {"seg3_kp", "1/s"},
    {"seg3_ki", "1/s^2"},
    {"seg3_kd", ""},
    {"servo_delay_ms", "ms"},
    {"slider_lag_ms", "ms"},
    {"link_timeout_ms", "ms"},
};

// A string in program memory, read as the printers read it.
std::string read_flash(const char* p) {
  std::string s;
  for (; protocol::flash_char(p) != '\0'; ++p) s += protocol::flash_char(p);
  return s;
}

// The line `params` and `get` send for a parameter with these texts.
std::string param_line(const char* name, const char* unit) {
  protocol::LineBuffer<> b;
  protocol::format_param(b, protocol::ParamInfo<double>{name, unit, 1.5, -2, 250});
  return std::string(b.data(), b.size());
}

std::string expected_line(const NameUnit& e) {
  return std::string("param ") + e.name + " 1.5 " + (*e.unit != '\0' ? e.unit : "-") +
         " [-2, 250]";
}

// Bytes of the texts, each distinct one once with its NUL.
template <usize N>
usize distinct_bytes(const NameUnit (&list)[N], bool units) {
  std::set<std::string> seen;
  usize n = 0;
  for (const NameUnit& e : list) {
    const char* s = units ? e.unit : e.name;
    if (seen.insert(s).second) n += std::strlen(s) + 1;
  }
  return n;
}

TEST(ParamNames, WormNamesAndUnitsReadThroughTheFlashAccessor) {
  ASSERT_EQ(k_param_count, sizeof(k_worm) / sizeof(k_worm[0]));
  for (usize i = 0; i < k_param_count; ++i) {
    const ParamDesc d = param_desc(static_cast<ParamId>(i));
    EXPECT_EQ(read_flash(d.name), k_worm[i].name) << i;
    EXPECT_EQ(read_flash(d.unit), k_worm[i].unit) << i;
    EXPECT_EQ(param_line(d.name, d.unit), expected_line(k_worm[i]));
    ParamId id;
    ASSERT_TRUE(find_param_id(k_worm[i].name, id)) << k_worm[i].name;
    EXPECT_EQ(static_cast<usize>(id), i);
    const std::string longer = std::string(k_worm[i].name) + "x";
    const std::string shorter(k_worm[i].name, std::strlen(k_worm[i].name) - 1);
    EXPECT_FALSE(find_param_id(longer.c_str(), id)) << longer;
    if (!find_param_id(shorter.c_str(), id)) continue;
    EXPECT_EQ(read_flash(param_desc(id).name), shorter);  // a name that is also a prefix
  }
  ParamId id;
  EXPECT_FALSE(find_param_id("", id));
  EXPECT_FALSE(find_param_id("PID1_KP", id));
}

TEST(ParamNames, WormTablesHoldEachTextOnceAndExactly) {
  EXPECT_EQ(sizeof(ParamNames), distinct_bytes(k_worm, false));
  EXPECT_EQ(sizeof(ParamUnits), distinct_bytes(k_worm, true));
  // Every entry points into the two tables, not at a copy.
  const char* names = param_desc(static_cast<ParamId>(0)).name;
  for (usize i = 0; i < k_param_count; ++i) {
    const ParamDesc d = param_desc(static_cast<ParamId>(i));
    EXPECT_GE(d.name, names);
    EXPECT_LT(d.name, names + sizeof(ParamNames));
  }
}

TEST(ParamNames, TheControllerShowsThemAsBefore) {
  test::Rig<double> rig;
  for (usize i = 0; i < k_param_count; ++i) {
    const protocol::ParamInfo<double> p = rig.ctl.param(i);
    EXPECT_STREQ(p.name, k_worm[i].name);
    EXPECT_STREQ(p.unit, k_worm[i].unit);
    protocol::ParamInfo<double> found{};
    ASSERT_TRUE(rig.ctl.find_param(k_worm[i].name, found));
    EXPECT_EQ(found.name, p.name);
  }
}

TEST(ParamNames, LingXtendNamesAndUnitsReadThroughTheFlashAccessor) {
  ASSERT_EQ(lx::k_param_count, sizeof(k_lingxtend) / sizeof(k_lingxtend[0]));
  for (usize i = 0; i < lx::k_param_count; ++i) {
    const lx::ParamSpec<float> s = lx::param_spec<float>(static_cast<lx::ParamId>(i));
    EXPECT_EQ(read_flash(s.name), k_lingxtend[i].name) << i;
    EXPECT_EQ(read_flash(s.unit), k_lingxtend[i].unit) << i;
    EXPECT_EQ(param_line(s.name, s.unit), expected_line(k_lingxtend[i]));
    lx::ParamId id;
    ASSERT_TRUE(lx::find_param_id<double>(k_lingxtend[i].name, id)) << k_lingxtend[i].name;
    EXPECT_EQ(static_cast<usize>(id), i);
  }
  lx::ParamId id;
  EXPECT_FALSE(lx::find_param_id<float>("seg4_kp", id));
  EXPECT_EQ(sizeof(lx::ParamNames), distinct_bytes(k_lingxtend, false));
  EXPECT_EQ(sizeof(lx::ParamUnits), distinct_bytes(k_lingxtend, true));
}

}  // namespace
}  // namespace tendril::controller
