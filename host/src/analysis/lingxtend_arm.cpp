// The LingXtend hybrid arm behind the analysis interface: its workspace; every number is the
// core's.
#include "tendril/host/analysis/lingxtend_arm.hpp"

#include <stdexcept>
#include <string>

#include "tendril/arms/lingxtend.hpp"

namespace tendril::host::analysis {

namespace {

// Sampled coordinates: slider 1, the pivot span s2 - s1, then theta1..theta4.
constexpr std::size_t k_sampled = 6;

lingxtend::Inputs<double> inputs_of(const JointVector& q) {
  return lingxtend::Inputs<double>{{q.at(0), q.at(1), q.at(2), q.at(3), q.at(4), q.at(5)}};
}

// s1 over its travel at the smallest span (the widest it gets), the span between the minimum
// gap and the straight-pose margin, each serial joint over its range. A sample whose s1 is
// beyond its travel for the drawn span puts slider 2 past the rail's end and is invalid. The
// map to the tip is redundant, so there is no volume density (docs/analysis.md).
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
      s.valid = true;
    }
  }

  bool has_volume_density() const override { return false; }
  bool has_section() const override { return false; }
  bool has_section_density() const override { return false; }
  std::string section_u_name() const override { return ""; }
  std::string section_v_name() const override { return ""; }
  std::string section_description() const override { return ""; }

 private:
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
      joints_.push_back({std::string(labels[i], 6), labels[i], true,
                         {m_.joint_rad[i].min, m_.joint_rad[i].max}, true});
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
