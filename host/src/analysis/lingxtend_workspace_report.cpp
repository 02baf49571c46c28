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

// "(4.782 ± 0.010) × 10⁸ mm³": v and u in the power of ten of v, u to two significant digits.
std::string scientific_pm(double v, double u, const char* unit) {
  static const char* const k_superscript[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  const int e = v > 0 ? static_cast<int>(std::floor(std::log10(v))) : 0;
  const double scale = std::pow(10.0, e);
  std::string power;
  for (const char c : std::to_string(std::abs(e))) power += k_superscript[c - '0'];
  std::string s = "(";  // (appended, not "(" + ...: GCC 12 warns falsely on that form)
  s += text::plus_minus(v / scale, u / scale);
  s += ") × 10";
  s += (e < 0 ? "⁻" : "") + power + " " + unit;
  return s;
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
  // Hit or miss when the run has it (the arm's own workspace model always does), the voxels
  // otherwise.
  const bool hm = r.has_membership;
  const double v_mm3 = (hm ? r.volume_hit_or_miss.estimate : r.voxels.estimate) * k_mm3_per_m3;
  const double v_err_mm3 = (hm ? r.volume_hit_or_miss.sigma : r.voxels.bound) * k_mm3_per_m3;
  const std::string volume = scientific_pm(v_mm3, v_err_mm3, "mm³") + " " +
                             (hm ? "(hit or miss: " + text::count(r.volume_hit_or_miss.points) +
                                       " random points kept when the IK reaches them; 1σ)"
                                 : "(voxel occupancy; bound)");
  std::string section = "not computed";
  std::string section_note = "docs/analysis.md";
  if (r.has_section && hm) {
    const HitOrMissEstimate& a = r.section_hit_or_miss;
    const double a_mm2 = a.estimate * k_mm * k_mm;
    const double z_span_mm = (r.section_v_m.max - r.section_v_m.min) * k_mm;
    const double x_span_mm = (r.section_u_m.max - r.section_u_m.min) * k_mm;
    section = scientific_pm(a_mm2, a.sigma * k_mm * k_mm, "mm²") +
              " in the plane y = e4 = " + text::fixed(m.apex_lateral_m * k_mm, 0) +
              " mm through C's line, parallel to the rail (hit or miss: " + text::count(a.points) +
              " points; 1σ); the samples span " + text::fixed(x_span_mm, 0) + " × " +
              text::fixed(z_span_mm, 0) + " mm of it";
    const double percent = 100 * (a_mm2 / p::k_vertical_section_mm2 - 1);
    section_note = "close: " + std::string(percent >= 0 ? "+" : "") + text::fixed(percent, 0) +
                   " %. Table III's 1212 × 500 mm is the rail's length times the tip's height "
                   "range, a rectangle; the section reaches past the rail's ends at mid-height "
                   "and is shorter at the top and the bottom. The plane y = e4 is the "
                   "workspace's plane of symmetry, and its section is within 0.1 % of the "
                   "largest parallel to the rail (docs/analysis.md)";
  }
  const double y_max_mm = r.max_abs_y_m * k_mm;

  std::vector<std::vector<std::string>> rows = {
      {"sampling (section III.B)",
       text::count(p::k_workspace_samples) + " random points, through the mechanism's IK",
       text::count(r.samples) + " configurations uniform over s1, the span s2 − s1 and θ1 … θ4 " +
           "(forward kinematics: envelope, figures, voxels), " + text::count(r.valid_samples) +
           " within the limits" +
           (hm ? "; and " + text::count(r.volume_hit_or_miss.points) +
                     " random points in a box holding the workspace, kept when the core's IK "
                     "reaches them (volume; as many again for the section)"
               : std::string()),
       hm ? "the paper's method for the volume and the section, with its count by default; "
            "forward kinematics besides"
          : "same idea; FK of uniform inputs instead of IK of random points"},
      {"workspace volume (Table II)", text::sig(p::k_volume_mm3, 2) + " mm³", volume,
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
       text::fixed(y_max_mm, 1) +
           " mm: the reach from the rail line, largest |y| of a sample; analytic e4 + d2 + d3 + "
           "d4 = " +
           text::fixed(lingxtend::max_horizontal_radius(m) * k_mm, 1) + " mm",
       "same measure: the horizontal distance from the rail's line (A's x axis). (The largest "
       "radius about A's vertical axis, " +
           text::fixed(r.max_horizontal_radius_m * k_mm, 0) +
           " mm, mostly measures the rail's length and is no reach)"},
      {"maximum vertical working cross-section (Tables II, III)",
       text::sig(p::k_vertical_section_mm2, 1) + " mm² (Table III: 1212 × 500 mm²)", section,
       section_note},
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
