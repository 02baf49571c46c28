// The experiments' metrics (host/experiments/metrics.hpp) on synthetic series with known
// answers: RMSE and largest error, distances from a circle and a polyline, ISO 9283
// repeatability, and the interpolated first crossing used for contact onset.
#include "tendril/host/experiments/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "support/sweep.hpp"

namespace tendril::host::experiments {
namespace {

TEST(ExperimentMetrics, RmsAndMaxOfAKnownSeries) {
  const std::vector<double> e = {3, 4, 0, 1};
  EXPECT_DOUBLE_EQ(rms(e), std::sqrt((9.0 + 16 + 0 + 1) / 4));
  EXPECT_DOUBLE_EQ(max_value(e), 4);
  EXPECT_EQ(rms(std::vector<double>{}), 0);
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  const ErrorStats s = error_stats(e, t);
  EXPECT_EQ(s.samples, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, rms(e));
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.max_t_s, 0.1);
  EXPECT_THROW(error_stats(e, std::vector<double>{0.0}), std::invalid_argument);
}

TEST(ExperimentMetrics, ErrorNormsOfAConstantOffsetAreItsLength) {
  // A measured circle that lags its target by a constant 3-4-0 offset: every error is 5, so
  // the RMSE and the maximum are 5.
  std::vector<Vec3d> target, measured;
  for (int k = 0; k < 100; ++k) {
    const double a = 0.0628 * k;
    target.push_back({std::cos(a), std::sin(a), 0.5});
    measured.push_back({std::cos(a) + 3, std::sin(a) + 4, 0.5});
  }
  const std::vector<double> e = error_norms(measured, target);
  ASSERT_EQ(e.size(), 100u);
  EXPECT_NEAR(rms(e), 5, 1e-12);
  EXPECT_NEAR(max_value(e), 5, 1e-12);
  EXPECT_THROW(error_norms(measured, std::vector<Vec3d>(3)), std::invalid_argument);
}

TEST(ExperimentMetrics, DistanceToACircle) {
  const Vec3d c{0.475, 0, 0.6}, n{0, 0, 1};
  const double r = 0.15;
  for (int k = 0; k < 12; ++k) {
    const double a = 0.5236 * k;
    const Vec3d on{c[0] + r * std::cos(a), c[1] + r * std::sin(a), c[2]};
    EXPECT_NEAR(distance_to_circle(on, c, n, r), 0, 1e-12);
    const Vec3d out{c[0] + (r + 0.003) * std::cos(a), c[1] + (r + 0.003) * std::sin(a), c[2]};
    EXPECT_NEAR(distance_to_circle(out, c, n, r), 0.003, 1e-12);
    const Vec3d off{on[0], on[1], c[2] + 0.004};
    EXPECT_NEAR(distance_to_circle(off, c, n, r), 0.004, 1e-12);
    const Vec3d both{out[0], out[1], c[2] - 0.004};
    EXPECT_NEAR(distance_to_circle(both, c, n, r), 0.005, 1e-12);
  }
  // The centre is the radius away.
  EXPECT_NEAR(distance_to_circle(c, c, n, r), r, 1e-12);
}

TEST(ExperimentMetrics, DistanceToAClosedSquare) {
  const std::vector<Vec3d> sq = {{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}, {0, -1, -1}};
  EXPECT_NEAR(distance_to_polyline({0, 0, 0}, sq), 1, 1e-12);
  EXPECT_NEAR(distance_to_polyline({0, 1, 1}, sq), 0, 1e-12);
  EXPECT_NEAR(distance_to_polyline({0, 0.3, -1}, sq), 0, 1e-12);
  EXPECT_NEAR(distance_to_polyline({2, 0.3, -1}, sq), 2, 1e-12);
  EXPECT_NEAR(distance_to_polyline({0, 4, 5}, sq), 5, 1e-12);  // to the corner (1, 1): 3-4-5
  EXPECT_THROW(distance_to_polyline({0, 0, 0}, std::vector<Vec3d>{}), std::invalid_argument);
}

TEST(ExperimentMetrics, RepeatabilityOfAKnownSet) {
  // Barycentre at the origin; distances 1, 1, 3, 3: mean 2, sample sd sqrt(4/3).
  const std::vector<Vec3d> p = {{1, 0, 0}, {-1, 0, 0}, {0, 3, 0}, {0, -3, 0}};
  const Repeatability r = repeatability(p);
  EXPECT_EQ(r.n, 4u);
  for (double m : r.mean) EXPECT_NEAR(m, 0, 1e-15);
  EXPECT_DOUBLE_EQ(r.mean_distance, 2);
  EXPECT_NEAR(r.sd_distance, std::sqrt(4.0 / 3), 1e-15);
  EXPECT_NEAR(r.rp, 2 + 3 * std::sqrt(4.0 / 3), 1e-14);
  EXPECT_NEAR(r.axis_sd[0], std::sqrt(2.0 / 3), 1e-15);
  EXPECT_NEAR(r.axis_sd[1], std::sqrt(18.0 / 3), 1e-14);
  EXPECT_EQ(r.axis_sd[2], 0);
  EXPECT_DOUBLE_EQ(r.axis_range[0], 2);
  EXPECT_DOUBLE_EQ(r.axis_range[1], 6);
  ASSERT_EQ(r.deviations.size(), 4u);
  EXPECT_DOUBLE_EQ(r.deviations[2][1], 3);
}

TEST(ExperimentMetrics, RepeatabilityOfIdenticalPositionsIsZero) {
  const std::vector<Vec3d> p(20, Vec3d{0.5, 0.05, 0.58});
  const Repeatability r = repeatability(p);
  EXPECT_NEAR(r.rp, 0, 1e-15);
  EXPECT_NEAR(r.mean[0], 0.5, 1e-15);
  EXPECT_THROW(repeatability(std::vector<Vec3d>(1)), std::invalid_argument);
}

TEST(ExperimentMetrics, RepeatabilityIgnoresTranslationAndScalesWithTheSpread) {
  // Seeded random clouds: RP is the same after a shift and k times larger when scaled by k;
  // for points equidistant from their barycentre it is that distance.
  std::mt19937_64 rng(test::sweep_seed());
  std::normal_distribution<double> g(0, 1e-4);
  std::uniform_real_distribution<double> u(-1, 1);
  const long n = test::sweep_count(200);
  for (long i = 0; i < n; ++i) {
    std::vector<Vec3d> p, shifted, scaled;
    const Vec3d shift{u(rng), u(rng), u(rng)};
    const double k = 1 + 9 * (u(rng) + 1) / 2;
    for (int j = 0; j < 20; ++j) {
      const Vec3d d{g(rng), g(rng), g(rng)};
      p.push_back(d);
      shifted.push_back({d[0] + shift[0], d[1] + shift[1], d[2] + shift[2]});
      scaled.push_back({k * d[0], k * d[1], k * d[2]});
    }
    const double rp = repeatability(p).rp;
    ASSERT_GT(rp, 0);
    ASSERT_NEAR(repeatability(shifted).rp, rp, 1e-9 * (1 + rp)) << "case " << i;
    ASSERT_NEAR(repeatability(scaled).rp, k * rp, 1e-12) << "case " << i;
  }
  std::vector<Vec3d> ring;
  const double step = std::acos(-1.0) / 4;
  for (int j = 0; j < 8; ++j)
    ring.push_back({0.1 + 2e-4 * std::cos(step * j), 2e-4 * std::sin(step * j), 0.3});
  EXPECT_NEAR(repeatability(ring).rp, 2e-4, 1e-12);
}

TEST(ExperimentMetrics, FirstCrossingIsInterpolated) {
  // Penetration -2, -1, +1 mm at 0, 1, 2 ms: it crosses zero half-way, at 1.5 ms.
  const std::vector<double> d = {-2, -1, 1, 3}, t = {0, 1e-3, 2e-3, 3e-3};
  ASSERT_TRUE(first_crossing_s(d, t).has_value());
  EXPECT_NEAR(*first_crossing_s(d, t), 1.5e-3, 1e-15);
  // Exactly zero at a sample: that sample.
  EXPECT_NEAR(*first_crossing_s(std::vector<double>{-1, 0, 1}, std::vector<double>{0, 1, 2}), 1,
              1e-15);
  // Already inside at the first sample: its time.
  EXPECT_EQ(*first_crossing_s(std::vector<double>{0.5, 1}, std::vector<double>{7, 8}), 7);
  EXPECT_FALSE(first_crossing_s(std::vector<double>{-3, -2, -1}, std::vector<double>{0, 1, 2}));
  EXPECT_THROW(first_crossing_s(d, std::vector<double>{0}), std::invalid_argument);
}

TEST(ExperimentMetrics, FirstIndexAfterAStart) {
  const std::vector<double> v = {0, 5, 0, 7, 0};
  auto big = [](double x) { return x > 1; };
  EXPECT_EQ(first_index(v, big).value(), 1u);
  EXPECT_EQ(first_index(v, big, 2).value(), 3u);
  EXPECT_FALSE(first_index(v, big, 4).has_value());
}

}  // namespace
}  // namespace tendril::host::experiments
