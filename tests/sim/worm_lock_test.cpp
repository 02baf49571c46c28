// The worm gear is not back-drivable: with the power off the arm holds its payload and an
// external force, also while a neighbouring motor drives; a motor lowering a load must still
// drive it. A back-drivable worm in the same scenes drops the arm, so these tests can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant_testing.hpp"

namespace tendril::sim {
namespace {

using test::deg;

// The paper's load case (section 8.1): 1 kg payload and 1 kgf pushing in -x.
void load_like_the_paper(Plant& p) {
  p.set_payload_kg(1.0);
  p.set_external_force_n(Vec3<double>{{-9.81, 0.0, 0.0}});
}

PlantParams back_drivable_params() {
  PlantParams pp = paper_plant_params();
  for (Gearmotor& g : pp.motors) g.worm = WormMesh{deg(20), 0.05, 0.06};
  return pp;
}

const Vec3<double> k_reach_pose{{deg(20), deg(60), deg(-70)}};  // forearm reaching out and down

TEST(WormLock, PowerOffHoldsPayloadAndForceForTenSeconds) {
  Plant plant;
  plant.power_up(k_reach_pose);
  load_like_the_paper(plant);
  plant.set_supply_on(false);
  plant.step(0.5);  // the belts take up the new load
  const PlantState before = plant.state();
  for (usize i = 0; i < 3; ++i) ASSERT_GT(std::fabs(before.axis[i].load_torque_nm), 0.2) << i;
  ASSERT_GT(std::fabs(before.axis[2].load_torque_nm), 3.0);
  bool always_locked = true;
  for (int k = 0; k < 100; ++k) {
    plant.step(0.1);
    for (const AxisState& a : plant.state().axis) always_locked = always_locked && a.worm_locked;
  }
  const PlantState after = plant.state();
  EXPECT_TRUE(always_locked);
  for (usize i = 0; i < 3; ++i) {
    EXPECT_EQ(after.axis[i].motor_rad, before.axis[i].motor_rad) << i;
    EXPECT_EQ(after.axis[i].encoder_count, before.axis[i].encoder_count) << i;
    EXPECT_NEAR(after.axis[i].axis_rad, before.axis[i].axis_rad, 1e-9) << i;
    // The belt holds the joint: its torque balances the load, but for what the joint's
    // bearing friction takes.
    EXPECT_NEAR(after.axis[i].belt_torque_nm, -after.axis[i].load_torque_nm,
                plant.params().bearings[i].coulomb_nm) << i;
  }
  EXPECT_NEAR(after.time_s, 10.5, 1e-9);
}

TEST(WormLock, BackDrivableWormDropsTheArm) {
  Plant plant(back_drivable_params());
  plant.power_up(k_reach_pose);
  load_like_the_paper(plant);
  plant.set_supply_on(false);
  plant.step(2.0);
  const PlantState s = plant.state();
  EXPECT_GT(std::fabs(s.axis[2].axis_rad - (deg(60) + deg(-70))), deg(5));
  EXPECT_NE(s.axis[2].encoder_count, 0);
}

// Axes 1 and 3 swing back and forth while axis 2 is coasting: the reaction torques on axis 2
// change, its motor never moves.
TEST(WormLock, HoldsWhileANeighbourDrives) {
  Plant plant;
  plant.power_up(k_reach_pose);
  load_like_the_paper(plant);
  plant.step(0.5);
  const PlantState before = plant.state();
  double belt_min = 1e9, belt_max = -1e9;
  for (int cycle = 0; cycle < 6; ++cycle) {
    const bool fwd = cycle % 2 == 0;
    plant.set_bridge(0, fwd ? test::forward(799) : test::reverse(799));
    plant.set_bridge(2, fwd ? test::forward(799) : test::reverse(799));
    for (int k = 0; k < 250; ++k) {
      plant.step(0.001);
      const AxisState& a2 = plant.state().axis[1];
      EXPECT_TRUE(a2.worm_locked);
      belt_min = std::min(belt_min, a2.belt_torque_nm);
      belt_max = std::max(belt_max, a2.belt_torque_nm);
    }
  }
  const PlantState after = plant.state();
  EXPECT_EQ(after.axis[1].motor_rad, before.axis[1].motor_rad);
  EXPECT_EQ(after.axis[1].encoder_count, before.axis[1].encoder_count);
  EXPECT_GT(std::fabs(after.axis[2].axis_rad - before.axis[2].axis_rad), deg(3));  // it did move
  EXPECT_GT(belt_max - belt_min, 0.05);  // and axis 2 felt it
  EXPECT_NEAR(after.axis[1].axis_rad, before.axis[1].axis_rad, deg(0.05));  // belt stretch only
}

// Lowering the forearm with the payload: gravity aids the motion, yet the motor still has to
// drive it down (the current has the sign of the motion). With a back-drivable worm the load
// runs the motor ahead of its drive and the current reverses.
TEST(WormLock, LoweringALoadStillTakesDrive) {
  for (bool locking : {true, false}) {
    Plant plant(locking ? paper_plant_params() : back_drivable_params());
    plant.power_up(k_reach_pose);
    plant.set_payload_kg(1.0);
    plant.step(0.1);
    plant.set_bridge(2, test::reverse(799));  // A3 decreasing: forearm down
    plant.step(0.3);
    const AxisState& a = plant.state().axis[2];
    EXPECT_LT(a.axis_rad_s, -0.5) << locking;
    EXPECT_GT(a.load_torque_nm, -5.0);
    EXPECT_LT(a.load_torque_nm, -1.0) << "gravity pulls A3 down";
    if (locking) {
      EXPECT_LT(a.mean_current_a, -0.1);
    } else {
      EXPECT_GT(a.mean_current_a, -0.05);
    }
  }
}

}  // namespace
}  // namespace tendril::sim
