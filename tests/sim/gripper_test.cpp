// The RC-servo gripper: pulse width to opening at the servo's slew rate, an object stopping
// the jaws and loading the arm only while held.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_testing.hpp"
#include "tendril/sim/gripper.hpp"

namespace tendril::sim {
namespace {

TEST(Gripper, OpensAndClosesAtTheSlewRate) {
  ServoGripper g;  // 1000 us closed, 2000 us open (55 mm), 0.12 m/s
  EXPECT_TRUE(g.state().is_open);
  EXPECT_FALSE(g.state().driven);
  g.command_us(1000);
  g.step(0.2, true);
  EXPECT_NEAR(g.state().opening_m, 0.055 - 0.12 * 0.2, 1e-12);
  EXPECT_FALSE(g.state().is_closed);
  g.step(0.3, true);
  EXPECT_EQ(g.state().opening_m, 0.0);
  EXPECT_TRUE(g.state().is_closed);
  g.command_us(1500);  // half way
  for (int k = 0; k < 100; ++k) g.step(0.01, true);
  EXPECT_NEAR(g.state().opening_m, 0.0275, 1e-12);
  EXPECT_NEAR(g.state().target_m, 0.0275, 1e-12);
  g.command_us(2600);  // out of the servo's range: no signal, limp
  g.command_us(2600);
  g.step(0.5, true);
  EXPECT_NEAR(g.state().opening_m, 0.0275, 1e-12);
  EXPECT_FALSE(g.state().driven);
  g.command_us(2000);
  g.step(0.1, false);  // the 24 V supply (and so the servo's 5 V) is off
  EXPECT_NEAR(g.state().opening_m, 0.0275, 1e-12);
  g.step(0.3, true);
  EXPECT_TRUE(g.state().is_open);
}

TEST(Gripper, ObjectStopsTheJawsAndIsHeld) {
  ServoGripper g;
  ASSERT_TRUE(g.place_object(0.03, 0.2));
  EXPECT_EQ(g.held_mass_kg(), 0.0);  // between the jaws but not gripped
  g.command_us(1000);
  g.step(0.5, true);
  const GripperState s = g.state();
  EXPECT_EQ(s.opening_m, 0.03);
  EXPECT_TRUE(s.holding);
  EXPECT_TRUE(s.is_closed);
  EXPECT_EQ(g.held_mass_kg(), 0.2);
  // Opening lets go: the object is gone.
  g.command_us(2000);
  g.step(0.05, true);
  EXPECT_FALSE(g.state().object_present);
  EXPECT_EQ(g.held_mass_kg(), 0.0);
  g.command_us(1000);
  g.step(0.5, true);
  EXPECT_EQ(g.state().opening_m, 0.0);
  // A closed gripper cannot take an object wider than its jaws.
  EXPECT_FALSE(g.place_object(0.01, 0.1));
}

// In the plant the held mass adds its weight to the axes' loads.
TEST(Gripper, HeldObjectLoadsTheArm) {
  Plant plant;
  const double before = plant.state().axis[2].load_torque_nm;
  ASSERT_TRUE(plant.place_object(0.03, 0.5));
  plant.set_gripper_us(1000);
  plant.step(0.2);
  EXPECT_NEAR(plant.state().axis[2].load_torque_nm, before, 1e-9);  // still closing
  plant.step(0.3);
  EXPECT_TRUE(plant.state().gripper.holding);
  EXPECT_NEAR(plant.state().endpoint_mass_kg, 0.16 + 0.5, 1e-12);
  // The forearm is level in the calibration posture: the endpoint is 0.3 m out from the elbow.
  EXPECT_NEAR(plant.state().axis[2].load_torque_nm - before, -0.5 * 9.81 * 0.3, 1e-6);
  plant.set_gripper_us(2000);
  plant.step(0.1);
  EXPECT_NEAR(plant.state().axis[2].load_torque_nm, before, 1e-6);
}

}  // namespace
}  // namespace tendril::sim
