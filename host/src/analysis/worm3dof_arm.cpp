// The worm-drive arm behind the analysis interface: every number is the core's.
#include "tendril/host/analysis/worm3dof_arm.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_trajectory.hpp"

namespace tendril::host::analysis {

namespace {

constexpr double k_deg_per_rad = 180.0 / std::numbers::pi;
// The core's trajectory check samples at this step (its documented default).
constexpr double k_check_step_s = 1e-3;

// The same model in another scalar type (the core is a template on it).
template <typename To, typename From>
worm3dof::Model<To> cast_model(const worm3dof::Model<From>& m) {
  auto c = [](From v) { return static_cast<To>(v); };
  worm3dof::Model<To> r{};
  r.l1_m = c(m.l1_m);
  r.l2_m = c(m.l2_m);
  r.l3_m = c(m.l3_m);
  r.l4_m = c(m.l4_m);
  r.theta_end_rad = c(m.theta_end_rad);
  for (usize i = 0; i < 3; ++i) {
    r.joint_rad[i] = {c(m.joint_rad[i].min), c(m.joint_rad[i].max)};
    r.canonical_rad[i] = c(m.canonical_rad[i]);
  }
  r.drive = {c(m.drive.supply_v),
             c(m.drive.max_current_a),
             c(m.drive.gearmotor_no_load_speed_rad_s),
             c(m.drive.gearmotor_rated_torque_nm),
             c(m.drive.worm_ratio),
             c(m.drive.motor_pulley_teeth),
             c(m.drive.joint_pulley_teeth),
             c(m.drive.encoder_pulses_per_motor_rev),
             c(m.drive.encoder_edges_per_pulse)};
  r.motion = {c(m.motion.axis_accel_rad_s2), c(m.motion.axis_jerk_rad_s3),
              c(m.motion.path_accel_m_s2), c(m.motion.path_jerk_m_s3),
              c(m.motion.reduced_speed_m_s)};
  return r;
}

// The model with its joint ranges opened to a full turn, so that the core's IK returns the
// geometric solution of a target the real ranges refuse; it is then checked against them.
worm3dof::Model<double> without_ranges(const worm3dof::Model<double>& m) {
  worm3dof::Model<double> w = m;
  for (usize i = 0; i < 3; ++i) w.joint_rad[i] = {-std::numbers::pi, std::numbers::pi};
  return w;
}

std::string deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", rad * k_deg_per_rad);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

worm3dof::Joints<double> joints_of(const JointVector& q) {
  return worm3dof::Joints<double>{{q.at(0), q.at(1), q.at(2), q.at(3)}};
}

JointVector vector_of(const worm3dof::Joints<double>& q) {
  return {q[0], q[1], q[2], q[3]};
}

// theta1..theta3 sampled over their ranges; the map is one-to-one (docs/analysis.md: elbow
// down is the only branch in theta3's range, and the front and back reach lie on either side
// of the plane x = 0), so |det J| is its volume density.
class Worm3dofWorkspace final : public WorkspaceModel {
 public:
  explicit Worm3dofWorkspace(const worm3dof::Model<double>& m)
      : m_(m),
        mf_(cast_model<float>(m)),
        inv_dtheta1_(1.0 / (m.joint_rad[0].max - m.joint_rad[0].min)) {}

  std::vector<Interval> sample_box() const override {
    std::vector<Interval> box;
    for (usize i = 0; i < 3; ++i) box.push_back({m_.joint_rad[i].min, m_.joint_rad[i].max});
    return box;
  }
  std::vector<std::string> sample_names() const override { return {"theta1", "theta2", "theta3"}; }

  void evaluate(const double* q, std::size_t n, WorkspaceSample* out) const override {
    const float inv_dtheta1 = static_cast<float>(inv_dtheta1_);
    for (std::size_t i = 0; i < n; ++i, q += 3) {
      const worm3dof::Joints<float> j = worm3dof::complete(
          mf_, static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]));
      const worm3dof::Endpoint<float> e = worm3dof::forward(mf_, j);
      const float r = worm3dof::planar_radius(mf_, j);
      const float det = std::fabs(worm3dof::jacobian_determinant(mf_, j));
      WorkspaceSample& s = out[i];
      s.x_m = e.p_m[0];
      s.y_m = e.p_m[1];
      s.z_m = e.p_m[2];
      s.volume_weight = det;
      s.section_u_m = r;
      s.section_v_m = e.p_m[2];
      // |det J| = |R| |d(R, z)/d(theta2, theta3)|: the planar map's density, per unit of theta1.
      s.section_weight = r != 0 ? det / std::fabs(r) * inv_dtheta1 : 0.0f;
      s.valid = true;
    }
  }

  bool has_volume_density() const override { return true; }
  bool has_section() const override { return true; }
  bool has_section_density() const override { return true; }
  std::string section_u_name() const override { return "R_mm"; }
  std::string section_v_name() const override { return "z_mm"; }
  std::string section_description() const override {
    return "the arm's vertical plane: R is the endpoint's signed horizontal distance from the "
           "base axis (negative when it leans back over the base), z its height";
  }

 private:
  worm3dof::Model<double> m_;
  worm3dof::Model<float> mf_;
  double inv_dtheta1_;
};

class Worm3dofArm final : public Arm {
 public:
  explicit Worm3dofArm(const worm3dof::Model<double>& m)
      : m_(m), open_(without_ranges(m)), workspace_(m) {
    const char* labels[4] = {"theta1 (J1, base)", "theta2 (J2, shoulder)", "theta3 (J3, elbow)",
                             "theta4 (passive end link)"};
    for (usize i = 0; i < 4; ++i) {
      const worm3dof::Range<double> r = worm3dof::joint_range(m_, i);
      joints_.push_back({std::string(labels[i], 6), labels[i], true, {r.min, r.max}, i < 3});
    }
    const char* axes[3] = {"A1 (base)", "A2 (upper arm)", "A3 (forearm)"};
    for (usize i = 0; i < 3; ++i)
      drives_.push_back({std::string(axes[i], 2), axes[i], true, worm3dof::max_axis_speed_rad_s(m_),
                         worm3dof::max_axis_torque_nm(m_)});
  }

  const std::string& name() const override { return name_; }
  const std::vector<JointInfo>& joints() const override { return joints_; }
  const std::vector<DriveInfo>& drives() const override { return drives_; }
  JointVector canonical() const override {
    return vector_of(
        worm3dof::complete(m_, m_.canonical_rad[0], m_.canonical_rad[1], m_.canonical_rad[2]));
  }
  const WorkspaceModel& workspace() const override { return workspace_; }

  std::vector<Point> skeleton(const JointVector& q) const override {
    Mat4<double> frames[5];
    worm3dof::dh_chain(m_).forward_all(joints_of(q), frames);
    std::vector<Point> pts;
    for (const Mat4<double>& f : frames) pts.push_back(Point{{f.m[0][3], f.m[1][3], f.m[2][3]}});
    return pts;
  }

  IkAnswer inverse(const Point& p_m, const JointVector* previous) const override {
    worm3dof::IkOptions<double> opt = worm3dof::default_ik_options<double>();
    if (previous != nullptr) opt.theta1_on_axis_rad = previous->at(0);
    IkAnswer a;
    const worm3dof::IkResult<double> r = worm3dof::inverse(m_, p_m, opt);
    if (r.status == Status::Ok) {
      a.reached = true;
      a.q = vector_of(r.q);
      return a;
    }
    if (r.status != Status::JointLimit) {
      a.why = r.status == Status::OutOfReach
                  ? "no link configuration reaches it: the wrist would be " +
                        fixed(r.wrist_distance_m * 1e3, 3) + " mm from the shoulder, outside [" +
                        fixed(r.reach_min_m * 1e3, 3) + ", " + fixed(r.reach_max_m * 1e3, 3) +
                        "] mm"
                  : std::string("the target is not a finite point");
      return a;
    }
    // Reachable only outside the ranges: of every geometric solution, the one whose joints
    // pass their ranges by the least, reported with each breach.
    worm3dof::IkResult<double> all[4];
    const usize n = worm3dof::inverse_all(open_, p_m, all, opt.theta1_on_axis_rad);
    double best = INFINITY;
    for (usize k = 0; k < n; ++k) {
      const std::vector<LimitBreach> b = breaches(all[k].q);
      double size = 0;
      for (const LimitBreach& x : b) size += std::fabs(x.value - x.bound);
      if (size < best) {
        best = size;
        a.reached = true;
        a.q = vector_of(all[k].q);
        a.breaches = b;
      }
    }
    if (!a.reached) a.why = "no solution within a full turn of every joint";
    return a;
  }

  std::optional<JointVector> joint_rates(const JointVector& q, const Point& v_m_s) const override {
    worm3dof::Joints<double> qd{};
    if (worm3dof::joint_velocities(m_, joints_of(q), v_m_s, 0.0, qd) != Status::Ok)
      return std::nullopt;
    return vector_of(qd);
  }

  std::vector<double> drive_rates(const JointVector&, const JointVector& qd) const override {
    const Vec3<double> a = worm3dof::axis_rates(joints_of(qd));
    return {a[0], a[1], a[2]};
  }

  JointVector joint_efforts(const JointVector& q, const Point& f_n) const override {
    return vector_of(worm3dof::joint_torques(m_, joints_of(q), f_n));
  }

  std::vector<double> drive_efforts(const JointVector&, const JointVector& tau) const override {
    const Vec3<double> t = worm3dof::axis_torques(joints_of(tau));
    return {t[0], t[1], t[2]};
  }

  motion::PathLimits<double> path_limits(double speed_m_s) const override {
    return {speed_m_s, m_.motion.path_accel_m_s2, m_.motion.path_jerk_m_s3};
  }

  CoreVerdict check_trajectory(const StudyTrajectory& trajectory) const override {
    const worm3dof::TrajectoryCheck<double> c =
        worm3dof::check(m_, trajectory, worm3dof::axis_motion_limits(m_), k_check_step_s);
    const std::string at = "at t = " + fixed(c.time_s, 3) + " s";
    if (c.status == Status::Ok)
      return {true, "accepted: the drive axes come within " + fixed(100.0 * c.peak_ratio, 1) +
                        "% of their speed, acceleration and jerk limits"};
    if (c.quantity == worm3dof::Quantity::Position) {
      if (c.status == Status::JointLimit)
        return {false, "refused " + at + ": joint " + std::to_string(c.index) + " = " +
                           deg(c.value) + " deg passes its limit " + deg(c.limit) + " deg"};
      return {false, "refused " + at + ": " + status_name(c.status)};
    }
    const char* what[4] = {"", "speed", "acceleration", "jerk"};
    const char* unit[4] = {"", "rad/s", "rad/s^2", "rad/s^3"};
    const usize q = static_cast<usize>(c.quantity);
    return {false, "refused " + at + ": drive axis A" + std::to_string(c.index) + " " + what[q] +
                       " " + fixed(std::fabs(c.value), 3) + " " + unit[q] + " is over its limit " +
                       fixed(c.limit, 3) + " " + unit[q]};
  }

 private:
  std::vector<LimitBreach> breaches(const worm3dof::Joints<double>& q) const {
    std::vector<LimitBreach> b;
    const double tol = worm3dof::limit_tolerance<double>();
    for (usize i = 0; i < 4; ++i) {
      const worm3dof::Range<double> r = worm3dof::joint_range(m_, i);
      if (q[i] < r.min - tol) b.push_back({i, q[i], r.min});
      if (q[i] > r.max + tol) b.push_back({i, q[i], r.max});
    }
    return b;
  }

  std::string name_ = "worm3dof";
  worm3dof::Model<double> m_;
  worm3dof::Model<double> open_;
  Worm3dofWorkspace workspace_;
  std::vector<JointInfo> joints_;
  std::vector<DriveInfo> drives_;
};

}  // namespace

std::unique_ptr<Arm> make_worm3dof_arm(const worm3dof::Model<double>& model) {
  return std::make_unique<Worm3dofArm>(model);
}

}  // namespace tendril::host::analysis
