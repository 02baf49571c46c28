// Repeatability of the sliders as the paper measured it (section IV-B): 20 moves to the same
// point at 150 mm/s, the carriage's position read by a dial indicator (here: the load's true
// position) after each. The scatter comes out of the model's causes, the friction level drawn
// anew at each breakaway, the belt's stiffness, the play and the encoder's quantisation; the
// test measures it and checks that it is of the order the paper reports (Table III: slider 1
// 0.017 mm, slider 2 0.03 mm), not that it equals a value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "axis_testing.hpp"

namespace tendril::sim::lingxtend {
namespace {

struct Scatter {
  double three_sigma;    // 3 x the standard deviation of the stops (m)
  double range;          // largest - smallest stop (m)
  double encoder_range;  // the same for the encoder's reading (m)
};

// Moves `axis` between `home` and `target` `trials` times with a trapezoidal profile
// (150 mm/s, 1.5 m/s^2) sent every 1 ms, as the master's cycle would, and measures where the
// carriage stops at `target` after a 300 ms dwell. `both_sides`: approach from alternate sides.
Scatter measure(int axis, int trials, bool both_sides) {
  ServoAxis a = test::enabled_axis(axis);
  const double home = a.state().measured_position;
  auto move = [&](double from, double to) {
    test::move_trapezoid(a, from, to, 0.150, 1.5, 300'000);
  };
  const double target = home + 0.200;
  std::vector<double> stops, enc;
  for (int i = 0; i < trials; ++i) {
    const double start = both_sides && (i % 2) ? target + 0.100 : home;
    move(a.state().measured_position, start);
    move(start, target);
    stops.push_back(a.state().load_position);
    enc.push_back(a.state().measured_position);
  }
  double mean = 0;
  for (double s : stops) mean += s / trials;
  double var = 0;
  for (double s : stops) var += (s - mean) * (s - mean) / (trials - 1);
  const auto [lo, hi] = std::minmax_element(stops.begin(), stops.end());
  const auto [elo, ehi] = std::minmax_element(enc.begin(), enc.end());
  return Scatter{3 * std::sqrt(var), *hi - *lo, *ehi - *elo};
}

TEST(ServoRepeatability, SlidersScatterOfThePapersOrder) {
  const double paper_mm[2] = {0.017, 0.030};
  double measured[2] = {0, 0};
  for (int axis = 0; axis < 2; ++axis) {
    const Scatter s = measure(axis, 20, false);
    const Scatter b = measure(axis, 20, true);
    std::printf(
        "slider %d: one side 3 sigma %.4f mm range %.4f mm (encoder range %.4f mm); "
        "both sides 3 sigma %.4f mm range %.4f mm; paper %.3f mm\n",
        axis + 1, 1e3 * s.three_sigma, 1e3 * s.range, 1e3 * s.encoder_range, 1e3 * b.three_sigma,
        1e3 * b.range, paper_mm[axis]);
    measured[axis] = 1e3 * s.range;
    // The drive holds its encoder to a few counts (0.3 um each): the scatter is the carriage's.
    EXPECT_LT(s.encoder_range, 4 * 0.04 / 131072);
    // Of the paper's order: within a factor of 3 to 4.
    EXPECT_GT(1e3 * s.range, paper_mm[axis] / 4);
    EXPECT_LT(1e3 * s.range, paper_mm[axis] * 3);
    // Approaching from both sides adds the play.
    EXPECT_GT(b.range, s.range);
  }
  // Slider 2's longer outer belt is the less repeatable, as in the paper.
  EXPECT_GT(measured[1], measured[0]);
}

}  // namespace
}  // namespace tendril::sim::lingxtend
