// report.md of `tendril analyze circle` and `tendril analyze square`.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "markdown.hpp"
#include "tendril/host/analysis/paper.hpp"
#include "tendril/host/analysis/report.hpp"
#include "tendril/host/analysis/tables.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

std::string unit_rate(bool revolute) {
  return revolute ? "rad/s" : "m/s";
}
std::string unit_effort(bool revolute) {
  return revolute ? "N m" : "N";
}

std::string at(const Peak& p, int decimals, const std::string& unit) {
  return text::fixed(std::fabs(p.value), decimals) + " " + unit + " at " + text::fixed(p.t_s, 3) +
         " s";
}

std::string percent(double v, double limit) {
  return text::fixed(100.0 * v / limit, 1) + "%";
}

std::string range_lines(const Arm& arm, const StudyResult& r) {
  if (r.range_reports.empty()) return "none";
  std::string s;
  for (const RangeReport& b : r.range_reports) {
    const JointInfo& j = arm.joints()[b.joint];
    const ColumnUnits u = column_units(j.revolute);
    s += (s.empty() ? "" : "; ") + j.label + " reaches " +
         text::fixed(b.worst_value * u.position_scale, 2) + " " + u.position + " at " +
         text::fixed(b.worst_t_s, 3) + " s, past " + text::fixed(b.bound * u.position_scale, 2) +
         " " + u.position + ", on " + std::to_string(b.samples) + " of " +
         std::to_string(r.samples.size()) + " samples from t = " + text::fixed(b.first_t_s, 3) +
         " s";
  }
  return s;
}

std::string over_lines(const Arm& arm, const StudyResult& r,
                       const std::vector<OverLimitReport>& reports, bool speed) {
  if (reports.empty()) return "none";
  std::string s;
  for (const OverLimitReport& o : reports) {
    const DriveInfo& d = arm.drives()[o.drive];
    const std::string unit = speed ? unit_rate(d.revolute) : unit_effort(d.revolute);
    s += (s.empty() ? "" : "; ") + d.name + " " + text::fixed(std::fabs(o.peak), speed ? 4 : 3) +
         " " + unit + " at " + text::fixed(o.peak_t_s, 3) + " s, over " + text::fixed(o.limit, 4) +
         " " + unit + ", on " + std::to_string(o.samples) + " of " +
         std::to_string(r.samples.size()) + " samples";
  }
  return s;
}

std::string results_table(const Arm& arm, const std::vector<StudyResult>& studies) {
  std::vector<std::string> header = {"quantity"};
  for (const StudyResult& r : studies) header.push_back(r.spec.title);
  std::vector<std::vector<std::string>> rows;
  auto row = [&](const std::string& label, auto&& cell) {
    std::vector<std::string> rw = {label};
    for (const StudyResult& r : studies) rw.push_back(cell(r));
    rows.push_back(rw);
  };
  row("path", [](const StudyResult& r) { return r.spec.shape; });
  row("samples", [](const StudyResult& r) {
    return std::to_string(r.samples.size()) + " over " + text::fixed(r.duration_s, 3) +
           " s (every " + text::fixed(r.step_s * 1e3, 2) + " ms)";
  });
  row("peak endpoint speed",
      [](const StudyResult& r) { return text::fixed(r.peak_endpoint_speed_m_s, 4) + " m/s"; });
  for (std::size_t j = 0; j < arm.joints().size(); ++j) {
    const JointInfo& ji = arm.joints()[j];
    row("peak rate " + ji.name + " (J⁻¹)",
        [&](const StudyResult& r) { return at(r.peak_joint_rate[j], 4, unit_rate(ji.revolute)); });
  }
  row("largest |J⁻¹ rate − differenced rate|",
      [](const StudyResult& r) { return text::sig(r.max_rate_difference, 3) + " rad/s"; });
  for (std::size_t d = 0; d < arm.drives().size(); ++d) {
    const DriveInfo& di = arm.drives()[d];
    row("peak rate " + di.name, [&](const StudyResult& r) {
      return at(r.peak_drive_rate[d], 4, unit_rate(di.revolute)) + " (" +
             percent(std::fabs(r.peak_drive_rate[d].value), di.max_speed) + " of " +
             text::fixed(di.max_speed, 4) + ")";
    });
  }
  for (std::size_t j = 0; j < arm.joints().size(); ++j) {
    const JointInfo& ji = arm.joints()[j];
    row("peak torque tau " + ji.name + " (J^T f)", [&](const StudyResult& r) {
      return at(r.peak_joint_effort[j], 3, unit_effort(ji.revolute));
    });
  }
  for (std::size_t d = 0; d < arm.drives().size(); ++d) {
    const DriveInfo& di = arm.drives()[d];
    row("peak torque " + di.name, [&](const StudyResult& r) {
      return at(r.peak_drive_effort[d], 3, unit_effort(di.revolute)) + " (" +
             percent(std::fabs(r.peak_drive_effort[d].value), di.max_effort) + " of " +
             text::fixed(di.max_effort, 3) + ")";
    });
  }
  row("joints outside their ranges", [&](const StudyResult& r) { return range_lines(arm, r); });
  row("drive axes over the speed limit",
      [&](const StudyResult& r) { return over_lines(arm, r, r.speed_reports, true); });
  row("drive axes over the torque limit",
      [&](const StudyResult& r) { return over_lines(arm, r, r.effort_reports, false); });
  row("targets out of reach / singular", [](const StudyResult& r) {
    return std::to_string(r.unreached) + " / " + std::to_string(r.singular);
  });
  row("the core's trajectory check", [](const StudyResult& r) { return r.core.sentence; });
  return md::table(header, rows);
}

// "XY" for circle_xy.
std::string plane_of(const StudyResult& r) {
  std::string p = r.spec.name.substr(r.spec.name.find('_') + 1);
  for (char& c : p) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return p;
}

const StudyResult* find(const std::vector<StudyResult>& studies, const std::string& name) {
  for (const StudyResult& r : studies)
    if (r.spec.name == name) return &r;
  return nullptr;
}

// The per-circle peaks of the actuated joints' and drive axes' rates, as text.
std::string rate_peaks(const Arm& arm, const std::vector<StudyResult>& studies, bool drives) {
  std::string s;
  for (const StudyResult& r : studies) {
    std::size_t best = 0;
    const std::vector<Peak>& p = drives ? r.peak_drive_rate : r.peak_joint_rate;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!drives && !arm.joints()[i].actuated) continue;
      if (std::fabs(p[i].value) > std::fabs(p[best].value)) best = i;
    }
    const std::string who = drives ? arm.drives()[best].id : arm.joints()[best].name;
    s += (s.empty() ? "" : "; ") + plane_of(r) + " " + who + " " +
         text::fixed(std::fabs(p[best].value), 3);
  }
  return s + " rad/s";
}

// The circle, over all studies and actuated joints, whose peak joint rate is nearest `value`.
std::string nearest_joint_rate(const Arm& arm, const std::vector<StudyResult>& studies,
                               double value) {
  double best = INFINITY;
  std::string s;
  for (const StudyResult& r : studies)
    for (std::size_t j = 0; j < r.peak_joint_rate.size(); ++j) {
      if (!arm.joints()[j].actuated) continue;
      const double v = std::fabs(r.peak_joint_rate[j].value);
      if (std::fabs(v - value) < best) {
        best = std::fabs(v - value);
        s = plane_of(r) + " circle's " + arm.joints()[j].name + ", " + text::fixed(v, 3) + " rad/s";
      }
    }
  return s;
}

std::string force_text(const Point& f) {
  return "(" + text::fixed(f[0], 3) + ", " + text::fixed(f[1], 3) + ", " + text::fixed(f[2], 3) +
         ") N";
}

// Peak joint and drive torques of one study under several readings of the paper's load.
std::string force_table(const Arm& arm, const StudyResult& r) {
  const double g = paper::k_standard_gravity_m_s2;
  struct Reading {
    const char* what;
    Point f;
  };
  const Reading readings[] = {
      {"the arm pushes 1 kgf along −x and holds the 1 kg payload (Tendril's reading of section "
       "8.1)",
       Point{{-g, 0, g}}},
      {"the arm resists a 1 kgf push along −x (so exerts +x) and holds the payload",
       Point{{g, 0, g}}},
      {"the payload only", Point{{0, 0, g}}},
  };
  std::vector<std::vector<std::string>> rows;
  for (const Reading& rd : readings) {
    const EffortPeaks p = peak_efforts(arm, r, rd.f);
    std::size_t j = 0, d = 0;
    for (std::size_t i = 0; i < p.joint.size(); ++i)
      if (std::fabs(p.joint[i].value) > std::fabs(p.joint[j].value)) j = i;
    for (std::size_t i = 0; i < p.drive.size(); ++i)
      if (std::fabs(p.drive[i].value) > std::fabs(p.drive[d].value)) d = i;
    rows.push_back(
        {std::string(rd.what), force_text(rd.f),
         arm.joints()[j].name + " " + text::fixed(std::fabs(p.joint[j].value), 3) + " N m",
         arm.drives()[d].id + " " + text::fixed(std::fabs(p.drive[d].value), 3) + " N m"});
  }
  return md::table({"reading of the load", "force the arm exerts f", "peak joint torque",
                    "peak drive-axis torque"},
                   rows);
}

std::string circle_paper_table(const Arm& arm, const std::vector<StudyResult>& studies) {
  const DriveInfo& d0 = arm.drives()[0];
  std::vector<std::vector<std::string>> rows;
  std::string speeds;
  for (const StudyResult& r : studies)
    speeds += (speeds.empty() ? "" : ", ") + plane_of(r) + " " +
              text::fixed(r.peak_endpoint_speed_m_s, 4);
  rows.push_back({"endpoint speed (section 8.1, Fig. 16A)",
                  text::fixed(paper::k_endpoint_speed_m_s, 2) + " m/s", speeds + " m/s",
                  "agrees: 2π × 0.15 m / 2 s = 0.4712 m/s, rounded by the paper (the Fig. 16 "
                  "caption's \"three rotations in 10 s\" would be 0.28 m/s)"});
  rows.push_back({"motor speed limit (eq. 1; section 8.1)",
                  text::fixed(paper::k_speed_limit_eq1_rad_s, 2) + " rad/s; " +
                      text::fixed(paper::k_speed_limit_section81_rad_s, 2) + " rad/s",
                  text::fixed(d0.max_speed, 4) + " rad/s",
                  "agrees: 28 rpm × 24/40 = 1.7593 rad/s; 1.77 in section 8.1 is a slip"});
  rows.push_back({"peak joint speed (section 8.1, Fig. 16B)",
                  text::fixed(paper::k_peak_joint_speed_rad_s, 2) + " rad/s, circle not named",
                  "joints: " + rate_peaks(arm, studies, false) +
                      "; drive axes: " + rate_peaks(arm, studies, true),
                  "nearest: the " +
                      nearest_joint_rate(arm, studies, paper::k_peak_joint_speed_rad_s) +
                      ". The paper does not name its circle, and the XY and YZ circles' elbow "
                      "peaks bracket 1.64 rad/s. The motors turn the drive axes (motor 3 turns "
                      "θ2 + θ3), whose peaks are lower on those circles"});
  std::string verdict;
  for (const StudyResult& r : studies) {
    double top = 0;
    for (const Peak& p : r.peak_drive_rate) top = std::max(top, std::fabs(p.value));
    verdict +=
        (verdict.empty() ? "" : "; ") + plane_of(r) + ": " +
        (r.speed_reports.empty() ? "yes, " + percent(top, d0.max_speed) + " of the limit at most"
                                 : "no: " + over_lines(arm, r, r.speed_reports, true));
  }
  rows.push_back({"speeds below the motor limit (section 8.1)", "yes, \"notably beneath\"", verdict,
                  "disagrees for the XZ circle when it is in the study: its shoulder and "
                  "forearm axes need more than the motors give"});
  std::string fit;
  for (const StudyResult& r : studies)
    fit += (fit.empty() ? "" : "; ") + plane_of(r) + ": " +
           (r.range_reports.empty() ? std::string("inside every range") : range_lines(arm, r));
  rows.push_back({"circles inside the workspace (section 8.1)",
                  "\"comfortably fit within the robotic arm's operational workspace\"", fit,
                  "disagrees for the XZ circle: at its point farthest from the shoulder the "
                  "elbow would have to open past θ3 = −35°; the paper checked reach, not the "
                  "joint ranges. The core refuses that trajectory before the arm moves"});
  std::string fd;
  for (const StudyResult& r : studies)
    fd += (fd.empty() ? "" : ", ") + plane_of(r) + " " + text::sig(r.max_rate_difference, 2);
  rows.push_back({"J⁻¹ rates vs. finite differences (section 8.1)", "\"consistent results\"",
                  "largest difference " + fd + " rad/s over " +
                      std::to_string(studies.front().samples.size()) + " points",
                  "agrees: the difference is the O(h²) error of the central difference"});
  const StudyResult* yz = find(studies, "circle_yz");
  if (yz != nullptr) {
    std::size_t j = 0, d = 0;
    for (std::size_t i = 0; i < yz->peak_joint_effort.size(); ++i)
      if (std::fabs(yz->peak_joint_effort[i].value) > std::fabs(yz->peak_joint_effort[j].value))
        j = i;
    for (std::size_t i = 0; i < yz->peak_drive_effort.size(); ++i)
      if (std::fabs(yz->peak_drive_effort[i].value) > std::fabs(yz->peak_drive_effort[d].value))
        d = i;
    const double tj = std::fabs(yz->peak_joint_effort[j].value);
    const double g = paper::k_standard_gravity_m_s2;
    const double td = std::fabs(yz->peak_drive_effort[d].value);
    rows.push_back(
        {"peak joint torque, YZ circle (section 8.1, Fig. 17)",
         text::fixed(paper::k_peak_joint_torque_nm, 2) + " N m",
         "joint (J^T f): " + arm.joints()[j].name + " " + text::fixed(tj, 3) +
             " N m; drive axis: " + arm.drives()[d].id + " " + text::fixed(td, 3) + " N m",
         "the joint torque is " + text::fixed(100.0 * (tj / paper::k_peak_joint_torque_nm - 1), 1) +
             "% above the paper's with f = " + force_text(yz->spec.force_n) +
             ". 8.56 N m is 1 kgf on a lever of " +
             text::fixed(paper::k_peak_joint_torque_nm / g * 1e3, 0) +
             " mm; ours peaks at the top of the circle, where the push acts on "
             "z − L1 and the payload on R, " +
             text::fixed(tj / g * 1e3, 0) +
             " mm together. None of the readings of the load below gives 8.56 N m, "
             "and the XY and XZ circles give as much or more, so the paper's simulation must "
             "differ from its text in load or geometry. Either way the motors do "
             "not carry J^T f: the drive axes need at most " +
             text::fixed(td, 2) + " N m"});
    rows.push_back({"torque limit (eq. 2)", text::fixed(paper::k_torque_limit_nm, 2) + " N m",
                    text::fixed(d0.max_effort, 4) + " N m", "agrees: 5 N m × 40/24"});
    rows.push_back({"peak torque against the limit (section 8.1)",
                    "8.56 N m \"marginally surpasses\" 8.33 N m; acceptable intermittently",
                    "joint torque " + percent(tj, d0.max_effort) +
                        " of the limit, but the "
                        "drive axes carry " +
                        percent(td, d0.max_effort),
                    "disagrees: the paper reads J^T f as motor torques. The parallelogram "
                    "carries the end link's moment, so the axes carry T1 = τ1, T2 = τ2 − τ3, "
                    "T3 = τ3 − τ4 (docs/kinematics.md, Statics), well inside the limit"});
  }
  return md::table({"figure / number", "paper", "Tendril",
                    "agreement, and the assumption that "
                    "explains a difference"},
                   rows);
}

}  // namespace

std::string study_report(const Arm& arm, const std::string& kind,
                         const std::vector<StudyResult>& studies, const ReportContext& ctx) {
  std::string s = "# " + std::string(kind == "circle" ? "Circle" : "Square") + " studies of " +
                  arm.name() + "\n\n";
  s += "Made by `" + ctx.command + "` (model: " + ctx.model +
       "). The method is explained in "
       "docs/analysis.md.\n\n";
  s += "## Method\n\n";
  s += "- The endpoint follows each path as the core times it (motion/cartesian_trajectory.hpp); "
       "its velocity is the trajectory's derivative.\n";
  s += "- Joint angles by the core's inverse kinematics at every sample, each joint checked "
       "against its range; a target reachable only outside a range is solved anyway (the "
       "geometric solution nearest the ranges) and reported, never clipped.\n";
  s += "- Joint rates by J⁻¹ (eq. 15) and, independently, by central differences of the joint "
       "angles; drive-axis rates from the J⁻¹ rates.\n";
  if (!studies.empty())
    s += "- Static torques J^T f (eq. 16) for the force the arm exerts at the endpoint: " +
         studies.front().spec.force_text + "; drive-axis torques from them.\n";
  s += "- The core's own trajectory check (IK every 1 ms, then the drive axes' speed, "
       "acceleration and jerk against their limits; the first offence refuses the path) gives "
       "its verdict on each path.\n\n";
  s += "## Results\n\n" + results_table(arm, studies) + "\n";
  if (arm.name() == "worm3dof" && kind == "circle" && !studies.empty()) {
    s += "## Paper vs. Tendril\n\n" + circle_paper_table(arm, studies) + "\n";
    const StudyResult* yz = find(studies, "circle_yz");
    const StudyResult& r = yz != nullptr ? *yz : studies.front();
    s += "### Readings of the load (" + r.spec.title + ")\n\n";
    s += "Section 8.1 asks for \"a realistic payload of 1kg while applying a force of 1Kgf in "
         "the negative x-direction\"; who applies the force to whom decides the signs:\n\n";
    s += force_table(arm, r) + "\n";
  } else if (arm.name() == "worm3dof") {
    s += "## Paper vs. Tendril\n\nThe paper has no square study: these numbers are Tendril's "
         "own, at the circles' speed and with the circles' load, against the same limits "
         "(drive-axis speed " +
         text::fixed(arm.drives()[0].max_speed, 4) + " rad/s, torque " +
         text::fixed(arm.drives()[0].max_effort, 3) + " N m).\n\n";
  }
  s += "## Files\n\n";
  if (!ctx.figures) s += "Figures were not drawn (--no-figures).\n\n";
  s += md::file_list(ctx.files);
  return s;
}

}  // namespace tendril::host::analysis
