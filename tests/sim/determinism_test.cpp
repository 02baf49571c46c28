// Identical inputs give bit-identical states; and how fast the plant runs (printed, never
// asserted).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "plant_testing.hpp"

namespace tendril::sim {
namespace {

using test::same_bits;

// A busy scene: three motors on changing duties at 490 Hz, a wall, a gripper closing on an
// object, a payload, a stuck encoder channel, uneven step sizes.
std::vector<PlantState> run_scene() {
  PlantParams pp = paper_plant_params();
  pp.bridge = l298n_params_490hz();
  pp.belts[2].backlash_deg = 0.5;
  Plant plant(pp);
  plant.set_payload_kg(0.3);
  plant.add_obstacle(half_space(Vec3<double>{{0.5, 0, 0}}, Vec3<double>{{-1, 0, 0}}));
  plant.place_object(0.02, 0.1);
  plant.set_gripper_us(1000);
  std::vector<PlantState> out;
  for (int k = 0; k < 400; ++k) {
    const u16 d = static_cast<u16>(60 + (k * 37) % 196);
    plant.set_bridge(0, (k / 50) % 2 ? test::forward(d) : test::reverse(d));
    plant.set_bridge(1, test::reverse(static_cast<u16>(255 - d / 2)));
    plant.set_bridge_pins(2, BridgePins{(k % 7) / 7.0, k % 3 == 0, k % 3 != 0});
    if (k == 150) plant.set_encoder_fault(2, Channel::A, ChannelFault::StuckHigh);
    plant.step(k % 2 ? 0.004 : 0.0061);
    out.push_back(plant.state());
  }
  return out;
}

bool same(const PlantState& a, const PlantState& b) {
  bool ok = same_bits(a.time_s, b.time_s) && same_bits(a.gripper.opening_m, b.gripper.opening_m);
  for (usize i = 0; i < 3; ++i) {
    const AxisState &x = a.axis[i], &y = b.axis[i];
    ok = ok && same_bits(x.axis_rad, y.axis_rad) && same_bits(x.axis_rad_s, y.axis_rad_s) &&
         same_bits(x.motor_rad, y.motor_rad) && same_bits(x.motor_rad_s, y.motor_rad_s) &&
         same_bits(x.current_a, y.current_a) && same_bits(x.terminal_v, y.terminal_v) &&
         same_bits(x.belt_torque_nm, y.belt_torque_nm) && same_bits(x.sense_a, y.sense_a) &&
         x.encoder_count == y.encoder_count && x.encoder.a == y.encoder.a && x.encoder.b == y.encoder.b;
    ok = ok && same_bits(a.endpoint_m[i], b.endpoint_m[i]) &&
         same_bits(a.contact_force_n[i], b.contact_force_n[i]);
  }
  return ok;
}

TEST(Determinism, TwoRunsAreBitIdentical) {
  const std::vector<PlantState> a = run_scene(), b = run_scene();
  ASSERT_EQ(a.size(), b.size());
  for (usize k = 0; k < a.size(); ++k) ASSERT_TRUE(same(a[k], b[k])) << "step " << k;
  // The scene is not idle: things moved and touched.
  EXPECT_GT(std::fabs(a.back().axis[0].motor_rad), 10.0);
  EXPECT_NE(a.back().axis[1].encoder_count, 0);
  bool touched = false;
  for (const PlantState& s : a) touched = touched || s.contact_force_n[0] != 0;
  EXPECT_TRUE(touched);
  // A different input changes the outcome (the comparison can fail).
  std::vector<PlantState> c = a;
  c[200].axis[0].motor_rad += 1e-12;
  EXPECT_FALSE(same(a[200], c[200]));
}

// Simulated seconds per wall-clock second for the three-motor arm, all motors switching at
// 20 kHz. Printed for the record; a timing assertion would make the suite flaky.
TEST(Determinism, SpeedReport) {
  Plant plant;
  plant.set_payload_kg(1.0);
  const double sim_s = 2.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 2000; ++k) {
    const u16 d = static_cast<u16>(k % 400 < 200 ? 600 : 700);
    const bool fwd = (k / 250) % 2 == 0;
    for (usize i = 0; i < 3; ++i) plant.set_bridge(i, fwd ? test::forward(d) : test::reverse(d));
    plant.step(sim_s / 2000);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("plant speed: %.1f simulated s per wall s (%.0f sub-steps of %.0f us per s)\n",
              sim_s / wall, 1.0 / plant.max_substep_s(), plant.max_substep_s() * 1e6);
  RecordProperty("sim_seconds_per_wall_second", std::to_string(sim_s / wall));
  EXPECT_NEAR(plant.time_s(), sim_s, 1e-9);
}

}  // namespace
}  // namespace tendril::sim
