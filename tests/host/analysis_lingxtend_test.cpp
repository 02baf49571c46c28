// The LingXtend arm's Monte Carlo workspace against its analytic bounds: across the rail the tip
// stays within the serial reach of C's line, its height within C's height range plus or minus
// d4, along the rail within the serial reach of C's travel; and the report carries Table II.
#include <gtest/gtest.h>

#include "tendril/arms/lingxtend.hpp"
#include "tendril/host/analysis/lingxtend_arm.hpp"
#include "tendril/host/analysis/report.hpp"
#include "tendril/host/analysis/workspace.hpp"

namespace tendril::host::analysis {
namespace {

constexpr double k_tol_m = 1e-9;

const lingxtend::Model<double> k_model = lingxtend::default_model<double>();

WorkspaceResult sample(std::uint64_t n) {
  static const std::unique_ptr<Arm> arm = make_lingxtend_arm(k_model);
  WorkspaceOptions o;
  o.samples = n;
  o.seed = 5;
  return sample_workspace(arm->workspace(), o);
}

TEST(AnalysisLingxtend, EnvelopeLiesWithinTheAnalyticBounds) {
  const WorkspaceResult r = sample(200000);
  const double reach = k_model.d2_m + k_model.d3_m + k_model.d4_m;
  // Across the rail: C's line is y = e4; the largest radius from A's x axis is 574 mm.
  EXPECT_NEAR(lingxtend::max_horizontal_radius(k_model), 0.574, 1e-12);
  EXPECT_GE(r.envelope_m[1].min, k_model.apex_lateral_m - reach - k_tol_m);
  EXPECT_LE(r.envelope_m[1].max, k_model.apex_lateral_m + reach + k_tol_m);
  EXPECT_GT(r.envelope_m[1].max, lingxtend::max_horizontal_radius(k_model) - 0.005);
  // Height: C's range plus or minus d4 (the pitch), approached from inside.
  const lingxtend::Range<double> apex = lingxtend::apex_height_range(k_model);
  EXPECT_GE(r.envelope_m[2].min, apex.min - k_model.d4_m - k_tol_m);
  EXPECT_LE(r.envelope_m[2].max, apex.max + k_model.d4_m + k_tol_m);
  EXPECT_LT(r.envelope_m[2].min, apex.min - k_model.d4_m + 0.005);
  EXPECT_GT(r.envelope_m[2].max, apex.max + k_model.d4_m - 0.005);
  // Along the rail: C's x from slider 1 at the start to slider 2 at the end, plus the reach.
  const double c_x_min =
      k_model.slider_length_m / 2 + (lingxtend::min_span(k_model) - k_model.gear_distance_m) / 2;
  const double c_x_max = k_model.rail_length_m - k_model.slider_length_m / 2 -
                         (lingxtend::min_span(k_model) + k_model.gear_distance_m) / 2;
  EXPECT_GE(r.envelope_m[0].min, c_x_min - reach - k_tol_m);
  EXPECT_LE(r.envelope_m[0].max, c_x_max + reach + k_tol_m);
  // No volume density: the map is redundant. Some samples break the rail's end.
  EXPECT_FALSE(r.has_volume_density);
  EXPECT_LT(r.valid_samples, r.samples);
  EXPECT_GT(r.valid_samples, r.samples / 2);
  // The voxel volume stays below the largest box the link lengths can fill.
  const double box = (k_model.rail_length_m + 2 * reach) * 2 * reach *
                     (k_model.link_m + 2 * k_model.d4_m);
  EXPECT_LT(r.voxels.estimate, box);
  EXPECT_GT(r.voxels.estimate, 0.2);
}

TEST(AnalysisLingxtend, ReportComparesWithTableTwo) {
  const std::unique_ptr<Arm> arm = make_lingxtend_arm(k_model);
  ASSERT_NE(lingxtend_model_of(*arm), nullptr);
  const WorkspaceResult r = sample(5000);
  const std::string s = workspace_report(*arm, r, ReportContext{"test", "built-in", {}, false});
  for (const char* row : {"workspace volume (Table II)", "vs. UR3", "vs. IRB 360-1/800",
                          "maximum horizontal working radius (Table II)", "envelope z (Fig. 9)",
                          "[-611.7, 117.1] mm", "not reproducible"})
    EXPECT_NE(s.find(row), std::string::npos) << row;
}

}  // namespace
}  // namespace tendril::host::analysis
