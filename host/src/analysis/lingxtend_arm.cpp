// The LingXtend hybrid arm behind the analysis interface: its workspace; every number is the
// core's (forward kinematics, limits, and the inverse kinematics that decides membership).
#include "tendril/host/analysis/lingxtend_arm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "text_format.hpp"

namespace tendril::host::analysis {

namespace {

// Sampled coordinates: slider 1, the pivot span s2 - s1, then theta1..theta4.
constexpr std::size_t k_sampled = 6;

lingxtend::Inputs<double> inputs_of(const JointVector& q) {
  return lingxtend::Inputs<double>{{q.at(0), q.at(1), q.at(2), q.at(3), q.at(4), q.at(5)}};
}

// An angle within (-3 pi, 3 pi] into (-pi, pi].
double wrap(double a) {
  constexpr double pi = std::numbers::pi;
  return a > pi ? a - 2 * pi : (a <= -pi ? a + 2 * pi : a);
}

bool in_range(double v, const lingxtend::Range<double>& r) {
  return v >= r.min && v <= r.max;
}

// The order in which the pitches of a scan of `steps` intervals are tried: both ends, then the
// middle, then the quarters and so on, so that a reachable point is usually found in a few.
std::vector<int> scan_order(int steps) {
  std::vector<int> order = {0, steps};
  std::vector<bool> seen(static_cast<std::size_t>(steps) + 1, false);
  seen[0] = seen[static_cast<std::size_t>(steps)] = true;
  for (int step = steps / 2; step >= 1; step /= 2)
    for (int i = step; i < steps; i += step)
      if (!seen[static_cast<std::size_t>(i)]) {
        seen[static_cast<std::size_t>(i)] = true;
        order.push_back(i);
      }
  for (int i = 0; i <= steps; ++i)  // any left by a count that is not a power of two
    if (!seen[static_cast<std::size_t>(i)]) order.push_back(i);
  return order;
}

// The box that holds the workspace: C's travel along the rail (widest at the smallest span) and
// its height range, with the serial part's reach d2 + d3 + d4 across and along, d4 up and down.
std::vector<Interval> workspace_box(const lingxtend::Model<double>& m) {
  const double reach = m.d2_m + m.d3_m + m.d4_m;
  const double w = (lingxtend::min_span(m) - m.gear_distance_m) / 2;
  const double cx_min = m.slider_length_m / 2 + w;
  const double cx_max = m.rail_length_m - m.slider_length_m / 2 - m.gear_distance_m - w;
  const lingxtend::Range<double> cz = lingxtend::apex_height_range(m);
  return {{cx_min - reach, cx_max + reach},
          {m.apex_lateral_m - reach, m.apex_lateral_m + reach},
          {cz.min - m.d4_m, cz.max + m.d4_m}};
}

}  // namespace

bool lingxtend_reachable(const lingxtend::Model<double>& m, const Point& p_m, int pitch_steps) {
  if (pitch_steps < 1)
    throw std::invalid_argument("lingxtend_reachable: pitch_steps " + std::to_string(pitch_steps) +
                                " must be at least 1");
  static const std::vector<int> default_order = scan_order(k_lingxtend_pitch_steps);
  const std::vector<int> other =
      pitch_steps == k_lingxtend_pitch_steps ? std::vector<int>{} : scan_order(pitch_steps);
  const std::vector<int>& order = other.empty() ? default_order : other;
  // C's height z - d4 sin(pitch) must lie in the linkage's range: an interval of the pitch.
  const lingxtend::Range<double> cz = lingxtend::apex_height_range(m);
  const lingxtend::Range<double> pr = m.joint_rad[2];
  const double lo = std::max(pr.min, std::asin(std::clamp((p_m[2] - cz.max) / m.d4_m, -1.0, 1.0)));
  const double hi = std::min(pr.max, std::asin(std::clamp((p_m[2] - cz.min) / m.d4_m, -1.0, 1.0)));
  if (!(lo <= hi)) return false;
  const double roll = std::clamp(0.0, m.joint_rad[3].min, m.joint_rad[3].max);
  for (int i : order) {
    const double pitch = lo + (hi - lo) * i / pitch_steps;
    const lingxtend::IkFamily<double> f =
        lingxtend::solve(m, lingxtend::Target<double>{{{p_m[0], p_m[1], p_m[2]}}, pitch, roll});
    if (f.status == Status::Ok) return true;
  }
  return false;
}

namespace {

// s1 over its travel at the smallest span (the widest it gets), the span between the minimum
// gap and the straight-pose margin, each serial joint over its range. A sample whose s1 is
// beyond its travel for the drawn span puts slider 2 past the rail's end and is invalid. The
// map to the tip is redundant, so there is no volume density; the volume and the section's
// area come from hit or miss with the core's inverse kinematics (docs/analysis.md).
//
// The section is the vertical plane through C's line, y = e4, parallel to the rail: the plane
// the linkage moves in and the workspace's plane of symmetry (the yaw ranges are symmetric).
// Each sample gives a point of it: its serial part turned about C's vertical axis until the tip
// lies in the plane, ahead of C or, for a tip behind C, behind it when the yaw ranges allow
// (docs/analysis.md).
class LingxtendWorkspace final : public WorkspaceModel {
 public:
  explicit LingxtendWorkspace(const lingxtend::Model<double>& m) : m_(m) {}

  std::vector<Interval> sample_box() const override {
    const lingxtend::Range<double> s1 = lingxtend::slider1_travel(m_, lingxtend::min_span(m_));
    std::vector<Interval> box = {{s1.min, s1.max},
                                 {lingxtend::min_span(m_), lingxtend::max_span(m_)}};
    for (const lingxtend::Range<double>& r : m_.joint_rad) box.push_back({r.min, r.max});
    return box;
  }
  std::vector<std::string> sample_names() const override {
    return {"slider1", "span", "theta1", "theta2", "theta3", "theta4"};
  }
  bool sample_is_length(std::size_t i) const override { return i < 2; }

  void evaluate(const double* q, std::size_t n, WorkspaceSample* out) const override {
    for (std::size_t i = 0; i < n; ++i, q += k_sampled) {
      const lingxtend::Inputs<double> in{{q[0], q[0] + q[1], q[2], q[3], q[4], q[5]}};
      WorkspaceSample& s = out[i];
      s = WorkspaceSample{};
      if (lingxtend::check_limits(m_, in).violated) continue;
      const lingxtend::Endpoint<double> e = lingxtend::forward(m_, in);
      if (e.status != Status::Ok) continue;
      s.x_m = e.p_m[0];
      s.y_m = e.p_m[1];
      s.z_m = e.p_m[2];
      s.section_u_m = section_x(in, e);
      s.section_v_m = e.p_m[2];
      s.valid = true;
    }
  }

  bool has_volume_density() const override { return false; }
  bool has_section() const override { return true; }
  bool has_section_density() const override { return false; }
  std::string section_u_name() const override { return "x_mm"; }
  std::string section_v_name() const override { return "z_mm"; }
  std::string section_description() const override {
    const bool symmetric =
        m_.joint_rad[0].min == -m_.joint_rad[0].max && m_.joint_rad[1].min == -m_.joint_rad[1].max;
    return "the vertical plane through C's line, y = e4 = " +
           text::fixed(m_.apex_lateral_m * 1e3, 1) + " mm, parallel to the rail (the linkage's " +
           (symmetric ? "plane, the workspace's plane of symmetry)" : "plane)");
  }

  ReachFrom reach_from() const override { return ReachFrom::RailLine; }
  bool has_membership() const override { return true; }
  bool contains(const Point& p_m) const override { return lingxtend_reachable(m_, p_m); }
  std::vector<Interval> bounding_box() const override { return workspace_box(m_); }
  std::vector<Interval> section_box() const override {
    const std::vector<Interval> b = workspace_box(m_);
    return {b[0], b[2]};
  }
  Point section_point(double u_m, double v_m) const override {
    return Point{{u_m, m_.apex_lateral_m, v_m}};
  }

 private:
  // The section's x of a sample: its serial part turned about C's vertical axis (theta1
  // changed, or theta1 and the sign of theta2) so that the tip lies in the plane y = e4, on the
  // side of C it was on, ahead or behind, if a yaw within the ranges points there, otherwise on
  // the other side. Nothing else changes, so the turned tip keeps its height and its
  // horizontal distance from C, and lies that distance ahead of or behind C. (For this arm the
  // tip's direction from link d2 stays within 120 deg, so ahead is always possible; a tip that
  // could be turned nowhere keeps its own x.)
  double section_x(const lingxtend::Inputs<double>& in,
                   const lingxtend::Endpoint<double>& e) const {
    const double ax = e.p_m[0] - e.apex_m[0], ay = e.p_m[1] - e.apex_m[1];
    const double phi = wrap(std::atan2(ay, ax) - in[2]);  // the tip's direction from link d2
    const int first = ax < 0 ? 2 : 0;
    for (int k = 0; k < 4; ++k) {
      // (theta1, theta2) pointing ahead, ahead mirrored, behind, behind mirrored.
      const int c = (first + k) % 4;
      const double turn = c < 2 ? 0.0 : std::numbers::pi;
      const double t1 = wrap(turn + (c % 2 == 0 ? -phi : phi));
      const double t2 = c % 2 == 0 ? in[3] : -in[3];
      if (in_range(t1, m_.joint_rad[0]) && in_range(t2, m_.joint_rad[1])) {
        const double d = std::hypot(ax, ay);
        return e.apex_m[0] + (c < 2 ? d : -d);
      }
    }
    return e.p_m[0];
  }

  lingxtend::Model<double> m_;
};

[[noreturn]] void unsupported(const char* what) {
  throw std::invalid_argument(std::string("lingxtend: ") + what +
                              " is not supported; analyze supports only the workspace for this "
                              "arm");
}

class LingxtendArm final : public Arm {
 public:
  explicit LingxtendArm(const lingxtend::Model<double>& m) : m_(m), workspace_(m) {
    const lingxtend::Range<double> s1 = lingxtend::slider1_travel(m_, lingxtend::min_span(m_));
    const double s2_max = m_.rail_length_m - m_.slider_length_m;
    joints_.push_back({"slider1", "slider1 (joint 1, rail)", false, {s1.min, s1.max}, true});
    joints_.push_back(
        {"slider2", "slider2 (joint 2, rail)", false, {lingxtend::min_span(m_), s2_max}, true});
    const char* labels[4] = {"theta1 (joint 3, yaw)", "theta2 (joint 4, yaw)",
                             "theta3 (joint 5, pitch)", "theta4 (joint 6, roll)"};
    for (std::size_t i = 0; i < 4; ++i)
      joints_.push_back({std::string(labels[i], 6),
                         labels[i],
                         true,
                         {m_.joint_rad[i].min, m_.joint_rad[i].max},
                         true});
    for (std::size_t i = 0; i < 6; ++i) {
      const bool slider = i < 2;
      std::string id = "J";  // (appended, not "J" + ...: GCC 12 warns falsely on that form)
      id += std::to_string(i + 1);
      drives_.push_back({id, joints_[i].label, !slider,
                         slider ? m_.motion.slider_speed_m_s : m_.motion.joint_speed_rad_s, 0});
    }
  }

  const std::string& name() const override { return name_; }
  const std::vector<JointInfo>& joints() const override { return joints_; }
  const std::vector<DriveInfo>& drives() const override { return drives_; }
  // The carriages together in the middle of the rail (the highest apex), the tool level along
  // the rail.
  JointVector canonical() const override {
    const double span = lingxtend::min_span(m_);
    const lingxtend::Range<double> s1 = lingxtend::slider1_travel(m_, span);
    const double mid = (s1.min + s1.max) / 2;
    return {mid, mid + span, 0, 0, 0, 0};
  }
  const WorkspaceModel& workspace() const override { return workspace_; }

  // Slider 1's pivot, its link's gear, C, then the serial chain's joint origins to the tool tip.
  std::vector<Point> skeleton(const JointVector& q) const override {
    const lingxtend::Inputs<double> in = inputs_of(q);
    const lingxtend::Linkage<double> l = lingxtend::linkage(m_, in[0], in[1]);
    if (l.status != Status::Ok) return {};
    const Point& c = l.apex_m;
    std::vector<Point> pts = {
        Point{{in[0] + m_.slider_length_m / 2, 0, m_.pivot_height_m}},
        Point{{c[0], 0, c[2] - m_.apex_height_m}},
    };
    Mat4<double> frames[5];
    lingxtend::dh_chain(m_).forward_all(Vec<double, 4>{{in[2], in[3], in[4], in[5]}}, frames);
    for (const Mat4<double>& f : frames)
      pts.push_back(Point{{c[0] + f.m[0][3], c[1] + f.m[1][3], c[2] + f.m[2][3]}});
    return pts;
  }

  IkAnswer inverse(const Point&, const JointVector*) const override {
    unsupported("inverse kinematics for a study");
  }
  std::optional<JointVector> joint_rates(const JointVector&, const Point&) const override {
    unsupported("joint rates for a study");
  }
  std::vector<double> drive_rates(const JointVector&, const JointVector&) const override {
    unsupported("drive rates for a study");
  }
  JointVector joint_efforts(const JointVector&, const Point&) const override {
    unsupported("joint efforts for a study");
  }
  std::vector<double> drive_efforts(const JointVector&, const JointVector&) const override {
    unsupported("drive efforts for a study");
  }
  motion::PathLimits<double> path_limits(double) const override {
    unsupported("path limits for a study");
  }
  CoreVerdict check_trajectory(const StudyTrajectory&) const override {
    unsupported("the trajectory check for a study");
  }

  const lingxtend::Model<double>& model() const { return m_; }

 private:
  std::string name_ = "lingxtend";
  lingxtend::Model<double> m_;
  LingxtendWorkspace workspace_;
  std::vector<JointInfo> joints_;
  std::vector<DriveInfo> drives_;
};

}  // namespace

std::unique_ptr<Arm> make_lingxtend_arm(const lingxtend::Model<double>& model) {
  return std::make_unique<LingxtendArm>(model);
}

const lingxtend::Model<double>* lingxtend_model_of(const Arm& arm) {
  const auto* a = dynamic_cast<const LingxtendArm*>(&arm);
  return a == nullptr ? nullptr : &a->model();
}

}  // namespace tendril::host::analysis
