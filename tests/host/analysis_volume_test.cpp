// The workspace sampler's volume estimators on shapes of known volume: a ball and a spherical
// shell, sampled uniformly in a bounding box (hit or miss) and in a parameter space (radius,
// polar angle, azimuth) whose density is far from uniform, as an arm's is. The true volume
// must lie within 3 sigma of the change-of-variables estimate and within the voxel estimate's
// bound, and both uncertainties must shrink as the sample count grows. The hit-or-miss
// estimate of an arm that tests membership (a ball, a shell, a box) must cover the truth as
// often as its standard error says, at the LingXtend paper's 1000 points.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tendril/host/analysis/occupancy.hpp"
#include "tendril/host/analysis/workspace.hpp"

namespace tendril::host::analysis {
namespace {

constexpr double k_pi = std::numbers::pi;

double shell_volume(double r0, double r1) {
  return 4.0 / 3.0 * k_pi * (r1 * r1 * r1 - r0 * r0 * r0);
}

// Uniform in the box [-r1, r1]^3; valid inside the shell r0 <= |p| <= r1; density 1.
class BoxShell final : public WorkspaceModel {
 public:
  BoxShell(double r0, double r1) : r0_(r0), r1_(r1) {}
  std::vector<Interval> sample_box() const override {
    return {{-r1_, r1_}, {-r1_, r1_}, {-r1_, r1_}};
  }
  std::vector<std::string> sample_names() const override { return {"x", "y", "z"}; }
  void evaluate(const double* q, std::size_t n, WorkspaceSample* out) const override {
    for (std::size_t i = 0; i < n; ++i, q += 3) {
      const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      out[i] = WorkspaceSample{q[0], q[1], q[2], 1.0, 0, 0, 0, r >= r0_ && r <= r1_};
    }
  }
  bool has_volume_density() const override { return true; }
  bool has_section() const override { return false; }
  bool has_section_density() const override { return false; }
  std::string section_u_name() const override { return ""; }
  std::string section_v_name() const override { return ""; }
  std::string section_description() const override { return ""; }

 private:
  double r0_, r1_;
};

// (r, polar angle, azimuth) uniform over [r0, r1] x [0, pi] x [0, 2 pi]: |det| = r^2 sin(polar).
// The samples crowd towards the centre and the poles; the section is the meridian half plane
// (rho, z), whose map (r, polar) -> (rho, z) has |det| = r. With `membership`, it also tests
// points for hit or miss, in a box larger than the shell (so that some points miss outside too).
class ParamShell final : public WorkspaceModel {
 public:
  ParamShell(double r0, double r1, bool membership = false)
      : r0_(r0), r1_(r1), membership_(membership) {}
  std::vector<Interval> sample_box() const override {
    return {{r0_, r1_}, {0, k_pi}, {0, 2 * k_pi}};
  }
  std::vector<std::string> sample_names() const override { return {"r", "polar", "azimuth"}; }
  void evaluate(const double* q, std::size_t n, WorkspaceSample* out) const override {
    for (std::size_t i = 0; i < n; ++i, q += 3) {
      const double r = q[0], rho = r * std::sin(q[1]), z = r * std::cos(q[1]);
      // Densities per unit of the whole box: the section's does not depend on the azimuth.
      out[i] = WorkspaceSample{rho * std::cos(q[2]),
                               rho * std::sin(q[2]),
                               z,
                               r * r * std::sin(q[1]),
                               rho,
                               z,
                               r / (2 * k_pi),
                               true};
    }
  }
  bool has_volume_density() const override { return true; }
  bool has_section() const override { return true; }
  bool has_section_density() const override { return true; }
  std::string section_u_name() const override { return "rho_mm"; }
  std::string section_v_name() const override { return "z_mm"; }
  std::string section_description() const override { return "meridian half plane"; }

  bool has_membership() const override { return membership_; }
  bool contains(const Point& p) const override {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return r >= r0_ && r <= r1_;
  }
  std::vector<Interval> bounding_box() const override {
    const double h = 1.2 * r1_;
    return {{-h, h}, {-h, h}, {-h, h}};
  }
  // The half plane rho >= 0 of the meridian y = 0.
  std::vector<Interval> section_box() const override { return {{0, 1.1 * r1_}, {-r1_, r1_}}; }
  Point section_point(double u, double v) const override { return Point{{u, 0, v}}; }

 private:
  double r0_, r1_;
  bool membership_;
};

// The box [lo, hi]: its coordinates sampled uniformly (density 1, one-to-one), points tested in a
// box twice as large about its centre.
class Cuboid final : public WorkspaceModel {
 public:
  Cuboid(Point lo, Point hi) : lo_(lo), hi_(hi) {}
  std::vector<Interval> sample_box() const override {
    return {{lo_[0], hi_[0]}, {lo_[1], hi_[1]}, {lo_[2], hi_[2]}};
  }
  std::vector<std::string> sample_names() const override { return {"x", "y", "z"}; }
  void evaluate(const double* q, std::size_t n, WorkspaceSample* out) const override {
    for (std::size_t i = 0; i < n; ++i, q += 3)
      out[i] = WorkspaceSample{q[0], q[1], q[2], 1.0, 0, 0, 0, true};
  }
  bool has_volume_density() const override { return true; }
  bool has_section() const override { return false; }
  bool has_section_density() const override { return false; }
  std::string section_u_name() const override { return ""; }
  std::string section_v_name() const override { return ""; }
  std::string section_description() const override { return ""; }
  bool has_membership() const override { return true; }
  bool contains(const Point& p) const override {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= lo_[a] && p[a] <= hi_[a])) return false;
    return true;
  }
  std::vector<Interval> bounding_box() const override {
    std::vector<Interval> b;
    for (int a = 0; a < 3; ++a) {
      const double c = (lo_[a] + hi_[a]) / 2, h = hi_[a] - lo_[a];
      b.push_back({c - h, c + h});
    }
    return b;
  }
  double volume() const { return (hi_[0] - lo_[0]) * (hi_[1] - lo_[1]) * (hi_[2] - lo_[2]); }

 private:
  Point lo_, hi_;
};

WorkspaceResult run(const WorkspaceModel& m, std::uint64_t n, std::uint64_t seed = 7) {
  WorkspaceOptions o;
  o.samples = n;
  o.seed = seed;
  return sample_workspace(m, o);
}

void expect_within(const WorkspaceResult& r, double truth, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_GT(r.volume_m3.sigma, 0);
  EXPECT_LE(std::fabs(r.volume_m3.estimate - truth), 3 * r.volume_m3.sigma)
      << "estimate " << r.volume_m3.estimate << " sigma " << r.volume_m3.sigma;
  EXPECT_LE(std::fabs(r.voxels.estimate - truth), r.voxels.bound)
      << "voxels " << r.voxels.estimate << " bound " << r.voxels.bound;
  EXPECT_LE(std::fabs(r.voxels_coarse.estimate - truth), r.voxels_coarse.bound);
  EXPECT_EQ(r.outside_grid, 0u);
}

TEST(AnalysisVolume, BallSampledInItsBox) {
  const BoxShell ball(0.0, 0.5);
  expect_within(run(ball, 200000), shell_volume(0, 0.5), "ball, box sampling");
}

TEST(AnalysisVolume, ShellSampledInItsBox) {
  const BoxShell shell(0.3, 0.5);
  expect_within(run(shell, 200000), shell_volume(0.3, 0.5), "shell, box sampling");
}

TEST(AnalysisVolume, BallSampledInParameterSpace) {
  const ParamShell ball(0.0, 0.5);
  expect_within(run(ball, 200000), shell_volume(0, 0.5), "ball, parameter sampling");
}

TEST(AnalysisVolume, ShellSampledInParameterSpace) {
  const ParamShell shell(0.3, 0.5);
  const WorkspaceResult r = run(shell, 200000);
  expect_within(r, shell_volume(0.3, 0.5), "shell, parameter sampling");
  // The meridian section is a half annulus: pi (r1^2 - r0^2) / 2.
  const double area = k_pi * (0.25 - 0.09) / 2;
  EXPECT_LE(std::fabs(r.section_area_m2.estimate - area), 3 * r.section_area_m2.sigma);
  EXPECT_LE(std::fabs(r.pixels.estimate - area), r.pixels.bound);
}

TEST(AnalysisVolume, UncertaintiesShrinkWithTheSampleCount) {
  const ParamShell shell(0.3, 0.5);
  const WorkspaceResult a = run(shell, 20000), b = run(shell, 320000);
  // Sixteen times the samples: a quarter of the standard error, and cells 16^(1/3) = 2.5 times
  // finer, so a bound about 2.5 times smaller.
  EXPECT_NEAR(b.volume_m3.sigma / a.volume_m3.sigma, 0.25, 0.03);
  EXPECT_LT(b.voxels.bound, 0.6 * a.voxels.bound);
  EXPECT_LT(b.voxels.cell_m, 0.5 * a.voxels.cell_m);
  EXPECT_LT(b.pixels.bound, 0.6 * a.pixels.bound);
}

// Hit or miss of one shape, repeated over 2000 seeds at the paper's 1000 points: the share of
// runs whose estimate lies within 1, 2 and 3 stated standard errors of the truth, and the
// spread of the estimates against the stated standard error.
void expect_honest_hit_or_miss(const WorkspaceModel& m, double truth, const char* what) {
  SCOPED_TRACE(what);
  constexpr int k_runs = 2000;
  constexpr std::uint64_t k_points = 1000;
  int within[3] = {0, 0, 0};
  double sum = 0, sum2 = 0, sigma = 0;
  for (int seed = 1; seed <= k_runs; ++seed) {
    const HitOrMissEstimate e = hit_or_miss(
        m.bounding_box(), k_points, static_cast<std::uint64_t>(seed), 3, 1, [&](const double* p) {
          return m.contains(Point{{p[0], p[1], p[2]}});
        });
    ASSERT_EQ(e.points, k_points);
    for (int k = 0; k < 3; ++k)
      if (std::fabs(e.estimate - truth) <= (k + 1) * e.sigma) ++within[k];
    sum += e.estimate;
    sum2 += e.estimate * e.estimate;
    sigma += e.sigma / k_runs;
  }
  // A normal count gives 68.3 %, 95.4 % and 99.7 %; the limits allow for 2000 runs (about
  // four standard deviations of each share).
  EXPECT_GE(within[0], 0.64 * k_runs);
  EXPECT_LE(within[0], 0.73 * k_runs);
  EXPECT_GE(within[1], 0.935 * k_runs);
  EXPECT_LE(within[1], 0.975 * k_runs);
  EXPECT_GE(within[2], 0.99 * k_runs);
  const double mean = sum / k_runs, sd = std::sqrt((sum2 - sum * mean) / (k_runs - 1));
  EXPECT_NEAR(mean, truth, 4 * sd / std::sqrt(k_runs));  // no bias
  EXPECT_NEAR(sd / sigma, 1.0, 0.06);                    // the stated sigma is the spread
  // Useful: at 1000 points a few per cent of the volume.
  EXPECT_LT(sigma / truth, 0.1);
}

TEST(AnalysisVolume, HitOrMissCoversTheTruthAsOftenAsItsSigmaSays) {
  expect_honest_hit_or_miss(ParamShell(0.0, 0.5, true), shell_volume(0, 0.5), "ball");
  expect_honest_hit_or_miss(ParamShell(0.3, 0.5, true), shell_volume(0.3, 0.5), "shell");
  const Cuboid box(Point{{-0.2, -0.1, 0.0}}, Point{{0.3, 0.1, 0.4}});
  expect_honest_hit_or_miss(box, box.volume(), "box");
}

TEST(AnalysisVolume, SamplerAddsHitOrMissForAModelThatTestsMembership) {
  const ParamShell shell(0.3, 0.5, true);
  WorkspaceOptions o;
  o.samples = 1000;  // the LingXtend paper's count
  o.seed = 11;
  const WorkspaceResult r = sample_workspace(shell, o);
  ASSERT_TRUE(r.has_membership);
  EXPECT_EQ(r.volume_hit_or_miss.points, 1000u);
  EXPECT_NEAR(r.volume_hit_or_miss.box_measure, std::pow(1.2, 3), 1e-12);
  EXPECT_LE(std::fabs(r.volume_hit_or_miss.estimate - shell_volume(0.3, 0.5)),
            3 * r.volume_hit_or_miss.sigma);
  // The section: half the annulus of the meridian plane.
  const double area = k_pi * (0.25 - 0.09) / 2;
  EXPECT_EQ(r.section_hit_or_miss.points, 1000u);
  EXPECT_LE(std::fabs(r.section_hit_or_miss.estimate - area), 3 * r.section_hit_or_miss.sigma);
  // Every sampled endpoint passes the test.
  EXPECT_EQ(r.membership_checked, r.plot_points.size());
  EXPECT_EQ(r.membership_misses, 0u);
  // At this count the voxels say nothing useful, and say so.
  EXPECT_NE(occupancy_caveat(r.voxels, r.volume_m3.estimate, r.volume_m3.sigma)
                .find("too coarse to quote"),
            std::string::npos);
  // The points are capped; the same counts on any number of threads.
  o.samples = 5000;
  o.max_membership_points = 2000;
  o.threads = 1;
  const WorkspaceResult a = sample_workspace(shell, o);
  o.threads = 3;
  const WorkspaceResult b = sample_workspace(shell, o);
  EXPECT_EQ(a.volume_hit_or_miss.points, 2000u);
  EXPECT_EQ(a.volume_hit_or_miss.hits, b.volume_hit_or_miss.hits);
  EXPECT_EQ(a.section_hit_or_miss.hits, b.section_hit_or_miss.hits);
  // A model that cannot test membership gets none, nor does a run that asks for none.
  EXPECT_FALSE(run(ParamShell(0.3, 0.5), 1000).has_membership);
  o.max_membership_points = 0;
  const WorkspaceResult c = sample_workspace(shell, o);
  EXPECT_FALSE(c.has_membership);
  EXPECT_EQ(c.volume_hit_or_miss.points, 0u);
  EXPECT_EQ(c.membership_checked, 0u);
}

TEST(AnalysisVolume, HitOrMissStatesAnUncertaintyWithNoHitOrNoMiss) {
  const HitOrMissEstimate none = hit_or_miss_estimate(0, 1000, 2.0);
  EXPECT_EQ(none.estimate, 0);
  EXPECT_GT(none.sigma, 0);
  const HitOrMissEstimate all = hit_or_miss_estimate(1000, 1000, 2.0);
  EXPECT_EQ(all.estimate, 2.0);
  EXPECT_GT(all.sigma, 0);
  // Halfway: 2 sqrt(1/4 / 1000) = 0.0316, to the rounding of the (hits + 1/2)/(points + 1) share.
  EXPECT_NEAR(hit_or_miss_estimate(500, 1000, 2.0).sigma, 0.0316, 1e-4);
}

TEST(AnalysisVolume, OccupancyCaveats) {
  OccupancyEstimate e;
  e.estimate = 0.40;
  e.bound = 0.02;
  EXPECT_EQ(occupancy_caveat(e, 0.41, 0.001), "");  // agrees, fine enough
  EXPECT_EQ(occupancy_caveat(e, 0, -1), "");        // nothing to compare with
  // 15 % below a reference of small error: beyond its bound and 3 sigma.
  EXPECT_EQ(occupancy_caveat(e, 0.47, 0.001).rfind("15 % low", 0), 0u);
  e.bound = 0.2;
  EXPECT_EQ(occupancy_caveat(e, 0, -1), "too coarse to quote: the bound is 50 % of it");
}

TEST(AnalysisVolume, OccupancyCountsBoundaryCellsExactly) {
  GridSpec g;
  g.dims = 3;
  g.cell_m = 1;
  g.cells[0] = 70;  // more than one 64-cell word per row
  g.cells[1] = g.cells[2] = 20;
  OccupancyGrid grid(g);
  // A 60 x 10 x 10 block of cells spanning a word boundary: 8 x 58 interior cells stay.
  for (int i = 3; i < 63; ++i)
    for (int j = 5; j < 15; ++j)
      for (int k = 5; k < 15; ++k) EXPECT_TRUE(grid.mark(i + 0.5, j + 0.5, k + 0.5));
  const OccupancyEstimate e = grid.estimate();
  EXPECT_EQ(e.occupied, 6000u);
  EXPECT_EQ(e.boundary, 6000u - 58u * 8u * 8u);
  EXPECT_DOUBLE_EQ(e.estimate, 6000.0 - 0.5 * static_cast<double>(e.boundary));
  const OccupancyEstimate c = grid.coarsened().estimate();
  EXPECT_EQ(c.occupied, 31u * 6u * 6u);  // cells 1..31, 2..7, 2..7 of the coarse grid
  EXPECT_FALSE(grid.mark(-0.1, 1, 1));
  EXPECT_FALSE(grid.mark(70.0, 1, 1));
  EXPECT_FALSE(grid.mark(NAN, 1, 1));
  EXPECT_TRUE(grid.marked(3, 5, 5));
  EXPECT_FALSE(grid.marked(2, 5, 5));
}

TEST(AnalysisVolume, PixelBoundaryUsesEightNeighbours) {
  GridSpec g;
  g.dims = 2;
  g.cell_m = 0.5;
  g.cells[0] = g.cells[1] = 16;
  OccupancyGrid grid(g);
  for (int i = 2; i < 12; ++i)
    for (int j = 2; j < 12; ++j) grid.mark(0.5 * i + 0.25, 0.5 * j + 0.25);
  const OccupancyEstimate e = grid.estimate();
  EXPECT_EQ(e.occupied, 100u);
  EXPECT_EQ(e.boundary, 36u);
  EXPECT_DOUBLE_EQ(e.estimate, (100 - 18) * 0.25);
  EXPECT_DOUBLE_EQ(e.bound, 18 * 0.25);
}

}  // namespace
}  // namespace tendril::host::analysis
