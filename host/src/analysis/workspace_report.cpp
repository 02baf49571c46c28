// report.md of `tendril analyze workspace`.
#include <cmath>
#include <numbers>
#include <string>

#include "markdown.hpp"
#include "tendril/host/analysis/lingxtend_arm.hpp"
#include "tendril/host/analysis/paper.hpp"
#include "tendril/host/analysis/report.hpp"
#include "tendril/host/analysis/tables.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

constexpr double k_mm = 1e3;

std::string mm_range(const Interval& r) {
  std::string s = "[";  // (appended, not "[" + ...: GCC 12 warns falsely on that form)
  s += text::fixed(r.min * k_mm, 1);
  s += ", " + text::fixed(r.max * k_mm, 1) + "] mm";
  return s;
}

std::string pm(const MonteCarloEstimate& e) {
  return text::plus_minus(e.estimate, e.sigma);
}

std::string hit_or_miss_text(const HitOrMissEstimate& e, const char* unit) {
  return text::plus_minus(e.estimate, e.sigma) + " " + unit + " (" + text::count(e.hits) + " of " +
         text::count(e.points) + " points reached)";
}

// "voxel occupancy; ± worst-case bound", with the caveat when there is one.
std::string occupancy_how(const char* what, const OccupancyEstimate& e, double reference,
                          double sigma) {
  const std::string c = occupancy_caveat(e, reference, sigma);
  return std::string(what) + " occupancy; ± worst-case bound" + (c.empty() ? "" : "; " + c);
}

std::string occupancy_text(const OccupancyEstimate& e, const char* unit, const char* cell) {
  return text::plus_minus(e.estimate, e.bound) + " " + unit + " (" + text::count(e.occupied) + " " +
         cell + "s of " + text::fixed(e.cell_m * k_mm, 2) + " mm, " + text::count(e.boundary) +
         " on the boundary)";
}

std::string range_text(const JointInfo& j) {
  const ColumnUnits u = column_units(j.revolute);
  return j.name + " " + text::fixed(j.range.min * u.position_scale, 1) + " … " +
         text::fixed(j.range.max * u.position_scale, 1) + " " + u.position;
}

std::string paper_table(const Arm& arm, const WorkspaceResult& r) {
  std::string ranges;
  for (const JointInfo& j : arm.joints())
    if (j.actuated) ranges += (ranges.empty() ? "" : ", ") + range_text(j);
  const std::string env = "x " + mm_range(r.envelope_m[0]) + ", y " + mm_range(r.envelope_m[1]) +
                          ", z " + mm_range(r.envelope_m[2]);
  std::vector<std::vector<std::string>> rows = {
      {"sampling (section 4.4)",
       text::count(paper::k_workspace_samples) +
           " configurations, each joint uniform over its operating range",
       text::count(r.samples) + " configurations, uniform over the same ranges (seed " +
           std::to_string(r.seed) + ")",
       "same method"},
      {"joint ranges (section 4.4)", "J1 −45 … 45°, J2 35 … 145°, J3 −35 … −145° (approx.)",
       ranges + " (from the model)", "same"},
      {"Fig. 10: views", "A side (XZ), B top (XY), C front (YZ), the arm in its canonical pose",
       "workspace.png / .svg: the same three views and pose; points coloured by |det J|",
       "same construction; the shapes are compared by eye"},
      {"Fig. 10: extent", "shown as a point cloud only, no numbers in the text",
       "a crescent from z = " + text::fixed(r.envelope_m[2].min * k_mm, 0) + " to " +
           text::fixed(r.envelope_m[2].max * k_mm, 0) +
           " mm in the side view, a ±45° fan from above; the crescent's tip reaches behind the "
           "base axis, to x = " +
           text::fixed(r.envelope_m[0].min * k_mm, 0) + " mm",
       "the tip behind the base axis (θ2 near 145°, θ3 near −35°) is in the workspace, but the "
       "paper's IK cannot reach it (docs/kinematics.md, Back reach)"},
      {"envelope", "not given in numbers (only the axes of Fig. 10)", env,
       "nothing to compare; the extremes agree with the analytic ones (docs/analysis.md)"},
      {"largest horizontal radius", "not given",
       text::fixed(r.max_horizontal_radius_m * k_mm, 1) + " mm", "—"},
      {"volume", "not given",
       (r.has_volume_density ? pm(r.volume_m3) + " m³ (1σ)"
                             : text::sig(r.voxels.estimate, 4) + " m³"),
       "—"},
  };
  return md::table({"figure / number", "paper", "Tendril", "agreement"}, rows);
}

}  // namespace

std::string workspace_report(const Arm& arm, const WorkspaceResult& r, const ReportContext& ctx) {
  const WorkspaceModel& ws = arm.workspace();
  std::string s = "# Workspace of " + arm.name() + "\n\n";
  s += "Made by `" + ctx.command + "` (model: " + ctx.model +
       "). The method and the estimators "
       "are explained in docs/analysis.md.\n\n";
  s += "## Method\n\n";
  std::string coords;
  const std::vector<std::string> names = ws.sample_names();
  const std::vector<Interval> box = ws.sample_box();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double scale = 180.0 / std::numbers::pi;
    const bool revolute = !ws.sample_is_length(i);
    const ColumnUnits u = column_units(revolute);
    coords += (i ? ", " : "") + names[i] + " in [" +
              text::fixed(box[i].min * (revolute ? scale : u.position_scale), 2) + ", " +
              text::fixed(box[i].max * (revolute ? scale : u.position_scale), 2) + "] " +
              u.position;
  }
  s += "- " + text::count(r.samples) + " configurations drawn uniformly: " + coords + "; seed " +
       std::to_string(r.seed) + " on " + std::to_string(r.threads) +
       (r.threads == 1 ? " thread" : " threads") +
       " (the result does not depend on the thread count).\n";
  s += "- Endpoints by the core's forward kinematics; " + text::count(r.valid_samples) +
       " valid. Statistics accumulated on the fly; " + text::count(r.plot_points.size()) +
       " samples kept for the figures.\n";
  s += "- Sampling took " + text::fixed(r.elapsed_s, 2) +
       " s, with the 65 536-sample pilot run that places the occupancy grids.\n\n";

  s += "## Results\n\n";
  std::vector<std::vector<std::string>> rows;
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    rows.push_back({std::string("envelope ") + axis[a], mm_range(r.envelope_m[a]),
                    "smallest and largest sample"});
  if (r.reach_from == ReachFrom::RailLine) {
    rows.push_back({"reach from the rail line", text::fixed(r.max_abs_y_m * k_mm, 1) + " mm",
                    "largest |y| of a sample: the horizontal distance across the rail from its "
                    "line (the x axis)"});
    rows.push_back({"radius about the base frame's z axis",
                    text::fixed(r.max_horizontal_radius_m * k_mm, 1) + " mm",
                    "largest sqrt(x² + y²) of a sample, about the vertical through the rail's "
                    "start: not a reach of this arm"});
  } else {
    rows.push_back({"largest horizontal radius",
                    text::fixed(r.max_horizontal_radius_m * k_mm, 1) + " mm",
                    "largest sqrt(x² + y²) of a sample"});
  }
  // The estimates of stated standard error the occupancy is checked against.
  double v_ref = 0, v_sigma = -1, a_ref = 0, a_sigma = -1;
  if (r.has_volume_density) {
    rows.push_back({"volume", pm(r.volume_m3) + " m³",
                    "change of variables: |box| × mean |det J|; ± one standard error"});
    v_ref = r.volume_m3.estimate;
    v_sigma = r.volume_m3.sigma;
  } else if (r.has_membership) {
    rows.push_back({"volume", hit_or_miss_text(r.volume_hit_or_miss, "m³"),
                    "hit or miss: points uniform in a " +
                        text::sig(r.volume_hit_or_miss.box_measure, 4) +
                        " m³ box that holds the workspace, each tested by the inverse "
                        "kinematics; ± one standard error"});
    v_ref = r.volume_hit_or_miss.estimate;
    v_sigma = r.volume_hit_or_miss.sigma;
  }
  rows.push_back({"volume", occupancy_text(r.voxels, "m³", "voxel"),
                  occupancy_how("voxel", r.voxels, v_ref, v_sigma)});
  rows.push_back({"volume, voxels twice as large", occupancy_text(r.voxels_coarse, "m³", "voxel"),
                  "the same occupancy, coarser: a check of the resolution"});
  if (r.has_section) {
    if (r.has_section_density) {
      rows.push_back({"vertical section area", pm(r.section_area_m2) + " m²",
                      "change of variables in the section plane; ± one standard error"});
      a_ref = r.section_area_m2.estimate;
      a_sigma = r.section_area_m2.sigma;
    } else if (r.has_membership) {
      rows.push_back({"vertical section area", hit_or_miss_text(r.section_hit_or_miss, "m²"),
                      "hit or miss: points uniform in a " +
                          text::sig(r.section_hit_or_miss.box_measure, 4) +
                          " m² rectangle of the section plane, each tested by the inverse "
                          "kinematics; ± one standard error"});
      a_ref = r.section_hit_or_miss.estimate;
      a_sigma = r.section_hit_or_miss.sigma;
    }
    rows.push_back({"vertical section area", occupancy_text(r.pixels, "m²", "pixel"),
                    occupancy_how("pixel", r.pixels, a_ref, a_sigma)});
    rows.push_back({"section extent",
                    ws.section_u_name() + " " + mm_range(r.section_u_m) + ", " +
                        ws.section_v_name() + " " + mm_range(r.section_v_m),
                    ws.section_description()});
  }
  if (r.has_membership)
    rows.push_back({"membership test on the samples",
                    text::count(r.membership_checked - r.membership_misses) + " of " +
                        text::count(r.membership_checked) + " reached",
                    "the endpoints of the samples kept for the figures, tested by the inverse "
                    "kinematics: all must be reached"});
  if (r.outside_grid > 0)
    rows.push_back({"samples beyond the grids", text::count(r.outside_grid),
                    "the occupancy figures are lower bounds"});
  s += md::table({"measure", "value", "how"}, rows) + "\n";
  s += "The Monte Carlo extremes approach the true ones from inside as the sample count grows.\n\n";

  if (arm.name() == "worm3dof") {
    s += "## Paper vs. Tendril\n\n" + paper_table(arm, r) + "\n";
  } else if (const lingxtend::Model<double>* m = lingxtend_model_of(arm)) {
    s += "## Paper vs. Tendril\n\n";
    s += "The position map is redundant (the sliders and the yaw joints both move the tip along "
         "the rail), so there is no change of variables: the volume and the section's area are "
         "hit or miss, each point tested by the core's inverse kinematics, as the paper's own "
         "Monte Carlo does (random points kept when its IK reaches them). The voxels and pixels "
         "of the samples are a check only: once fine enough to quote they come out low, as the "
         "samples thin out towards the workspace's ends (docs/analysis.md).\n\n";
    s += lingxtend_paper_table(*m, r) + "\n";
  }
  s += "## Files\n\n";
  if (!ctx.figures) s += "Figures were not drawn (--no-figures).\n\n";
  s += md::file_list(ctx.files);
  return s;
}

}  // namespace tendril::host::analysis
