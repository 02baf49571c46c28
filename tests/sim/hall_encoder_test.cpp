// The Hall encoder: 44 counts per motor turn, A leading B going forward, faults acting on the
// count as on the hardware, and the plant's counts following the drive axis.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "plant_testing.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/sim/hall_encoder.hpp"

namespace tendril::sim {
namespace {

constexpr double k_turn = 2.0 * std::numbers::pi;

// Turns the encoder from `from` to `to` (rad) in small steps, recording the distinct levels.
std::vector<EncoderLevels> turn(HallEncoder& e, double from, double to, int steps = 2000) {
  std::vector<EncoderLevels> seen{e.levels()};
  for (int k = 1; k <= steps; ++k) {
    e.update(from + (to - from) * k / steps);
    const EncoderLevels l = e.levels();
    if (l.a != seen.back().a || l.b != seen.back().b) seen.push_back(l);
  }
  return seen;
}

TEST(HallEncoder, FortyFourCountsPerMotorTurn) {
  HallEncoder e(11, 0.125);
  e.power_up(0.0);
  EXPECT_EQ(e.count(), 0);
  turn(e, 0, k_turn);
  EXPECT_EQ(e.count(), 44);
  turn(e, k_turn, 10 * k_turn, 20000);
  EXPECT_EQ(e.count(), 440);
  turn(e, 10 * k_turn, -2 * k_turn, 30000);
  EXPECT_EQ(e.count(), -88);
  EXPECT_EQ(e.illegal_transitions(), 0u);
  // One big move still decodes every edge on the way.
  e.update(5 * k_turn);
  EXPECT_EQ(e.count(), 220);
  EXPECT_EQ(e.edges(), 440u + 528u + 308u);
}

TEST(HallEncoder, ALeadsBGoingForward) {
  HallEncoder e(11, 0.125);
  e.power_up(0.0);  // phase 1/8: quarter 0, (A, B) = (1, 0)
  const std::vector<EncoderLevels> fwd = turn(e, 0, k_turn / 11);  // one pulse period
  ASSERT_EQ(fwd.size(), 5u);
  const bool a[5] = {true, true, false, false, true}, b[5] = {false, true, true, false, false};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(fwd[k].a, a[k]) << k;
    EXPECT_EQ(fwd[k].b, b[k]) << k;
  }
  // Backwards the same states come in the reverse order: B changes first.
  const std::vector<EncoderLevels> back = turn(e, k_turn / 11, 0);
  ASSERT_EQ(back.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(back[k].a, a[4 - k]) << k;
    EXPECT_EQ(back[k].b, b[4 - k]) << k;
  }
  EXPECT_EQ(e.count(), 0);
}

TEST(HallEncoder, StuckChannelStopsTheCount) {
  HallEncoder e(11, 0.125);
  e.power_up(0.0);
  turn(e, 0, k_turn);
  ASSERT_EQ(e.count(), 44);
  e.set_fault(Channel::B, ChannelFault::StuckLow);
  const std::vector<EncoderLevels> seen = turn(e, k_turn, 6 * k_turn, 20000);
  for (const EncoderLevels& l : seen) EXPECT_FALSE(l.b);
  // A's edges alternate +1 and -1: the count dithers by one and goes nowhere.
  EXPECT_NEAR(e.count(), 44, 1);
  EXPECT_EQ(e.illegal_transitions(), 0u);
  EXPECT_GT(e.edges(), 44u + 100u);  // A still toggles
  // The sensor itself still switches; only the pin is stuck.
  e.update(6 * k_turn + k_turn / 44);  // a quarter period on: (A, B) = (1, 1)
  EXPECT_TRUE(e.sensor_levels().b);
  EXPECT_FALSE(e.levels().b);
  // Repaired, the count goes on from where it was left.
  e.set_fault(Channel::B, ChannelFault::None);
  turn(e, 6 * k_turn + k_turn / 44, 7 * k_turn + k_turn / 44);
  EXPECT_NEAR(e.count(), 88, 1);
}

TEST(HallEncoder, DisconnectedChannelReadsHigh) {
  HallEncoder e(11, 0.125);
  e.power_up(0.0);
  e.set_fault(Channel::A, ChannelFault::Disconnected);
  const std::vector<EncoderLevels> seen = turn(e, 0, 3 * k_turn, 6000);
  for (const EncoderLevels& l : seen) EXPECT_TRUE(l.a);
  EXPECT_NEAR(e.count(), 0, 1);
  HallEncoder both(11, 0.125);
  both.power_up(0.0);
  both.set_fault(Channel::A, ChannelFault::StuckHigh);
  both.set_fault(Channel::B, ChannelFault::StuckHigh);
  turn(both, 0, 3 * k_turn, 6000);
  EXPECT_NEAR(both.count(), 0, 1);
}

// In the plant: a forward command makes the counts rise with the axis angle, and one joint
// revolution is counts_per_axis_rev counts (20533 1/3 for 44 x 280 x 40/24).
TEST(HallEncoder, PlantCountsFollowTheDriveAxis) {
  const PlantParams pp = test::free_axis_params();
  Plant plant(pp);
  const worm3dof::Model<double>& m = pp.model;
  const double start = plant.state().axis[0].gearbox_axis_rad;
  plant.set_bridge(0, test::forward(799));
  double prev_turned = 0;
  i32 prev_count = 0;
  double count_at_one_rev = -1;
  for (int k = 0; k < 4200; ++k) {
    plant.step(0.001);
    const AxisState& a = plant.state().axis[0];
    const double turned = a.gearbox_axis_rad - start;
    EXPECT_NEAR(a.encoder_count, worm3dof::counts_from_axis_angle(m, turned), 1.0) << k;
    if (count_at_one_rev < 0 && turned >= k_turn) {  // interpolate at exactly one turn
      count_at_one_rev = prev_count + (a.encoder_count - prev_count) * (k_turn - prev_turned) / (turned - prev_turned);
    }
    prev_turned = turned;
    prev_count = a.encoder_count;
  }
  ASSERT_GT(count_at_one_rev, 0);
  EXPECT_NEAR(count_at_one_rev, worm3dof::counts_per_axis_rev(m), 1.5);
  EXPECT_NEAR(worm3dof::counts_per_axis_rev(m), 20533.33, 0.01);
  // The motor shaft: 44 counts a turn.
  EXPECT_NEAR(plant.state().axis[0].encoder_count, plant.state().axis[0].motor_rad * 44.0 / k_turn, 1.0);
  // Reverse: the counts come back down.
  plant.set_bridge(0, test::reverse(799));
  const i32 top = plant.state().axis[0].encoder_count;
  plant.step(0.5);
  EXPECT_LT(plant.state().axis[0].encoder_count, top - 1500);  // 5350 counts/s at full speed
}

// A motor wired the other way round runs backwards on a forward command, and its counts fall:
// the sign follows the axis, not the command.
TEST(HallEncoder, SwappedMotorLeadsCountDown) {
  PlantParams pp = test::free_axis_params();
  pp.motor_reversed[0] = true;
  Plant plant(pp);
  plant.set_bridge(0, test::forward(799));
  plant.step(0.2);
  EXPECT_LT(plant.state().axis[0].axis_rad, -0.2);
  EXPECT_LT(plant.state().axis[0].encoder_count, -800);
}

TEST(HallEncoder, PlantEncoderFaultOnOneAxis) {
  Plant plant(test::free_axis_params());
  plant.set_encoder_fault(0, Channel::A, ChannelFault::StuckLow);
  plant.set_bridge(0, test::forward(799));
  plant.step(0.3);
  EXPECT_GT(plant.state().axis[0].axis_rad, 0.3);  // the axis turns...
  EXPECT_NEAR(plant.encoder_count(0), 0, 1);       // ...unseen
  EXPECT_FALSE(plant.encoder_levels(0).a);
}

}  // namespace
}  // namespace tendril::sim
