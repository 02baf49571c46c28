// The circle and square studies against independent answers: joint rates by fine central
// differences of the core's IK, the geometry of the XZ circle's far point, the power balance
// between the endpoint force and the drive axes, and the paper's setup (speed, period).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/host/analysis/tracking.hpp"
#include "tendril/host/analysis/worm3dof_arm.hpp"

namespace tendril::host::analysis {
namespace {

constexpr double k_deg = std::numbers::pi / 180;
const worm3dof::Model<double> k_model = worm3dof::default_model<double>();

const Arm& arm() {
  static const std::unique_ptr<Arm> a = make_worm3dof_arm(k_model);
  return *a;
}

// The paper's circle in closed form: centre (475, 0, 600) mm, radius 150 mm, 2 s a turn.
Vec3<double> circle_point(Plane plane, double t) {
  const double w = std::numbers::pi, r = 0.15, c = r * std::cos(w * t), s = r * std::sin(w * t);
  Vec3<double> p{{0.475, 0.0, 0.6}};
  if (plane == Plane::XY) p[0] += c, p[1] += s;
  if (plane == Plane::XZ) p[0] += c, p[2] += s;
  if (plane == Plane::YZ) p[1] += c, p[2] += s;
  return p;
}

TEST(AnalysisTracking, JointRatesAgreeWithFineDifferencesOfTheCoreIk) {
  for (Plane plane : {Plane::XY, Plane::YZ}) {
    SCOPED_TRACE(plane_name(plane));
    const StudyResult r = run_study(arm(), paper_circle(arm(), plane, 500));
    ASSERT_EQ(r.samples.size(), 500u);
    const double h = 1e-5;
    double worst = 0;
    for (const StudySample& s : r.samples) {
      ASSERT_TRUE(s.reached);
      EXPECT_NEAR(norm(s.p_m - circle_point(plane, s.t_s)), 0.0, 1e-12);
      const worm3dof::IkResult<double> a =
          worm3dof::inverse(k_model, circle_point(plane, s.t_s + h));
      const worm3dof::IkResult<double> b =
          worm3dof::inverse(k_model, circle_point(plane, s.t_s - h));
      ASSERT_EQ(a.status, Status::Ok);
      ASSERT_EQ(b.status, Status::Ok);
      for (usize j = 0; j < 4; ++j) {
        const double fd = (a.q[j] - b.q[j]) / (2 * h);
        worst = std::max(worst, std::fabs(s.qd_jinv[j] - fd));
      }
    }
    EXPECT_LT(worst, 1e-5);
    // The study's own differences over its 4 ms step agree to their O(h^2) error.
    EXPECT_LT(r.max_rate_difference, 5e-4);
    EXPECT_GT(r.max_rate_difference, 0);
  }
}

TEST(AnalysisTracking, CirclesRunAtThePapersSpeed) {
  const StudyResult r = run_study(arm(), paper_circle(arm(), Plane::XY, 500));
  EXPECT_NEAR(r.duration_s, 2.0, 1e-12);
  EXPECT_NEAR(r.step_s, 0.004, 1e-15);
  EXPECT_NEAR(r.peak_endpoint_speed_m_s, 2 * std::numbers::pi * 0.15 / 2, 1e-6);
  EXPECT_NEAR(r.path_length_m, 2 * std::numbers::pi * 0.15, 1e-12);
}

TEST(AnalysisTracking, XzCircleLeavesTheElbowRangeAndTheMotorSpeedAndSaysSo) {
  const StudyResult r = run_study(arm(), paper_circle(arm(), Plane::XZ, 500));
  EXPECT_FALSE(r.within_limits());
  EXPECT_FALSE(r.core.accepted);
  // Far point: the wrist circle (centre 300 mm out, 300 mm above the shoulder, radius 150 mm)
  // is farthest from the shoulder at d = 150 sqrt(8) + 150 mm; there
  // cos theta3 = (d^2 - L2^2 - L3^2) / (2 L2 L3).
  const double d = 0.15 * std::sqrt(8.0) + 0.15;
  const double theta3_far = -std::acos((d * d - 0.18) / 0.18);
  ASSERT_EQ(r.range_reports.size(), 1u);
  const RangeReport& b = r.range_reports[0];
  EXPECT_EQ(b.joint, 2u);  // theta3
  EXPECT_NEAR(b.bound, -35 * k_deg, 1e-12);
  EXPECT_NEAR(b.worst_value, theta3_far, 0.05 * k_deg);  // 500 samples come close
  EXPECT_GT(b.worst_value, b.bound);                     // kept, not clipped
  EXPECT_GT(b.samples, 10u);
  // The sample is still solved: its angles put the endpoint on the target.
  for (const StudySample& s : r.samples) {
    if (s.breaches.empty()) continue;
    const worm3dof::Endpoint<double> e =
        worm3dof::forward(k_model, worm3dof::Joints<double>{{s.q[0], s.q[1], s.q[2], s.q[3]}});
    EXPECT_NEAR(norm(e.p_m - s.p_m), 0.0, 1e-9);
  }
  // Shoulder (A2) and forearm (A3) both need about 1.886 rad/s, over the motors' 1.759.
  ASSERT_EQ(r.speed_reports.size(), 2u);
  for (const OverLimitReport& o : r.speed_reports) {
    EXPECT_TRUE(o.drive == 1 || o.drive == 2);
    EXPECT_NEAR(std::fabs(o.peak), 1.886, 0.002);
    EXPECT_NEAR(o.limit, worm3dof::max_axis_speed_rad_s(k_model), 1e-12);
  }
}

TEST(AnalysisTracking, XyAndYzCirclesStayInsideEveryLimit) {
  const StudyResult xy = run_study(arm(), paper_circle(arm(), Plane::XY, 500));
  const StudyResult yz = run_study(arm(), paper_circle(arm(), Plane::YZ, 500));
  EXPECT_TRUE(xy.within_limits());
  EXPECT_TRUE(yz.within_limits());
  EXPECT_TRUE(xy.core.accepted) << xy.core.sentence;
  EXPECT_TRUE(yz.core.accepted) << yz.core.sentence;
  // docs/motion.md: up to 1.577 rad/s (XY, shoulder) and 1.571 rad/s (YZ, forearm).
  EXPECT_NEAR(std::fabs(xy.peak_drive_rate[1].value), 1.577, 0.001);
  EXPECT_NEAR(std::fabs(yz.peak_drive_rate[2].value), 1.571, 0.001);
}

TEST(AnalysisTracking, DriveTorquesBalanceTheEndpointPower) {
  // Virtual work: the power the force delivers, f . v, equals tau . qd at the joints and
  // T . A' at the drive axes, whatever the posture.
  for (Plane plane : {Plane::XY, Plane::XZ, Plane::YZ}) {
    const StudyResult r = run_study(arm(), paper_circle(arm(), plane, 200));
    for (const StudySample& s : r.samples) {
      const double p_end = dot(r.spec.force_n, s.v_m_s);
      double p_joint = 0, p_axis = 0;
      for (usize j = 0; j < 4; ++j) p_joint += s.tau[j] * s.qd_jinv[j];
      for (usize a = 0; a < 3; ++a) p_axis += s.drive_effort[a] * s.drive_rate[a];
      EXPECT_NEAR(p_joint, p_end, 1e-9);
      EXPECT_NEAR(p_axis, p_end, 1e-9);
    }
  }
}

TEST(AnalysisTracking, ForceIsThePapersLoad) {
  const Point f = paper_force_n();
  EXPECT_DOUBLE_EQ(f[0], -9.80665);
  EXPECT_DOUBLE_EQ(f[1], 0.0);
  EXPECT_DOUBLE_EQ(f[2], 9.80665);
  // In the canonical posture: tau2 = -f_x (z - L1) + f_z R = 9.807 (0.3 + 0.475) N m.
  const JointVector tau = arm().joint_efforts(arm().canonical(), f);
  EXPECT_NEAR(tau[1], 9.80665 * 0.775, 1e-12);
  const std::vector<double> axes = arm().drive_efforts(arm().canonical(), tau);
  EXPECT_NEAR(axes[1], tau[1] - tau[2], 1e-12);
}

TEST(AnalysisTracking, SquareStopsAtItsCornersWithinTheLimits) {
  const StudyResult r = run_study(arm(), square_study(arm(), Plane::YZ, 0.2, 500));
  EXPECT_TRUE(r.within_limits());
  EXPECT_NEAR(r.path_length_m, 0.8, 1e-12);
  EXPECT_NEAR(norm(r.samples[0].p_m - Vec3<double>{{0.475, -0.1, 0.5}}), 0.0, 1e-12);
  EXPECT_NEAR(norm(r.samples[0].v_m_s), 0.0, 1e-6);
  EXPECT_NEAR(r.peak_endpoint_speed_m_s, 2 * std::numbers::pi * 0.15 / 2, 1e-6);
  EXPECT_LT(r.max_rate_difference, 2e-3);
  EXPECT_TRUE(r.core.accepted) << r.core.sentence;
}

TEST(AnalysisTracking, RefusesTooFewSamples) {
  EXPECT_THROW(run_study(arm(), paper_circle(arm(), Plane::XY, 7)), std::invalid_argument);
  EXPECT_THROW(square_study(arm(), Plane::YZ, -1, 100), std::invalid_argument);
  EXPECT_EQ(parse_plane("xz"), Plane::XZ);
  EXPECT_FALSE(parse_plane("zx").has_value());
}

}  // namespace
}  // namespace tendril::host::analysis
