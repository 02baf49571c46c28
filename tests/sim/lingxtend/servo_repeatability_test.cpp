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
Scatter measure(int axis, int trials, bool both_sides, std::uint64_t seed) {
  ServoParams p = paper_servo_params(axis);
  if (seed != 0) p.seed = seed;
  ServoAxis a(p);
  a.enable(true);
  a.run_us(50'000);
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

// The paper's seed and two others: the scatter is itself scattered (one 20-trial test is a
// sample), so the checks are on the median of three.
TEST(ServoRepeatability, SlidersScatterOfThePapersOrder) {
  const double paper_mm[2] = {0.017, 0.030};
  const std::uint64_t seeds[3] = {0, 7919, 15838};  // 0: paper_servo_params()'s own
  double median_mm[2] = {0, 0};
  for (int axis = 0; axis < 2; ++axis) {
    double range_mm[3];
    for (int k = 0; k < 3; ++k) {
      const Scatter s = measure(axis, 20, false, seeds[k]);
      range_mm[k] = 1e3 * s.range;
      std::printf("slider %d, seed %d: one side 3 sigma %.4f mm, range %.4f mm (encoder %.4f mm)\n",
                  axis + 1, k, 1e3 * s.three_sigma, 1e3 * s.range, 1e3 * s.encoder_range);
      // The drive holds its encoder to a few counts (0.3 um each): the scatter is the
      // carriage's.
      EXPECT_LT(s.encoder_range, 4 * 0.04 / 131072);
    }
    std::sort(range_mm, range_mm + 3);
    median_mm[axis] = range_mm[1];
    const Scatter b = measure(axis, 20, true, 0);
    std::printf(
        "slider %d: median range %.4f mm from one side, %.4f mm from both sides; "
        "paper %.3f mm\n",
        axis + 1, median_mm[axis], 1e3 * b.range, paper_mm[axis]);
    // Of the paper's order: within a factor of 3.
    EXPECT_GT(median_mm[axis], paper_mm[axis] / 3);
    EXPECT_LT(median_mm[axis], paper_mm[axis] * 3);
    // Approaching from both sides adds the play and the stretch under friction.
    EXPECT_GT(1e3 * b.range, median_mm[axis]);
  }
  // Slider 2's longer outer belt is the less repeatable, as in the paper.
  EXPECT_GT(median_mm[1], median_mm[0]);
}

}  // namespace
}  // namespace tendril::sim::lingxtend
