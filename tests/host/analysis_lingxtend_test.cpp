// The LingXtend arm's Monte Carlo workspace against its analytic bounds: across the rail the tip
// stays within the serial reach of C's line, its height within C's height range plus or minus
// d4, along the rail within the serial reach of C's travel; the reach is measured from the rail
// line. The membership test behind hit or miss is exact both ways (every endpoint of the
// forward kinematics passes; every point it passes is reached by a configuration the core
// builds and checks) and does not change with a finer pitch scan; the vertical section lies in
// the plane y = e4, the largest section parallel to the rail; and the report carries Table II.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/lingxtend_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/host/analysis/hit_or_miss.hpp"
#include "tendril/host/analysis/lingxtend_arm.hpp"
#include "tendril/host/analysis/report.hpp"
#include "tendril/host/analysis/workspace.hpp"

namespace tendril::host::analysis {
namespace {

constexpr double k_tol_m = 1e-9;

const lingxtend::Model<double> k_model = lingxtend::default_model<double>();

const Arm& the_arm() {
  static const std::unique_ptr<Arm> arm = make_lingxtend_arm(k_model);
  return *arm;
}

WorkspaceResult sample(std::uint64_t n, std::uint64_t membership_points = 20000) {
  WorkspaceOptions o;
  o.samples = n;
  o.seed = 5;
  o.max_membership_points = membership_points;
  return sample_workspace(the_arm().workspace(), o);
}

// Whether a configuration the core builds (lingxtend::solve at one of `steps` + 1 pitches, then
// lingxtend::member) puts the tip at p within every limit: the test's own scan, finer than the
// analysis's, with the configuration checked by the forward kinematics.
bool reached_by_a_configuration(const Point& p, int steps) {
  const lingxtend::Range<double> pr = k_model.joint_rad[2];
  for (int i = 0; i <= steps; ++i) {
    const double pitch = pr.min + (pr.max - pr.min) * i / steps;
    const lingxtend::IkFamily<double> f =
        lingxtend::solve(k_model, lingxtend::Target<double>{{{p[0], p[1], p[2]}}, pitch, 0.0});
    if (f.status != Status::Ok) continue;
    const lingxtend::SliderInterval<double>& iv = f.interval[0];
    const lingxtend::Member<double> mem =
        lingxtend::member(k_model, f, (iv.s1_min_m + iv.s1_max_m) / 2, iv.elbow);
    if (mem.status != Status::Ok || lingxtend::check_limits(k_model, mem.q).violated) continue;
    const lingxtend::Endpoint<double> e = lingxtend::forward(k_model, mem.q);
    if (std::hypot(e.p_m[0] - p[0], e.p_m[1] - p[1], e.p_m[2] - p[2]) < k_tol_m) return true;
  }
  return false;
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
  // The reach is measured from the rail's line: the largest |y|, approaching 574 mm. About
  // A's vertical axis the radius mostly measures the rail.
  EXPECT_EQ(r.reach_from, ReachFrom::RailLine);
  EXPECT_EQ(r.max_reach_m(), r.max_abs_y_m);
  EXPECT_EQ(r.max_abs_y_m, std::max(-r.envelope_m[1].min, r.envelope_m[1].max));
  EXPECT_LE(r.max_abs_y_m, lingxtend::max_horizontal_radius(k_model) + k_tol_m);
  EXPECT_GT(r.max_abs_y_m, lingxtend::max_horizontal_radius(k_model) - 0.005);
  EXPECT_GT(r.max_horizontal_radius_m, 1.3);
  // No volume density: the map is redundant. Some samples break the rail's end.
  EXPECT_FALSE(r.has_volume_density);
  EXPECT_LT(r.valid_samples, r.samples);
  EXPECT_GT(r.valid_samples, r.samples / 2);
  // The voxel volume stays below the largest box the link lengths can fill.
  const double box =
      (k_model.rail_length_m + 2 * reach) * 2 * reach * (k_model.link_m + 2 * k_model.d4_m);
  EXPECT_LT(r.voxels.estimate, box);
  EXPECT_GT(r.voxels.estimate, 0.2);
}

TEST(AnalysisLingxtend, MembershipPassesEveryReachedTip) {
  std::mt19937_64 rng(test::sweep_seed());
  const WorkspaceModel& ws = the_arm().workspace();
  const long n = test::sweep_count(3000);
  for (long i = 0; i < n; ++i) {
    const lingxtend::Inputs<double> q = lingxtend::random_inputs(k_model, rng);
    ASSERT_FALSE(lingxtend::check_limits(k_model, q).violated);
    const lingxtend::Endpoint<double> e = lingxtend::forward(k_model, q);
    const Point p{{e.p_m[0], e.p_m[1], e.p_m[2]}};
    ASSERT_TRUE(ws.contains(p)) << "configuration " << i << ": tip " << p[0] << " " << p[1] << " "
                                << p[2];
    // Beyond the serial reach across the rail, nothing is reached.
    EXPECT_FALSE(ws.contains(Point{{p[0], k_model.apex_lateral_m + 0.424, p[2]}}));
  }
}

TEST(AnalysisLingxtend, MembershipIsReachedByAConfigurationAndStableUnderAFinerScan) {
  std::mt19937_64 rng(test::sweep_seed() + 1);
  const WorkspaceModel& ws = the_arm().workspace();
  const std::vector<Interval> box = ws.bounding_box();
  ASSERT_EQ(box.size(), 3u);
  const long n = test::sweep_count(2000);
  long in = 0;
  for (long i = 0; i < n; ++i) {
    Point p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(box[a].min, box[a].max)(rng);
    const bool c = ws.contains(p);
    // The same answer with a scan sixteen times finer.
    ASSERT_EQ(c, lingxtend_reachable(k_model, p, 16 * k_lingxtend_pitch_steps))
        << "point " << p[0] << " " << p[1] << " " << p[2];
    if (!c) continue;
    ++in;
    ASSERT_TRUE(reached_by_a_configuration(p, 1024))
        << "point " << p[0] << " " << p[1] << " " << p[2];
  }
  // About two thirds of the box are the workspace.
  EXPECT_GT(in, 0.6 * n);
  EXPECT_LT(in, 0.75 * n);
}

TEST(AnalysisLingxtend, SectionPointsLieInTheLinkagePlane) {
  const WorkspaceModel& ws = the_arm().workspace();
  ASSERT_TRUE(ws.has_section());
  const std::vector<Interval> box = ws.sample_box();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  const std::size_t n = 4000;
  std::vector<double> q(n * box.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < box.size(); ++a)
      q[i * box.size() + a] = std::uniform_real_distribution<double>(box[a].min, box[a].max)(rng);
  std::vector<WorkspaceSample> out(n);
  ws.evaluate(q.data(), n, out.data());
  std::size_t valid = 0, behind = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const WorkspaceSample& s = out[i];
    if (!s.valid) continue;
    ++valid;
    // The section point is reached in the plane y = e4, at the sample's height.
    EXPECT_TRUE(ws.contains(ws.section_point(s.section_u_m, s.section_v_m))) << i;
    EXPECT_EQ(s.section_v_m, s.z_m);
    const lingxtend::Linkage<double> l =
        lingxtend::linkage(k_model, q[i * box.size()], q[i * box.size()] + q[i * box.size() + 1]);
    // At the sample's horizontal distance from C, on the same side of it along the rail
    // whenever the yaw ranges allow.
    const double d = std::hypot(s.x_m - l.apex_m[0], s.y_m - l.apex_m[1]);
    EXPECT_NEAR(std::fabs(s.section_u_m - l.apex_m[0]), d, 1e-12);
    if (s.section_u_m < l.apex_m[0]) ++behind;
  }
  EXPECT_GT(valid, n / 2);
  EXPECT_GT(behind, valid / 5);  // the back half of the section is sampled too
}

TEST(AnalysisLingxtend, VolumeAndSectionByHitOrMissAtThePapersCount) {
  const WorkspaceResult r = sample(1000);
  ASSERT_TRUE(r.has_membership);
  EXPECT_EQ(r.membership_misses, 0u);
  EXPECT_EQ(r.membership_checked, r.valid_samples);  // at 1000, every valid sample is kept
  // A reference of 200 times the points, from another stream.
  const WorkspaceModel& ws = the_arm().workspace();
  const HitOrMissEstimate v =
      hit_or_miss(ws.bounding_box(), 200000, 99, 7, 0, [&](const double* p) {
        return ws.contains(Point{{p[0], p[1], p[2]}});
      });
  EXPECT_LT(v.sigma / v.estimate, 0.003);
  EXPECT_EQ(r.volume_hit_or_miss.points, 1000u);
  EXPECT_LT(r.volume_hit_or_miss.sigma / r.volume_hit_or_miss.estimate, 0.03);  // useful
  EXPECT_LE(std::fabs(r.volume_hit_or_miss.estimate - v.estimate),
            3 * std::hypot(r.volume_hit_or_miss.sigma, v.sigma));
  // The volume lies well inside the box the link lengths allow (docs/analysis.md: 0.478 m^3).
  EXPECT_NEAR(v.estimate, 0.478, 0.005);
  // The voxels of many samples come out low, beyond their bound: the samples thin out towards
  // the workspace's ends (docs/analysis.md).
  const WorkspaceResult big = sample(400000);
  EXPECT_LT(big.voxels.estimate + big.voxels.bound, v.estimate);
  // The section's area agrees with a reference of 100 times the points.
  const HitOrMissEstimate a = hit_or_miss(ws.section_box(), 100000, 99, 9, 0, [&](const double* p) {
    return ws.contains(ws.section_point(p[0], p[1]));
  });
  EXPECT_EQ(r.section_hit_or_miss.points, 1000u);
  EXPECT_LT(r.section_hit_or_miss.sigma / r.section_hit_or_miss.estimate, 0.03);
  EXPECT_LE(std::fabs(r.section_hit_or_miss.estimate - a.estimate),
            3 * std::hypot(r.section_hit_or_miss.sigma, a.sigma));
}

TEST(AnalysisLingxtend, TheLinkagePlaneIsWithinAThousandthOfTheLargestSectionAlongTheRail) {
  const WorkspaceModel& ws = the_arm().workspace();
  const std::vector<Interval> rect = ws.section_box();
  ASSERT_EQ(rect.size(), 2u);
  ASSERT_EQ(ws.section_point(0.5, 0.3)[1], k_model.apex_lateral_m);  // the plane y = e4
  // The same points of the rectangle tested in the planes y = e4 + t: the areas' differences
  // from the points in one plane and not in the other (paired, so far more precise than the
  // areas themselves).
  const double offsets[] = {0.01, 0.02, -0.02, 0.06, 0.15};
  constexpr int k_points = 40000;
  const double rect_m2 = (rect[0].max - rect[0].min) * (rect[1].max - rect[1].min);
  std::mt19937_64 rng(test::sweep_seed() + 3);
  int in0 = 0, gained[5] = {}, lost[5] = {};
  for (int i = 0; i < k_points; ++i) {
    const double x = std::uniform_real_distribution<double>(rect[0].min, rect[0].max)(rng);
    const double z = std::uniform_real_distribution<double>(rect[1].min, rect[1].max)(rng);
    const bool c0 = ws.contains(Point{{x, k_model.apex_lateral_m, z}});
    in0 += c0;
    for (int k = 0; k < 5; ++k) {
      const bool ct = ws.contains(Point{{x, k_model.apex_lateral_m + offsets[k], z}});
      gained[k] += ct && !c0;
      lost[k] += c0 && !ct;
    }
  }
  const double a0 = rect_m2 * in0 / k_points;
  EXPECT_NEAR(a0, 0.673, 0.008);  // docs/analysis.md
  auto change = [&](int k) { return rect_m2 * (gained[k] - lost[k]) / k_points; };
  auto sd = [&](int k) { return rect_m2 * std::sqrt(gained[k] + lost[k] + 1.0) / k_points; };
  // Right behind C the yaw limits (+-170 deg) leave a notch in the plane itself, so a plane
  // 10 mm aside is a little larger; 20 mm aside, on either side, within a thousandth.
  EXPECT_GT(change(0), 3 * sd(0));
  EXPECT_LT(std::fabs(change(1)), 0.001 * a0);
  EXPECT_LT(std::fabs(change(2)), 0.001 * a0);
  // Farther aside the sections shrink: 60 mm by over 0.2 %, 150 mm by over 3 %.
  EXPECT_LT(change(3), -0.002 * a0);
  EXPECT_LT(change(3), -3 * sd(3));
  EXPECT_LT(change(4), -0.03 * a0);
}

TEST(AnalysisLingxtend, ReportComparesWithTableTwo) {
  const std::unique_ptr<Arm> arm = make_lingxtend_arm(k_model);
  ASSERT_NE(lingxtend_model_of(*arm), nullptr);
  const WorkspaceResult r = sample(5000);
  const std::string s = workspace_report(*arm, r, ReportContext{"test", "built-in", {}, false});
  for (const char* row :
       {"workspace volume (Table II)", "vs. UR3", "vs. IRB 360-1/800",
        "maximum horizontal working radius (Table II)", "the reach from the rail line",
        "maximum vertical working cross-section (Tables II, III)", "in the plane y = e4 = 151 mm",
        "hit or miss", "envelope z (Fig. 9)", "[-611.7, 117.1] mm", "not reproducible",
        "| reach from the rail line |", "| radius about the base frame's z axis |",
        "| membership test on the samples |"})
    EXPECT_NE(s.find(row), std::string::npos) << row;
}

}  // namespace
}  // namespace tendril::host::analysis
