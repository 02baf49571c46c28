// The worm-drive arm's Monte Carlo workspace against independent answers: the envelope against
// its analytic extremes (approached from inside), the volume and the section area against a
// fine deterministic grid of the arm's vertical plane revolved over theta1's range, and the
// result's independence of the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/sweep.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "tendril/host/analysis/workspace.hpp"
#include "tendril/host/analysis/worm3dof_arm.hpp"

namespace tendril::host::analysis {
namespace {

constexpr double k_deg = std::numbers::pi / 180;

const worm3dof::Model<double> k_model = worm3dof::default_model<double>();

WorkspaceResult sample(std::uint64_t n, unsigned threads = 0, std::uint64_t seed = 11) {
  static const std::unique_ptr<Arm> arm = make_worm3dof_arm(k_model);
  WorkspaceOptions o;
  o.samples = n;
  o.threads = threads;
  o.seed = seed;
  return sample_workspace(arm->workspace(), o);
}

// Extremes of the arm's vertical plane, derived for this model's ranges (docs/analysis.md):
//  R = L2 c2 + L3 c23 + L4 is largest with theta2 at 35 deg and theta2 + theta3 at 0, smallest
//  with theta2 at 145 deg and theta2 + theta3 at 110 deg (both cosines as negative as allowed);
//  z - L1 = L2 s2 + L3 s23 = 2 L sin(theta2 + theta3/2) cos(theta3/2) for L2 = L3 = L is largest
//  at theta3 = -35 deg, theta2 = 107.5 deg, and smallest at theta2 = 35 deg, theta2 + theta3 =
//  -90 deg.
struct PlanarExtremes {
  double r_max, r_min, z_max, z_min;
};

PlanarExtremes analytic_extremes() {
  const double l1 = k_model.l1_m, l2 = k_model.l2_m, l3 = k_model.l3_m, l4 = k_model.l4_m;
  return {l2 * std::cos(35 * k_deg) + l3 + l4,
          l2 * std::cos(145 * k_deg) + l3 * std::cos(110 * k_deg) + l4,
          l1 + 2 * l2 * std::cos(17.5 * k_deg), l1 + l2 * std::sin(35 * k_deg) - l3};
}

// The same extremes from a dense grid over (theta2, theta3) through the core's FK: a check of
// the derivation.
PlanarExtremes grid_extremes() {
  PlanarExtremes e{-1e9, 1e9, -1e9, 1e9};
  const int n = 1100;  // 0.1 deg steps
  for (int i = 0; i <= n; ++i)
    for (int k = 0; k <= n; ++k) {
      const double t2 =
          k_model.joint_rad[1].min + (k_model.joint_rad[1].max - k_model.joint_rad[1].min) * i / n;
      const double t3 =
          k_model.joint_rad[2].min + (k_model.joint_rad[2].max - k_model.joint_rad[2].min) * k / n;
      const worm3dof::Endpoint<double> p =
          worm3dof::forward(k_model, worm3dof::complete(k_model, 0.0, t2, t3));
      e.r_max = std::max(e.r_max, p.p_m[0]);
      e.r_min = std::min(e.r_min, p.p_m[0]);
      e.z_max = std::max(e.z_max, p.p_m[2]);
      e.z_min = std::min(e.z_min, p.p_m[2]);
    }
  return e;
}

TEST(AnalysisWorkspace, AnalyticExtremesMatchADenseGrid) {
  const PlanarExtremes a = analytic_extremes(), g = grid_extremes();
  // The grid holds every extreme's configuration (multiples of 0.1 deg): equal to rounding.
  EXPECT_NEAR(a.r_max, g.r_max, 1e-12);
  EXPECT_NEAR(a.r_min, g.r_min, 1e-12);
  EXPECT_NEAR(a.z_max, g.z_max, 1e-12);
  EXPECT_NEAR(a.z_min, g.z_min, 1e-12);
  EXPECT_NEAR(a.r_max, 0.720746, 1e-6);  // 720.746 mm
  EXPECT_NEAR(a.r_min, -0.173352, 1e-6);
}

TEST(AnalysisWorkspace, EnvelopeApproachesTheAnalyticExtremesFromInside) {
  const PlanarExtremes a = analytic_extremes();
  const double s45 = std::sin(45 * k_deg);
  // x: R at theta1 = 0; y: R_max sin 45 deg; z does not depend on theta1.
  const double lo[3] = {a.r_min, -a.r_max * s45, a.z_min};
  const double hi[3] = {a.r_max, a.r_max * s45, a.z_max};
  const long n = std::max(tendril::test::sweep_count(1000000), 1000000L);  // the 4 mm needs 1e6
  // The first chunks of a run are the same samples whatever its length: the envelope of 10 N
  // holds that of N, and both lie inside the analytic one (the float FK rounds to 1e-7 m).
  const WorkspaceResult small = sample(static_cast<std::uint64_t>(n / 10));
  const WorkspaceResult big = sample(static_cast<std::uint64_t>(n));
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_GE(big.envelope_m[i].min, lo[i] - 1e-6);
    EXPECT_LE(big.envelope_m[i].max, hi[i] + 1e-6);
    EXPECT_LE(big.envelope_m[i].min, small.envelope_m[i].min);
    EXPECT_GE(big.envelope_m[i].max, small.envelope_m[i].max);
    // A million samples come within 4 mm of every extreme.
    EXPECT_LT(big.envelope_m[i].min - lo[i], 0.004);
    EXPECT_LT(hi[i] - big.envelope_m[i].max, 0.004);
  }
  EXPECT_LE(big.max_horizontal_radius_m, a.r_max + 1e-6);
  EXPECT_GT(big.max_horizontal_radius_m, a.r_max - 0.002);
}

// The arm's vertical plane on a grid of cells h wide: a cell is in the region when the core's
// IK solves its centre (R, 0, z) inside every range (the back reach for R < 0). The volume is
// that region revolved over theta1's range, V = dtheta1 * sum |R| h^2.
struct PlaneGrid {
  double area_m2 = 0, volume_m3 = 0;
};

PlaneGrid plane_grid(double h) {
  PlaneGrid g;
  const double dtheta1 = k_model.joint_rad[0].max - k_model.joint_rad[0].min;
  for (double r = -0.2 + h / 2; r < 0.75; r += h)
    for (double z = 0.15 + h / 2; z < 0.9; z += h)
      if (worm3dof::inverse(k_model, Vec3<double>{{r, 0.0, z}}).status == Status::Ok) {
        g.area_m2 += h * h;
        g.volume_m3 += dtheta1 * std::fabs(r) * h * h;
      }
  return g;
}

TEST(AnalysisWorkspace, VolumeAndSectionMatchTheRevolvedPlanarRegion) {
  const PlaneGrid fine = plane_grid(0.0005), coarse = plane_grid(0.001);
  const double grid_v_err = std::fabs(fine.volume_m3 - coarse.volume_m3);
  const double grid_a_err = std::fabs(fine.area_m2 - coarse.area_m2);
  // The planar two-link region has area L2 L3 dtheta2 (cos 35 deg - cos 145 deg) exactly.
  const double area = k_model.l2_m * k_model.l3_m *
                      (k_model.joint_rad[1].max - k_model.joint_rad[1].min) *
                      (std::cos(35 * k_deg) - std::cos(145 * k_deg));
  EXPECT_NEAR(fine.area_m2, area, 2e-4);

  const WorkspaceResult r = sample(1000000);
  EXPECT_LE(std::fabs(r.volume_m3.estimate - fine.volume_m3), 3 * r.volume_m3.sigma + grid_v_err)
      << r.volume_m3.estimate << " +- " << r.volume_m3.sigma << " vs grid " << fine.volume_m3;
  EXPECT_LT(r.volume_m3.sigma / r.volume_m3.estimate, 1e-3);
  EXPECT_LE(std::fabs(r.section_area_m2.estimate - area), 3 * r.section_area_m2.sigma);
  EXPECT_LE(std::fabs(r.voxels.estimate - fine.volume_m3), r.voxels.bound + grid_v_err);
  EXPECT_LE(std::fabs(r.pixels.estimate - area), r.pixels.bound + grid_a_err);
  EXPECT_EQ(r.outside_grid, 0u);
  EXPECT_EQ(r.valid_samples, r.samples);
}

TEST(AnalysisWorkspace, ResultDoesNotDependOnTheThreadCount) {
  const WorkspaceResult a = sample(300000, 1), b = sample(300000, 2), c = sample(300000, 3);
  for (const WorkspaceResult* x : {&b, &c}) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(a.envelope_m[i].min, x->envelope_m[i].min);
      EXPECT_EQ(a.envelope_m[i].max, x->envelope_m[i].max);
    }
    EXPECT_EQ(a.volume_m3.estimate, x->volume_m3.estimate);
    EXPECT_EQ(a.volume_m3.sigma, x->volume_m3.sigma);
    EXPECT_EQ(a.section_area_m2.estimate, x->section_area_m2.estimate);
    EXPECT_EQ(a.voxels.occupied, x->voxels.occupied);
    EXPECT_EQ(a.voxels.boundary, x->voxels.boundary);
    EXPECT_EQ(a.pixels.occupied, x->pixels.occupied);
    ASSERT_EQ(a.plot_points.size(), x->plot_points.size());
    for (std::size_t k = 0; k < a.plot_points.size(); k += 997)
      EXPECT_EQ(a.plot_points[k].x_m, x->plot_points[k].x_m);
  }
  EXPECT_EQ(c.threads, 3u);
}

TEST(AnalysisWorkspace, KeepsABoundedSubsampleAndDependsOnTheSeed) {
  const WorkspaceResult a = sample(300000, 0, 1), b = sample(300000, 0, 2);
  EXPECT_EQ(a.plot_points.size(), 20000u);
  EXPECT_EQ(a.plot_coordinates.size(), 3 * a.plot_points.size());
  EXPECT_NE(a.volume_m3.estimate, b.volume_m3.estimate);
  EXPECT_LT(std::fabs(a.volume_m3.estimate - b.volume_m3.estimate),
            5 * std::hypot(a.volume_m3.sigma, b.volume_m3.sigma));
  const WorkspaceResult few = sample(5000);
  EXPECT_EQ(few.plot_points.size(), 5000u);
}

}  // namespace
}  // namespace tendril::host::analysis
