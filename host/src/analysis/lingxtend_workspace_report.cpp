// The LingXtend section of the workspace report: the paper's Table II and Fig. 9 envelope
// against the computed workspace, with where and why they cannot agree.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "markdown.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/host/analysis/lingxtend_paper.hpp"
#include "tendril/host/analysis/report.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

constexpr double k_mm = 1e3;
constexpr double k_mm3_per_m3 = 1e9;

std::string mm_pair(double lo_mm, double hi_mm, int decimals) {
  std::string s = "[";
  s += text::fixed(lo_mm, decimals);
  s += ", " + text::fixed(hi_mm, decimals) + "] mm";
  return s;
}

std::string computed_range(const Interval& r) {
  return mm_pair(r.min * k_mm, r.max * k_mm, 1) + " (span " +
         text::fixed((r.max - r.min) * k_mm, 1) + " mm)";
}

std::string paper_range(const double (&r)[2]) {
  return mm_pair(r[0], r[1], 1) + " (span " + text::fixed(r[1] - r[0], 1) + " mm)";
}

}  // namespace

std::string lingxtend_paper_table(const lingxtend::Model<double>& m, const WorkspaceResult& r) {
  namespace p = lingxtend_paper;
  const double reach_mm = (m.d2_m + m.d3_m + m.d4_m) * k_mm;  // the serial part about C
  const double rail_mm = m.rail_length_m * k_mm;
  const double z_span_max_mm = (m.link_m + 2 * m.d4_m) * k_mm;
  const double box_mm3 = (rail_mm + 2 * reach_mm) * (2 * reach_mm) * z_span_max_mm;
  const lingxtend::Range<double> apex = lingxtend::apex_height_range(m);
  const double v_mm3 = r.voxels.estimate * k_mm3_per_m3;
  const double v_bound_mm3 = r.voxels.bound * k_mm3_per_m3;
  const double y_max_mm =
      std::max(std::fabs(r.envelope_m[1].min), std::fabs(r.envelope_m[1].max)) * k_mm;
  const std::string volume = text::sig(v_mm3, 3) + " ± " + text::sig(v_bound_mm3, 2) + " mm³";

  std::vector<std::vector<std::string>> rows = {
      {"sampling (section III.B)",
       text::count(p::k_workspace_samples) + " random points, through the mechanism's IK",
       text::count(r.samples) + " configurations uniform over s1, the span s2 − s1 and θ1 … θ4 " +
           "(forward kinematics), " + text::count(r.valid_samples) + " within the limits",
       "same idea; FK of uniform inputs instead of IK of random points"},
      {"workspace volume (Table II)", text::sig(p::k_volume_mm3, 2) + " mm³",
       volume + " (voxel occupancy; the map is redundant, so no change of variables)",
       "not reproducible: the paper's figure exceeds the largest box the link lengths can fill, "
       "(L + 2 r) × 2 r × (d1 + 2 d4) = " +
           text::sig(box_mm3, 3) + " mm³ with r = d2 + d3 + d4 = " + text::fixed(reach_mm, 0) +
           " mm"},
      {"vs. UR3 (Table II: " + text::sig(p::k_ur3_volume_mm3, 1) + " mm³)",
       text::fixed(p::k_volume_mm3 / p::k_ur3_volume_mm3, 1) + " times",
       text::fixed(v_mm3 / p::k_ur3_volume_mm3, 2) + " times", "follows from the volume"},
      {"vs. IRB 360-1/800 (Table II: " + text::sig(p::k_irb360_volume_mm3, 1) + " mm³)",
       text::fixed(p::k_volume_mm3 / p::k_irb360_volume_mm3, 1) + " times",
       text::fixed(v_mm3 / p::k_irb360_volume_mm3, 2) + " times", "follows from the volume"},
      {"maximum horizontal working radius (Table II)",
       text::fixed(p::k_max_horizontal_radius_mm, 0) + " mm",
       text::fixed(y_max_mm, 1) + " mm largest |y| of a sample; e4 + d2 + d3 + d4 = " +
           text::fixed(lingxtend::max_horizontal_radius(m) * k_mm, 1) + " mm",
       "same, measured from the rail's reference line (A's x axis)"},
      {"maximum vertical working cross-section (Table II)",
       text::sig(p::k_vertical_section_mm2, 1) + " mm²", "not computed by this analysis",
       "docs/kinematics.md: 6.7 × 10⁵ mm² through the linkage's plane y = e4"},
      {"envelope z (Fig. 9)", paper_range(p::k_envelope_z_mm), computed_range(r.envelope_m[2]),
       "not reproducible: the paper's span exceeds d1 + 2 d4 = " + text::fixed(z_span_max_mm, 0) +
           " mm, the most any split and pitch can give; ours is C's height range [" +
           text::fixed(apex.min * k_mm, 1) + ", " + text::fixed(apex.max * k_mm, 1) +
           "] mm ± d4. The paper's z ≤ 117 mm also puts its origin near the top of the arm, "
           "ours is A at the rail's start, z up: a shift, which cannot change a span"},
      {"envelope x (Fig. 9)", paper_range(p::k_envelope_x_mm), computed_range(r.envelope_m[0]),
       "not reproducible: x runs along the rail (eqs. 1–3), so it should have the longest span, "
       "up to L + 2 r = " +
           text::fixed(rail_mm + 2 * reach_mm, 0) +
           " mm; the paper's origin is not A (its x starts at −812 mm)"},
      {"envelope y (Fig. 9)", paper_range(p::k_envelope_y_mm), computed_range(r.envelope_m[1]),
       "not reproducible: across the rail the tip stays within e4 ± r; the paper's span is "
       "longer than L + 2 r, more than any axis can span, so its axes are not those of eqs. 1–3"},
  };
  return md::table({"figure / number", "paper", "Tendril", "agreement"}, rows);
}

}  // namespace tendril::host::analysis
