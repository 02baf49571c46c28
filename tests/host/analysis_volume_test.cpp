// The workspace sampler's volume estimators on shapes of known volume: a ball and a spherical
// shell, sampled uniformly in a bounding box (hit or miss) and in a parameter space (radius,
// polar angle, azimuth) whose density is far from uniform, as an arm's is. The true volume
// must lie within 3 sigma of the change-of-variables estimate and within the voxel estimate's
// bound, and both uncertainties must shrink as the sample count grows.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
// (rho, z), whose map (r, polar) -> (rho, z) has |det| = r.
class ParamShell final : public WorkspaceModel {
 public:
  ParamShell(double r0, double r1) : r0_(r0), r1_(r1) {}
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

 private:
  double r0_, r1_;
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
