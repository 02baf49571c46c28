// `tendril analyze workspace|circle|square --out DIR`: the analysis tools of host/analysis
// (docs/analysis.md). Each writes its CSV tables, its figures (PNG and SVG, by gnuplot) and
// DIR/report.md, and prints a summary; this file only reads the options, runs the analysis
// and formats the summary.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "error.hpp"
#include "numbers.hpp"
#include "tendril/host/analysis/figures.hpp"
#include "tendril/host/analysis/gnuplot.hpp"
#include "tendril/host/analysis/lingxtend_arm.hpp"
#include "tendril/host/analysis/lingxtend_paper.hpp"
#include "tendril/host/analysis/output_files.hpp"
#include "tendril/host/analysis/paper.hpp"
#include "tendril/host/analysis/progress.hpp"
#include "tendril/host/analysis/report.hpp"
#include "tendril/host/analysis/tables.hpp"
#include "tendril/host/analysis/tracking.hpp"
#include "tendril/host/analysis/workspace.hpp"
#include "tendril/host/analysis/worm3dof_arm.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

namespace an = host::analysis;

// gnuplot missing or failing: the program's own code, beside 900 model_error (docs/analysis.md).
constexpr int k_code_tool_error = 910;

constexpr double k_min_workspace_samples = 1000;
constexpr double k_max_workspace_samples = 1e10;
constexpr double k_min_study_samples = 8;
constexpr double k_max_study_samples = 1e6;
constexpr unsigned k_max_threads = 1024;
constexpr double k_default_square_side_mm = 200;

struct AnalyzeState {
  CommonOptions common;
  std::string kind;
  std::string samples, seed, threads, plane, side, out;
  bool no_figures = false;
};

CliError tool_error(const std::string& message) {
  return CliError(k_code_tool_error, "tool_error", message, k_exit_model);
}

// A whole number from `lo` to `hi`, written as digits or in e-notation ("1e8").
double whole_number(const std::string& token, const std::string& what, double lo, double hi) {
  const double v = parse_number(token, what);
  if (v != std::floor(v) || v < lo || v > hi)
    throw CliError::input(what + ": '" + std::string(trim(token)) +
                          "' must be a whole number from " + num(lo) + " to " + num(hi));
  return v;
}

std::uint64_t seed_value(const std::string& token) {
  const std::string_view t = trim(token);
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw CliError::input("--seed: '" + std::string(t) +
                          "' must be a whole number from 0 to 18446744073709551615");
  return v;
}

std::vector<an::Plane> planes(const AnalyzeState& st, const char* fallback) {
  const std::string p = st.plane.empty() ? fallback : std::string(trim(st.plane));
  if (p == "all") return {an::Plane::XY, an::Plane::XZ, an::Plane::YZ};
  const std::optional<an::Plane> one = an::parse_plane(p);
  if (!one)
    throw CliError::input("unknown plane '" + p + "' for --plane (planes: xy, xz, yz, all)");
  return {*one};
}

// Options that belong to another analysis are refused rather than ignored.
void refuse(const std::string& value, const char* option, const char* applies_to,
            const std::string& kind) {
  if (!value.empty())
    throw CliError::input(std::string(option) + " applies to " + applies_to + ", not to " + kind);
}

// The arm behind the analysis interface. A new arm joins here once it implements
// host/analysis/arm.hpp.
std::unique_ptr<an::Arm> analysis_arm(const Arm& arm) {
  if (arm.name == "worm3dof") return an::make_worm3dof_arm(arm.model);
  if (arm.name == "lingxtend") return an::make_lingxtend_arm(arm.lingxtend);
  throw CliError::input("analyze knows only worm3dof and lingxtend, not '" + arm.name + "'");
}

Json interval_json(const an::Interval& r, double scale) {
  return Json::array({json_number(r.min * scale), json_number(r.max * scale)});
}

Json occupancy_json(const an::OccupancyEstimate& e, const an::OccupancyEstimate& coarse,
                    const char* cell) {
  Json j = Json::object();
  j["estimate"] = json_number(e.estimate);
  j["bound"] = json_number(e.bound);
  j[std::string(cell) + "_mm"] = json_number(e.cell_m * k_mm_per_m);
  j["occupied"] = e.occupied;
  j["boundary"] = e.boundary;
  j["coarse_estimate"] = json_number(coarse.estimate);
  j["coarse_bound"] = json_number(coarse.bound);
  return j;
}

Json estimate_json(const an::MonteCarloEstimate& e) {
  Json j = Json::object();
  j["estimate"] = json_number(e.estimate);
  j["sigma"] = json_number(e.sigma);
  return j;
}

Json hit_or_miss_json(const an::HitOrMissEstimate& e, const char* box_key) {
  Json j = Json::object();
  j["estimate"] = json_number(e.estimate);
  j["sigma"] = json_number(e.sigma);
  j["points"] = e.points;
  j["hits"] = e.hits;
  j[box_key] = json_number(e.box_measure);
  return j;
}

// "v +- u" with u to two significant digits and v to the same decimal place.
std::string pm(double v, double u) {
  const int decimals =
      u > 0 ? std::clamp(1 - static_cast<int>(std::floor(std::log10(u))), 0, 9) : 6;
  return fixed(v, decimals) + " +- " + fixed(u, decimals);
}

// Writes the files of an analysis: tables, then figures unless refused, then the report.
template <typename Tables, typename Figures, typename Report>
std::vector<std::string> write_outputs(const std::filesystem::path& dir, bool figures,
                                       Tables&& tables, Figures&& draw, Report&& report) {
  std::vector<std::string> files = tables();
  if (figures) {
    const std::vector<std::string> f = draw();
    files.insert(files.end(), f.begin(), f.end());
  }
  files.insert(files.begin(), "report.md");
  an::write_text_file(dir / "report.md", report(files));
  return files;
}

Output run_workspace(const AnalyzeState& st, const Arm& arm, const an::Arm& a,
                     const std::filesystem::path& dir, const std::string& command) {
  an::WorkspaceOptions opt;
  if (arm.kind == ArmKind::Lingxtend) opt.samples = an::lingxtend_paper::k_workspace_samples;
  if (!st.samples.empty())
    opt.samples = static_cast<std::uint64_t>(
        whole_number(st.samples, "--samples", k_min_workspace_samples, k_max_workspace_samples));
  if (!st.seed.empty()) opt.seed = seed_value(st.seed);
  if (!st.threads.empty())
    opt.threads = static_cast<unsigned>(whole_number(st.threads, "--threads", 0, k_max_threads));
  an::ProgressBar bar("workspace samples");
  if (bar.enabled()) opt.progress = [&bar](std::uint64_t d, std::uint64_t t) { bar.update(d, t); };
  const an::WorkspaceResult r = an::sample_workspace(a.workspace(), opt);
  bar.finish();

  an::ReportContext ctx{command, arm.origin, {}, !st.no_figures};
  ctx.files = write_outputs(
      dir, !st.no_figures, [&] { return an::write_workspace_tables(a, r, dir); },
      [&] { return an::write_workspace_figures(a, r, dir); },
      [&](const std::vector<std::string>& files) {
        an::ReportContext c = ctx;
        c.files = files;
        return an::workspace_report(a, r, c);
      });

  Output out;
  Json& j = out.json = json_header("tendril.analyze.workspace/1", arm);
  j["samples"] = r.samples;
  j["valid_samples"] = r.valid_samples;
  j["seed"] = r.seed;
  j["threads"] = r.threads;
  j["elapsed_s"] = json_number(r.elapsed_s);
  Json env = Json::object();
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) env[axis[i]] = interval_json(r.envelope_m[i], k_mm_per_m);
  j["envelope_mm"] = env;
  const bool rail = r.reach_from == an::ReachFrom::RailLine;
  j["max_horizontal_radius_mm"] = json_number(r.max_horizontal_radius_m * k_mm_per_m);
  j["max_horizontal_reach_mm"] = json_number(r.max_reach_m() * k_mm_per_m);
  j["horizontal_reach_from"] = rail ? "rail_line" : "base_axis";
  j["volume_m3"] = r.has_volume_density ? estimate_json(r.volume_m3) : Json(nullptr);
  j["volume_hit_or_miss_m3"] =
      r.has_membership ? hit_or_miss_json(r.volume_hit_or_miss, "box_m3") : Json(nullptr);
  j["volume_voxels_m3"] = occupancy_json(r.voxels, r.voxels_coarse, "voxel");
  j["section_plane"] = r.has_section ? Json(a.workspace().section_description()) : Json(nullptr);
  j["section_area_m2"] = r.has_section_density ? estimate_json(r.section_area_m2) : Json(nullptr);
  j["section_area_hit_or_miss_m2"] = r.has_membership && r.has_section
                                         ? hit_or_miss_json(r.section_hit_or_miss, "box_m2")
                                         : Json(nullptr);
  j["section_area_pixels_m2"] =
      r.has_section ? occupancy_json(r.pixels, r.pixels_coarse, "pixel") : Json(nullptr);
  j["membership_check"] =
      r.has_membership ? Json{{"checked", r.membership_checked}, {"misses", r.membership_misses}}
                       : Json(nullptr);
  j["outside_grid"] = r.outside_grid;
  j["out_dir"] = dir.string();
  j["files"] = ctx.files;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.field("samples", std::to_string(r.samples) + " (seed " + std::to_string(r.seed) + ", threads " +
                         std::to_string(r.threads) + ", " + fixed(r.elapsed_s, 2) + " s)");
  for (int i = 0; i < 3; ++i)
    t.numbers(std::string("envelope ") + axis[i] + " min max",
              {r.envelope_m[i].min * k_mm_per_m, r.envelope_m[i].max * k_mm_per_m}, 3, "mm");
  if (rail) {
    t.numbers("reach from the rail line", {r.max_abs_y_m * k_mm_per_m}, 3,
              "mm (largest |y|: across the rail, from its line, the x axis of frame A)");
    t.numbers("radius about frame A", {r.max_horizontal_radius_m * k_mm_per_m}, 3,
              "mm (largest sqrt(x^2 + y^2): about the vertical through A, the rail's start)");
  } else {
    t.numbers("max horizontal radius", {r.max_horizontal_radius_m * k_mm_per_m}, 3, "mm");
  }
  // The estimate of stated standard error that the voxels and pixels are checked against.
  double v_ref = 0, v_sigma = -1, a_ref = 0, a_sigma = -1;
  if (r.has_volume_density) {
    t.field("volume",
            pm(r.volume_m3.estimate, r.volume_m3.sigma) + " m^3 (change of variables, 1 sigma)");
    v_ref = r.volume_m3.estimate;
    v_sigma = r.volume_m3.sigma;
  } else if (r.has_membership) {
    const an::HitOrMissEstimate& v = r.volume_hit_or_miss;
    t.field("volume", pm(v.estimate, v.sigma) + " m^3 (hit or miss: " + std::to_string(v.points) +
                          " points tested by IK, 1 sigma)");
    v_ref = v.estimate;
    v_sigma = v.sigma;
  }
  const std::string vc = an::occupancy_caveat(r.voxels, v_ref, v_sigma);
  t.field("volume, voxels", pm(r.voxels.estimate, r.voxels.bound) + " m^3 (" +
                                fixed(r.voxels.cell_m * k_mm_per_m, 2) + " mm voxels, bound" +
                                (vc.empty() ? "" : "; " + vc) + ")");
  if (r.has_section_density) {
    t.field("section area", pm(r.section_area_m2.estimate, r.section_area_m2.sigma) +
                                " m^2 (change of variables, 1 sigma)");
    a_ref = r.section_area_m2.estimate;
    a_sigma = r.section_area_m2.sigma;
  } else if (r.has_section && r.has_membership) {
    const an::HitOrMissEstimate& s = r.section_hit_or_miss;
    t.field("section area", pm(s.estimate, s.sigma) + " m^2 (hit or miss: " +
                                std::to_string(s.points) + " points tested by IK, 1 sigma)");
    a_ref = s.estimate;
    a_sigma = s.sigma;
  }
  if (r.has_section) {
    const std::string pc = an::occupancy_caveat(r.pixels, a_ref, a_sigma);
    t.field("section area, pixels", pm(r.pixels.estimate, r.pixels.bound) + " m^2 (" +
                                        fixed(r.pixels.cell_m * k_mm_per_m, 2) +
                                        " mm pixels, bound" + (pc.empty() ? "" : "; " + pc) + ")");
    if (rail) t.field("section plane", a.workspace().section_description());
  }
  if (r.membership_misses > 0)
    out.warnings.push_back(std::to_string(r.membership_misses) + " of " +
                           std::to_string(r.membership_checked) +
                           " sampled endpoints failed the inverse-kinematics membership test; "
                           "the hit-or-miss estimates are low");
  if (r.outside_grid > 0)
    out.warnings.push_back(std::to_string(r.outside_grid) +
                           " samples fell outside the occupancy grids; the occupancy estimates "
                           "are lower bounds");
  out.text = t.str();
  return out;
}

std::string study_warning(const an::Arm& a, const an::StudyResult& r) {
  std::string s;
  for (const an::RangeReport& b : r.range_reports) {
    const an::JointInfo& j = a.joints()[b.joint];
    s += (s.empty() ? "" : "; ") + j.label + " reaches " +
         num(std::round(b.worst_value * k_deg_per_rad * 100) / 100) + " deg, outside its range [" +
         num(j.range.min * k_deg_per_rad) + ", " + num(j.range.max * k_deg_per_rad) + "] deg, on " +
         std::to_string(b.samples) + " of " + std::to_string(r.samples.size()) + " samples";
  }
  for (const an::OverLimitReport& o : r.speed_reports)
    s += (s.empty() ? "" : "; ") + a.drives()[o.drive].name + " needs " +
         fixed(std::fabs(o.peak), 4) + " rad/s, over the motor limit " + fixed(o.limit, 4) +
         " rad/s, on " + std::to_string(o.samples) + " samples";
  for (const an::OverLimitReport& o : r.effort_reports)
    s += (s.empty() ? "" : "; ") + a.drives()[o.drive].name + " carries " +
         fixed(std::fabs(o.peak), 3) + " N m, over its limit " + fixed(o.limit, 3) + " N m";
  if (r.unreached > 0)
    s += (s.empty() ? "" : "; ") + std::to_string(r.unreached) + " targets out of reach";
  return s.empty() ? s : r.spec.title + ": " + s + " (reported, not clipped)";
}

Json study_json(const an::Arm& a, const an::StudyResult& r) {
  Json j = Json::object();
  j["name"] = r.spec.name;
  j["title"] = r.spec.title;
  j["samples"] = r.samples.size();
  j["duration_s"] = json_number(r.duration_s);
  j["path_length_mm"] = json_number(r.path_length_m * k_mm_per_m);
  j["peak_endpoint_speed_m_s"] = json_number(r.peak_endpoint_speed_m_s);
  j["max_rate_difference_rad_s"] = json_number(r.max_rate_difference);
  Json joints = Json::array();
  for (std::size_t i = 0; i < a.joints().size(); ++i) {
    Json o = Json::object();
    o["name"] = a.joints()[i].name;
    o["peak_rate_rad_s"] = json_number(std::fabs(r.peak_joint_rate[i].value));
    o["peak_rate_t_s"] = json_number(r.peak_joint_rate[i].t_s);
    o["peak_torque_nm"] = json_number(std::fabs(r.peak_joint_effort[i].value));
    o["peak_torque_t_s"] = json_number(r.peak_joint_effort[i].t_s);
    joints.push_back(o);
  }
  j["joints"] = joints;
  Json drives = Json::array();
  for (std::size_t i = 0; i < a.drives().size(); ++i) {
    const an::DriveInfo& d = a.drives()[i];
    Json o = Json::object();
    o["name"] = d.id;
    o["peak_rate_rad_s"] = json_number(std::fabs(r.peak_drive_rate[i].value));
    o["max_rate_rad_s"] = json_number(d.max_speed);
    o["peak_torque_nm"] = json_number(std::fabs(r.peak_drive_effort[i].value));
    o["max_torque_nm"] = json_number(d.max_effort);
    drives.push_back(o);
  }
  j["drives"] = drives;
  Json ranges = Json::array();
  for (const an::RangeReport& b : r.range_reports) {
    Json o = Json::object();
    o["joint"] = b.joint + 1;
    o["name"] = a.joints()[b.joint].name;
    o["samples"] = b.samples;
    o["first_t_s"] = json_number(b.first_t_s);
    o["worst_deg"] = json_number(b.worst_value * k_deg_per_rad);
    o["worst_t_s"] = json_number(b.worst_t_s);
    o["bound_deg"] = json_number(b.bound * k_deg_per_rad);
    ranges.push_back(o);
  }
  j["outside_range"] = ranges;
  for (const auto& [key, reports] :
       {std::pair{"over_speed", &r.speed_reports}, std::pair{"over_torque", &r.effort_reports}}) {
    Json list = Json::array();
    for (const an::OverLimitReport& o : *reports) {
      Json e = Json::object();
      e["drive"] = o.drive + 1;
      e["samples"] = o.samples;
      e["peak"] = json_number(o.peak);
      e["peak_t_s"] = json_number(o.peak_t_s);
      e["limit"] = json_number(o.limit);
      list.push_back(e);
    }
    j[key] = list;
  }
  j["unreached"] = r.unreached;
  j["singular"] = r.singular;
  j["within_limits"] = r.within_limits();
  j["core_check"] = Json{{"accepted", r.core.accepted}, {"message", r.core.sentence}};
  return j;
}

Output run_studies(const AnalyzeState& st, const Arm& arm, const an::Arm& a,
                   const std::filesystem::path& dir, const std::string& command) {
  const bool circle = st.kind == "circle";
  const std::size_t n =
      st.samples.empty() ? an::paper::k_circle_points
                         : static_cast<std::size_t>(whole_number(
                               st.samples, "--samples", k_min_study_samples, k_max_study_samples));
  double side_mm = k_default_square_side_mm;
  if (!st.side.empty()) {
    side_mm = parse_number(st.side, "--side");
    if (!(side_mm > 0) || side_mm > 2000)
      throw CliError::input("--side: '" + std::string(trim(st.side)) +
                            "' must be a length above 0 and at most 2000 mm");
  }
  std::vector<an::StudyResult> studies;
  for (an::Plane p : planes(st, circle ? "all" : "yz"))
    studies.push_back(an::run_study(
        a, circle ? an::paper_circle(a, p, n) : an::square_study(a, p, side_mm * k_m_per_mm, n)));

  an::ReportContext ctx{command, arm.origin, {}, !st.no_figures};
  ctx.files = write_outputs(
      dir, !st.no_figures,
      [&] {
        std::vector<std::string> f;
        for (const an::StudyResult& r : studies) {
          const std::vector<std::string> t = an::write_study_tables(a, r, dir);
          f.insert(f.end(), t.begin(), t.end());
        }
        return f;
      },
      [&] { return an::write_study_figures(a, studies, st.kind, dir); },
      [&](const std::vector<std::string>& files) {
        an::ReportContext c = ctx;
        c.files = files;
        return an::study_report(a, st.kind, studies, c);
      });

  Output out;
  Json& j = out.json = json_header("tendril.analyze." + st.kind + "/1", arm);
  j["force_n"] = json_array(studies.front().spec.force_n);
  Json list = Json::array();
  for (const an::StudyResult& r : studies) list.push_back(study_json(a, r));
  j["studies"] = list;
  j["out_dir"] = dir.string();
  j["files"] = ctx.files;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("force at the endpoint", values(studies.front().spec.force_n), 3, "N");
  for (const an::StudyResult& r : studies) {
    t.blank();
    t.heading(r.spec.title + ": " + std::to_string(r.samples.size()) + " samples over " +
              fixed(r.duration_s, 3) + " s");
    t.numbers("peak endpoint speed", {r.peak_endpoint_speed_m_s}, 4, "m/s");
    std::vector<double> jr, jt, dr, dt;
    for (const an::Peak& p : r.peak_joint_rate) jr.push_back(std::fabs(p.value));
    for (const an::Peak& p : r.peak_joint_effort) jt.push_back(std::fabs(p.value));
    for (const an::Peak& p : r.peak_drive_rate) dr.push_back(std::fabs(p.value));
    for (const an::Peak& p : r.peak_drive_effort) dt.push_back(std::fabs(p.value));
    t.numbers("peak joint rates (J^-1)", jr, 4, "rad/s");
    t.field("  J^-1 vs differences",
            "max difference " + fixed(r.max_rate_difference, 6) + " rad/s");
    t.numbers("peak drive-axis rates", dr, 4,
              "rad/s (limit " + fixed(a.drives()[0].max_speed, 4) + ")");
    t.numbers("peak joint torques", jt, 3, "N m");
    t.numbers("peak drive-axis torques", dt, 3,
              "N m (limit " + fixed(a.drives()[0].max_effort, 3) + ")");
    const std::string w = study_warning(a, r);
    t.field("limits",
            w.empty() ? "every sample within every range and limit" : "EXCEEDED (see warnings)");
    t.field("core check", r.core.sentence);
    if (!w.empty()) out.warnings.push_back(w);
  }
  out.text = t.str();
  return out;
}

Output run_analyze(const AnalyzeState& st, const Arm& arm) {
  const std::string kind(trim(st.kind));
  if (kind != "workspace" && kind != "circle" && kind != "square")
    throw CliError::input("unknown analysis '" + kind + "' (analyses: workspace, circle, square)");
  if (kind == "workspace") {
    refuse(st.plane, "--plane", "circle and square", kind);
    refuse(st.side, "--side", "square", kind);
  } else {
    refuse(st.seed, "--seed", "workspace", kind);
    refuse(st.threads, "--threads", "workspace", kind);
    if (kind == "circle") refuse(st.side, "--side", "square", kind);
  }
  if (kind != "workspace" && arm.kind == ArmKind::Lingxtend)
    throw CliError::input("analyze " + kind +
                          " works only for --arm worm3dof; for lingxtend only the workspace is "
                          "analysed");
  const std::unique_ptr<an::Arm> a = analysis_arm(arm);
  const std::filesystem::path dir(unguard(st.out));
  std::string command = "tendril analyze " + kind;
  for (const auto& [opt, v] : {std::pair{"--samples", st.samples}, std::pair{"--seed", st.seed},
                               std::pair{"--threads", st.threads}, std::pair{"--plane", st.plane},
                               std::pair{"--side", st.side}})
    if (!v.empty()) command += std::string(" ") + opt + " " + std::string(trim(v));
  command += " --out " + dir.string() + (st.no_figures ? " --no-figures" : "");
  try {
    an::prepare_output_dir(dir);
    AnalyzeState s = st;
    s.kind = kind;
    Output out = kind == "workspace" ? run_workspace(s, arm, *a, dir, command)
                                     : run_studies(s, arm, *a, dir, command);
    out.json["warnings"] = out.warnings;
    out.text += "\nreport                      " + (dir / "report.md").string() + "\n";
    return out;
  } catch (const an::OutputError& e) {
    throw CliError::input(e.what());
  } catch (const an::ToolError& e) {
    throw tool_error(std::string(e.what()) + "; or pass --no-figures");
  } catch (const std::invalid_argument& e) {
    throw CliError::input(e.what());
  }
}

}  // namespace

Command add_analyze_command(CLI::App& app) {
  auto st = std::make_shared<AnalyzeState>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Workspace (Monte Carlo), circle and square studies of an arm: CSV tables, PNG and SVG "
      "figures (gnuplot) and a report compared with the paper, in --out DIR");
  cmd->add_option("analysis", st->kind, "workspace, circle or square")->required();
  cmd->add_option("--out", st->out, "Directory for the tables, figures and report.md")
      ->type_name("DIR")
      ->required();
  cmd->add_option("--samples", st->samples,
                  "workspace: configurations to draw (default 20000, lingxtend 1000, up to "
                  "1e10; lingxtend also tests as many points by IK, at most 262144); circle and "
                  "square: points per path (default 500)")
      ->type_name("N");
  cmd->add_option("--seed", st->seed, "workspace: seed of the random draw (default 1)")
      ->type_name("S");
  cmd->add_option("--threads", st->threads, "workspace: threads (default 0: one per core)")
      ->type_name("K");
  cmd->add_option("--plane", st->plane,
                  "circle: xy, xz, yz or all (default all); square: the same (default yz)")
      ->type_name("PLANE");
  cmd->add_option("--side", st->side, "square: side in mm (default 200)")->type_name("MM");
  cmd->add_flag("--no-figures", st->no_figures, "Write the tables and the report only");
  add_common_options(*cmd, st->common);
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [st](const Arm& arm) { return run_analyze(*st, arm); }};
}

}  // namespace tendril::cli
