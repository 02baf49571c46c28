// The controller's HAL over the simulated arm: same members as the interface, bridge writes
// move the encoder counts the right way, currents read back, the EEPROM survives a restart.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <concepts>
#include <numbers>
#include <span>
#include <vector>

#include "plant_testing.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/controller/hal.hpp"
#include "tendril/sim/plant_hal.hpp"

namespace tendril::sim {
namespace {

// The members controller/hal.hpp documents, with their exact types.
template <typename H>
concept WormHal = requires(H h, i32 (&counts)[3], i16 (&ma)[3],
                           const control::HBridgeCommand (&cmd)[3], u8* dst, const u8* src) {
  { h.read_encoders(counts) } -> std::same_as<void>;
  { h.read_currents(ma) } -> std::same_as<void>;
  { h.write_bridges(cmd) } -> std::same_as<void>;
  { h.outputs_off() } -> std::same_as<void>;
  { h.write_gripper_us(u16{1500}) } -> std::same_as<void>;
  { h.load_params(dst, usize{4}) } -> std::same_as<bool>;
  { h.store_params(src, usize{4}) } -> std::same_as<bool>;
};
static_assert(WormHal<controller::NullHal>);
static_assert(WormHal<PlantHal>);

TEST(PlantHal, StartsAtTheCalibrationPosture) {
  PlantHal hal;
  const PlantState& s = hal.plant().state();
  EXPECT_NEAR(s.joints_rad[0], 0.0, 1e-12);
  EXPECT_NEAR(s.joints_rad[1], std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(s.joints_rad[2], -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(s.endpoint_m[0], 0.475, 1e-12);
  EXPECT_NEAR(s.endpoint_m[2], 0.600, 1e-12);
  i32 counts[3] = {7, 7, 7};
  hal.read_encoders(counts);
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[1], 0);
  EXPECT_EQ(counts[2], 0);
}

TEST(PlantHal, StartsElsewhereWhenTold) {
  PlantHal hal(paper_plant_params(), Vec3<double>{{test::deg(10), test::deg(100), test::deg(-80)}});
  EXPECT_NEAR(hal.plant().state().joints_rad[0], test::deg(10), 1e-12);
  EXPECT_NEAR(hal.plant().state().joints_rad[2], test::deg(-80), 1e-12);
  i32 counts[3];
  hal.read_encoders(counts);
  EXPECT_EQ(counts[1], 0);  // zero at power-up, wherever that is
}

TEST(PlantHal, BridgeWritesMoveTheCountsTheRightWay) {
  PlantHal hal;
  const control::HBridgeCommand run[3] = {test::forward(700), test::reverse(799), test::forward(799)};
  hal.write_bridges(run);
  hal.plant().step(0.1);
  i32 c[3];
  i16 ma[3];
  hal.read_encoders(c);
  hal.read_currents(ma);
  EXPECT_GT(c[0], 100);
  EXPECT_LT(c[1], -100);
  EXPECT_GT(c[2], 100);
  for (usize i = 0; i < 3; ++i) {
    EXPECT_GT(ma[i], 50) << i;
    EXPECT_NEAR(ma[i], 1000.0 * std::fabs(hal.plant().state().axis[i].sense_a), 10.0) << i;
    // The counts follow the gearbox side of each axis from where it was at power-up.
    const double turned = hal.plant().state().axis[i].motor_rad / (280.0 * 40.0 / 24.0);
    EXPECT_NEAR(c[i], worm3dof::counts_from_axis_angle(hal.plant().params().model, turned), 1.0) << i;
  }
  // Off: ENABLE low on every channel, the currents gone within a millisecond.
  hal.outputs_off();
  hal.outputs_off();  // idempotent
  hal.plant().step(0.002);
  for (const AxisState& a : hal.plant().state().axis) EXPECT_EQ(a.current_a, 0.0);
  hal.plant().step(0.02);
  hal.read_currents(ma);
  for (i16 m : ma) EXPECT_LT(m, 10);
}

TEST(PlantHal, GripperPulses) {
  PlantHal hal;
  hal.write_gripper_us(1000);
  hal.plant().step(1.0);
  EXPECT_TRUE(hal.plant().state().gripper.is_closed);
  hal.write_gripper_us(0);  // no pulses: limp, the jaws stay
  hal.plant().step(1.0);
  EXPECT_TRUE(hal.plant().state().gripper.is_closed);
  EXPECT_FALSE(hal.plant().state().gripper.driven);
}

TEST(PlantHal, EepromSurvivesARestart) {
  PlantHal hal;
  std::array<u8, 16> blank{};
  ASSERT_TRUE(hal.load_params(blank.data(), blank.size()));
  for (u8 b : blank) EXPECT_EQ(b, 0xFF);  // erased
  std::array<u8, 64> image{};
  for (usize k = 0; k < image.size(); ++k) image[k] = static_cast<u8>(k * 7 + 1);
  ASSERT_TRUE(hal.store_params(image.data(), image.size()));
  // Drive a little, then reset the board: counts from zero, outputs off, storage kept.
  const control::HBridgeCommand run[3] = {test::forward(799), test::coast(), test::coast()};
  hal.write_bridges(run);
  hal.plant().step(0.2);
  i32 c[3];
  hal.read_encoders(c);
  ASSERT_GT(c[0], 500);
  hal.restart();
  hal.read_encoders(c);
  EXPECT_EQ(c[0], 0);
  hal.plant().step(1.0);  // coasting to rest after the reset
  hal.read_encoders(c);
  EXPECT_GT(c[0], 0);
  std::array<u8, 64> back{};
  ASSERT_TRUE(hal.load_params(back.data(), back.size()));
  EXPECT_EQ(back, image);
  EXPECT_EQ(hal.eeprom()[64], 0xFF);
  EXPECT_EQ(hal.eeprom_writes(), 1u);
  // The limits: 4096 bytes; a failing write changes nothing.
  std::array<u8, 4097> big{};
  EXPECT_FALSE(hal.store_params(big.data(), big.size()));
  EXPECT_FALSE(hal.load_params(big.data(), big.size()));
  EXPECT_TRUE(hal.load_params(big.data(), 4096));
  hal.set_eeprom_write_fault(true);
  std::array<u8, 64> zeros{};
  EXPECT_FALSE(hal.store_params(zeros.data(), zeros.size()));
  ASSERT_TRUE(hal.load_params(back.data(), back.size()));
  EXPECT_EQ(back, image);
}

// on_store sees every store before it returns; refusing it fails the store and leaves the
// EEPROM as it was (a file that cannot take the image must not be told it was stored).
TEST(PlantHal, OnStoreSeesEachStoreAndCanRefuseIt) {
  PlantHal hal;
  std::vector<std::vector<u8>> seen;
  bool accept = true;
  hal.on_store([&](std::span<const u8> e) {
    seen.emplace_back(e.begin(), e.end());
    return accept;
  });
  const std::array<u8, 4> a{1, 2, 3, 4}, b{9, 9, 9, 9};
  ASSERT_TRUE(hal.store_params(a.data(), a.size()));
  ASSERT_EQ(seen.size(), 1u);
  ASSERT_EQ(seen[0].size(), PlantHal::k_eeprom_bytes);
  EXPECT_EQ(seen[0][3], 4);
  EXPECT_EQ(seen[0][4], 0xFF);
  accept = false;
  EXPECT_FALSE(hal.store_params(b.data(), b.size()));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1][0], 9);
  std::array<u8, 4> back{};
  ASSERT_TRUE(hal.load_params(back.data(), back.size()));
  EXPECT_EQ(back, a) << "the refused store is undone";
  EXPECT_EQ(hal.eeprom_writes(), 1u);
}

}  // namespace
}  // namespace tendril::sim
