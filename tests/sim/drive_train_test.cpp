// The drive train's faults and details: backlash, brake and coast, power loss, an open motor
// lead, a jammed or seized joint, belt slip, the end stops.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant_testing.hpp"

namespace tendril::sim {
namespace {

using test::deg;

// Axis 1's rest angle under a torque `nm` on the joint, applied as a force at the endpoint.
double rest_angle_under(Plant& plant, double nm) {
  const double r = plant.state().endpoint_m[0];
  plant.set_external_force_n(Vec3<double>{{0.0, nm / r, 0.0}});
  plant.step(0.4);
  return plant.state().axis[0].axis_rad;
}

// With the motor locked by its worm, the joint moves freely through the dead band: pushed
// one way and then the other it rests 2 deg apart, plus the belt's stretch either side.
TEST(DriveTrain, BacklashIsADeadBandAtTheJoint) {
  const double torque = 0.3;  // N m: above the bearing's 0.05 N m, small for the belt
  const double stretch = 2 * torque / 3000.0;
  for (double backlash : {0.0, 2.0}) {
    PlantParams pp = paper_plant_params();
    pp.belts[0].backlash_deg = backlash;
    Plant plant(pp);
    const double plus = rest_angle_under(plant, torque);
    const double minus = rest_angle_under(plant, -torque);
    EXPECT_NEAR(plus - minus, deg(backlash) + stretch, deg(0.01)) << backlash;
    EXPECT_EQ(plant.state().axis[0].motor_rad, 0.0);
  }
  // Changed at run time (wear): the same.
  Plant plant;
  plant.set_backlash_deg(0, 1.5);
  const double plus = rest_angle_under(plant, torque);
  const double minus = rest_angle_under(plant, -torque);
  EXPECT_NEAR(plus - minus, deg(1.5) + stretch, deg(0.01));
}

// Driving through the dead band: after a reversal the gearbox turns the whole band before
// the joint follows; the encoder (on the motor) sees the band, the joint does not.
TEST(DriveTrain, ReversalCrossesTheBacklash) {
  PlantParams pp = test::free_axis_params();
  pp.belts[0].backlash_deg = 3.0;
  pp.bearings[0].coulomb_nm = 0.5;  // stops the joint quickly once the belt lets go
  Plant plant(pp);
  plant.set_bridge(0, test::forward(799));
  plant.step(0.3);
  plant.set_bridge(0, test::reverse(799));
  double joint_peak = -1e9;
  for (int k = 0; k < 300; ++k) {
    plant.step(0.001);
    joint_peak = std::max(joint_peak, plant.state().axis[0].axis_rad);
  }
  const AxisState& a = plant.state().axis[0];
  // Moving backwards now, the gearbox leads the joint by half the band (plus stretch).
  EXPECT_LT(a.axis_rad_s, -1.0);
  EXPECT_NEAR(a.axis_rad - a.gearbox_axis_rad, deg(1.5), deg(0.1));
  EXPECT_GT(joint_peak, a.axis_rad);
}

// Coasting (ENABLE low) the current dies through the diodes within a fraction of a
// millisecond and stays at zero; the rotor then runs down on its friction alone, half a
// second from full speed, and the joint runs on by some 20 deg. Braking (IN1 = IN2) the
// back-EMF drives a reverse current until it falls below the loop's 1.6 V drop: the motor
// stops ten times sooner, within a degree at the joint.
TEST(DriveTrain, BrakeAndCoast) {
  double stop_time[2] = {0, 0}, joint_travel[2] = {0, 0};
  for (int braking = 0; braking < 2; ++braking) {
    Plant plant(test::free_axis_params());
    plant.set_bridge(0, test::forward(799));
    plant.step(0.2);
    const double w0 = plant.state().axis[0].motor_rad_s;
    const double a0 = plant.state().axis[0].axis_rad;
    ASSERT_GT(w0, 700.0);
    plant.set_bridge(0, braking ? test::brake() : test::coast());
    double min_current = 0, t_zero = -1;
    for (int k = 0; k < 40; ++k) {  // the first millisecond
      plant.step(25e-6);
      const AxisState& a = plant.state().axis[0];
      min_current = std::min(min_current, a.current_a);
      if (t_zero < 0 && a.current_a == 0) t_zero = plant.time_s() - 0.2;
    }
    for (int k = 0; k < 2000 && stop_time[braking] == 0; ++k) {
      plant.step(1e-3);
      if (plant.state().axis[0].motor_rad_s == 0) stop_time[braking] = plant.time_s() - 0.2;
    }
    plant.step(0.1);
    joint_travel[braking] = plant.state().axis[0].axis_rad - a0;
    if (braking) {
      EXPECT_LT(min_current, -3.0);  // (E - 1.6 V) / 5.4 ohm at first
      EXPECT_LT(stop_time[1], 0.08);
    } else {
      EXPECT_GT(t_zero, 0);
      EXPECT_LT(t_zero, 0.2e-3);
      EXPECT_EQ(min_current, 0.0);
      EXPECT_EQ(plant.state().axis[0].current_a, 0.0);
    }
    EXPECT_GT(stop_time[braking], 0) << braking;
  }
  EXPECT_LT(8 * stop_time[1], stop_time[0]);
  EXPECT_LT(15 * joint_travel[1], joint_travel[0]);
  EXPECT_LT(joint_travel[1], test::deg(1.5));
  EXPECT_GT(joint_travel[0], test::deg(15));
}

TEST(DriveTrain, PowerLossStopsAndHolds) {
  Plant plant(test::free_axis_params());
  plant.set_bridge(0, test::forward(799));
  plant.step(0.2);
  plant.set_supply_on(false);
  plant.step(0.01);
  EXPECT_EQ(plant.state().axis[0].current_a, 0.0);  // decayed through the diodes
  plant.step(1.0);                                   // the rotor runs down
  const PlantState s = plant.state();
  EXPECT_TRUE(s.axis[0].worm_locked);
  EXPECT_FALSE(s.supply_on);
  plant.step(1.0);
  EXPECT_EQ(plant.state().axis[0].encoder_count, s.axis[0].encoder_count);
  plant.set_supply_on(true);  // the command is still there: it drives again
  plant.step(0.1);
  EXPECT_GT(plant.state().axis[0].motor_rad_s, 500.0);
}

TEST(DriveTrain, OpenMotorLead) {
  Plant plant(test::free_axis_params());
  plant.set_bridge(0, test::forward(799));
  plant.set_bridge(2, test::forward(799));
  plant.step(0.1);
  plant.set_motor_open(0, true);
  plant.step(1.0);
  const PlantState s = plant.state();
  EXPECT_EQ(s.axis[0].current_a, 0.0);
  EXPECT_EQ(s.axis[0].sense_ma, 0);
  EXPECT_EQ(s.axis[0].motor_rad_s, 0.0);
  EXPECT_GT(s.axis[2].motor_rad_s, 500.0);  // the others run on
}

// A seized joint: the motor winds up its belt and stalls at the stall current. A jam of
// extra friction slows the axis; one beyond the motor's torque stops it.
TEST(DriveTrain, SeizedAndJammedJoints) {
  Plant seized(test::free_axis_params());
  seized.set_locked(0, true);
  seized.set_bridge(0, test::forward(799));
  seized.step(0.3);
  const AxisState& a = seized.state().axis[0];
  EXPECT_EQ(a.axis_rad, 0.0);
  EXPECT_EQ(a.motor_rad_s, 0.0);
  EXPECT_GT(a.mean_current_a, 3.5);  // 22.6 V over 6.07 ohm
  EXPECT_GT(a.belt_torque_nm, 15.0);
  EXPECT_GT(a.sense_ma, 3400);

  double speed[3] = {0, 0, 0};
  const double jam[3] = {0.0, 5.0, 60.0};
  for (int k = 0; k < 3; ++k) {
    Plant plant(test::free_axis_params());
    plant.set_jam_nm(0, jam[k]);
    plant.set_bridge(0, test::forward(799));
    plant.step(0.3);
    const double a0 = plant.state().axis[0].axis_rad;
    plant.step(0.1);
    speed[k] = (plant.state().axis[0].axis_rad - a0) / 0.1;
  }
  EXPECT_GT(speed[0], 1.6);
  EXPECT_LT(speed[1], speed[0] - 0.05);
  EXPECT_GT(speed[1], 1.0);
  EXPECT_EQ(speed[2], 0.0);
}

// A belt that jumps teeth: the joint shifts by 9 deg a tooth against the gearbox, unseen by
// the encoder. With a slip torque, a seized joint makes the belt ratchet instead of stalling.
TEST(DriveTrain, BeltSlip) {
  Plant plant;
  plant.step(0.1);
  const AxisState before = plant.state().axis[0];
  plant.slip_belt(0, 1);
  plant.step(0.2);
  const AxisState after = plant.state().axis[0];
  EXPECT_NEAR(after.axis_rad - before.axis_rad, deg(9), 1e-6);
  EXPECT_EQ(after.encoder_count, before.encoder_count);
  EXPECT_EQ(after.belt_slips, 1u);

  Plant ratchet(test::free_axis_params());
  ratchet.set_locked(0, true);
  ratchet.set_belt_slip_torque_nm(0, 4.0);
  ratchet.set_bridge(0, test::forward(799));
  double peak = 0;
  for (int k = 0; k < 500; ++k) {
    ratchet.step(0.001);
    peak = std::max(peak, ratchet.state().axis[0].belt_torque_nm);
  }
  const AxisState& r = ratchet.state().axis[0];
  EXPECT_LE(peak, 4.0 + 1e-9);
  EXPECT_GT(r.belt_slips, 3u);  // the gearbox runs on, a tooth at a time
  EXPECT_GT(r.gearbox_axis_rad, deg(9) * 3);
  EXPECT_EQ(r.axis_rad, 0.0);
}

// Driven past its range, axis 1 meets the hard stop 5 deg beyond 45 deg and stalls there.
TEST(DriveTrain, EndStop) {
  Plant plant;
  plant.set_bridge(0, test::forward(799));
  plant.step(1.0);
  const AxisState& a = plant.state().axis[0];
  EXPECT_TRUE(a.end_stop);
  EXPECT_NEAR(a.axis_rad, deg(50), deg(1));
  EXPECT_EQ(a.motor_rad_s, 0.0);
  EXPECT_GT(a.mean_current_a, 3.5);
}

}  // namespace
}  // namespace tendril::sim
