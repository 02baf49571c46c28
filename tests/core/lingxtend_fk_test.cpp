// Forward kinematics and limits of the LingXtend arm: the linkage against eqs. 1-3, the tool
// frame against the DH chain and against Table I read as modified DH, the paper's matrices
// (6)-(9) as printed, the geometry the model's offsets were chosen for, and every limit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "lingxtend_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/kin/dh.hpp"

namespace tendril::lingxtend {
namespace {

Mat4<double> translation(const Vec3<double>& p) {
  Mat4<double> h = Mat4<double>::identity();
  for (int i = 0; i < 3; ++i) h(i, 3) = p[i];
  return h;
}

// Craig's modified DH: Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta_i) Trans_z(d_i).
Mat4<double> modified_dh(double alpha, double a, double theta, double d) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), ct = std::cos(theta),
               st = std::sin(theta);
  Mat4<double> h{};
  h(0, 0) = ct;
  h(0, 1) = -st;
  h(0, 3) = a;
  h(1, 0) = st * ca;
  h(1, 1) = ct * ca;
  h(1, 2) = -sa;
  h(1, 3) = -sa * d;
  h(2, 0) = st * sa;
  h(2, 1) = ct * sa;
  h(2, 2) = ca;
  h(2, 3) = ca * d;
  h(3, 3) = 1;
  return h;
}

TEST(LingxtendFk, LinkageFollowsEqs1To3) {
  const auto m = default_model<double>();
  const double a = 0.250, b = 0.300;  // the paper's joint variables: slider 1 and the gap
  const Linkage<double> l = linkage(m, a, a + m.slider_length_m + b);
  ASSERT_EQ(l.status, Status::Ok);
  const double e1 = m.apex_height_m, e2 = m.gear_distance_m, e3 = m.slider_length_m,
               e4 = m.apex_lateral_m, h = m.pivot_height_m, d1 = m.link_m;
  EXPECT_NEAR(l.gap_m, b, 1e-15);
  EXPECT_NEAR(l.apex_m[0], e3 / 2 + a + (b + e3 - e2) / 2, 1e-15);                        // (1)
  EXPECT_NEAR(l.apex_m[2], std::sqrt(d1 * d1 - std::pow((b + e3 - e2) / 2, 2)) + h + e1,  // (2)
              1e-15);
  EXPECT_NEAR(l.apex_m[1], e4, 1e-15);  // (3)
  EXPECT_NEAR(std::hypot(l.spread_m, l.rise_m), d1, 1e-15);
}

TEST(LingxtendFk, PoseEqualsTheDhChainOnC) {
  const auto m = default_model<double>();
  const auto chain = dh_chain(m);
  std::mt19937_64 rng(test::sweep_seed());
  for (int n = 0; n < 20000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    Mat4<double> h{};
    ASSERT_EQ(pose(m, q, h), Status::Ok);
    const Mat4<double> ref = translation(linkage(m, q[0], q[1]).apex_m) *
                             chain.forward(Vec4<double>{{q[2], q[3], q[4], q[5]}});
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(h(r, c), ref(r, c), 1e-14) << r << "," << c;
  }
}

// Table I (alpha_{i-1}, a_{i-1}, d_i) read as modified DH, as its column headings say, with
// theta3 counted from the horizontal (an offset of 90 degrees): the same tool frame.
TEST(LingxtendFk, TableIAsModifiedDhIsTheSameArm) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 1);
  for (int n = 0; n < 5000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    const Mat4<double> t = modified_dh(0, 0, q[2], 0) * modified_dh(0, m.d2_m, q[3], 0) *
                           modified_dh(deg(90), m.d3_m, q[4] + deg(90), 0) *
                           modified_dh(deg(90), 0, q[5], m.d4_m);
    Mat4<double> h{};
    ASSERT_EQ(pose(m, q, h), Status::Ok);
    const Vec3<double> c = linkage(m, q[0], q[1]).apex_m;
    for (int r = 0; r < 3; ++r) {
      ASSERT_NEAR(t(r, 3) + c[r], h(r, 3), 1e-14) << "tool tip";
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(t(r, k), h(r, k), 1e-14) << "tool frame";
    }
  }
}

// Eqs. (6)-(9) as printed put Table I's rows into the classic transform (5) without shifting
// a and alpha by one row: joints 1 and 2 become coaxial and the tool lies on joint 3's axis, so
// theta4 moves nothing and theta1, theta2 act only through their sum. Not a 4-DOF chain.
TEST(LingxtendFk, ThePapersMatricesAsPrintedAreDegenerate) {
  const auto m = default_model<double>();
  const kin::DhChain<double, 4> printed{
      {{0, 0, 0, 0}, {m.d2_m, 0, 0, 0}, {m.d3_m, deg(90), 0, 0}, {0, deg(90), m.d4_m, 0}}};
  const Vec4<double> q{{0.3, -0.5, 0.7, 0.2}};
  const Vec4<double> q_sum{{-0.2, 0.0, 0.7, 0.2}};   // same theta1 + theta2
  const Vec4<double> q_roll{{0.3, -0.5, 0.7, 1.4}};  // other theta4
  const Mat4<double> a = printed.forward(q), b = printed.forward(q_sum),
                     c = printed.forward(q_roll);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(a(r, 3), b(r, 3), 1e-15);
    EXPECT_NEAR(a(r, 3), c(r, 3), 1e-15);
  }
}

TEST(LingxtendFk, ForwardGivesTheToolAxisAngles) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  for (int n = 0; n < 20000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    const Endpoint<double> e = forward(m, q);
    Mat4<double> h{};
    ASSERT_EQ(e.status, Status::Ok);
    ASSERT_EQ(pose(m, q, h), Status::Ok);
    for (int r = 0; r < 3; ++r) ASSERT_NEAR(e.p_m[r], h(r, 3), 1e-15);
    // Tool axis: heading psi, elevation theta3.
    ASSERT_NEAR(h(2, 2), std::sin(e.pitch_rad), 1e-15);
    ASSERT_NEAR(std::atan2(h(1, 2), h(0, 2)), e.heading_rad, 1e-9);
    ASSERT_NEAR(e.heading_rad, std::remainder(q[2] + q[3], 2 * M_PI), 1e-12);
    // Orthonormal, right-handed.
    const Mat4<double> rrt = h * transpose(h);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(rrt(r, c) - h(r, 3) * h(c, 3), r == c ? 1.0 : 0.0, 1e-14);
    const double det = h(0, 0) * (h(1, 1) * h(2, 2) - h(1, 2) * h(2, 1)) -
                       h(0, 1) * (h(1, 0) * h(2, 2) - h(1, 2) * h(2, 0)) +
                       h(0, 2) * (h(1, 0) * h(2, 1) - h(1, 1) * h(2, 0));
    ASSERT_NEAR(det, 1.0, 1e-14);
  }
}

TEST(LingxtendFk, StretchedLevelPose) {
  const auto m = default_model<double>();
  const Inputs<double> q{{0.1, 0.1 + min_span(m), 0, 0, 0, 0}};
  const Endpoint<double> e = forward(m, q);
  ASSERT_EQ(e.status, Status::Ok);
  EXPECT_NEAR(e.p_m[0] - e.apex_m[0], m.d2_m + m.d3_m + m.d4_m, 1e-15);
  EXPECT_NEAR(e.p_m[1], m.apex_lateral_m, 1e-15);
  EXPECT_NEAR(e.p_m[2], apex_height_range(m).max, 1e-15);
  const Inputs<double> up{{0.1, 0.1 + min_span(m), 0, 0, deg(90), 0}};
  EXPECT_NEAR(forward(m, up).p_m[2] - e.p_m[2], m.d4_m, 1e-15);
  EXPECT_NEAR(forward(m, up).p_m[0] - e.apex_m[0], m.d2_m + m.d3_m, 1e-15);
}

// The figures the offsets were chosen to meet (docs/kinematics.md).
TEST(LingxtendFk, ModelMeetsThePapersGeometry) {
  const auto m = default_model<double>();
  EXPECT_NEAR(slider1_travel(m, min_span(m)).max, 0.800, 1e-12);  // the sweep's 0..800 mm
  EXPECT_NEAR(max_horizontal_radius(m), 0.574, 1e-12);            // Tables II, III
  EXPECT_NEAR(m.d2_m + m.d3_m, 0.305, 1e-12);                     // Fig. 10a
  const Range<double> z = apex_height_range(m);
  EXPECT_NEAR(z.max - z.min, 0.269, 0.05e-3);  // Fig. 10a: 268.97 mm
  // The tool tip's vertical range, pitch -90..90 deg: 505 mm against Table III's 500.
  EXPECT_NEAR(z.max - z.min + 2 * m.d4_m, 0.505, 0.05e-3);
  // The lowest apex keeps the links 17.2 degrees above flat; the highest is 78.6 degrees up.
  const Range<double> e = link_elevation_range(m);
  EXPECT_NEAR(e.min, deg(17.2), 1e-12);
  EXPECT_NEAR(e.max, std::acos((min_span(m) - m.gear_distance_m) / 2 / m.link_m), 1e-12);
}

TEST(LingxtendFk, EveryLimitIsNamed) {
  const auto m = default_model<double>();
  const double s2_max = m.rail_length_m - m.slider_length_m;
  auto check = [&](Inputs<double> q, Constraint c, int input) {
    const LimitViolation<double> v = check_limits(m, q);
    EXPECT_TRUE(v.violated);
    EXPECT_EQ(v.constraint, c) << constraint_name(v.constraint);
    EXPECT_EQ(v.input, input);
    EXPECT_TRUE(v.value < v.min || v.value > v.max) << v.value << " in " << v.min << ".." << v.max;
    return v;
  };
  check(Inputs<double>{{-0.01, 0.3, 0, 0, 0, 0}}, Constraint::RailStart, 1);
  check(Inputs<double>{{0.6, s2_max + 0.001, 0, 0, 0, 0}}, Constraint::RailEnd, 2);
  const auto gap = check(Inputs<double>{{0.3, 0.3 + m.slider_length_m + 0.010, 0, 0, 0, 0}},
                         Constraint::SliderGap, 0);
  EXPECT_NEAR(gap.value, 0.010, 1e-15);
  EXPECT_NEAR(gap.min, m.min_gap_m, 1e-15);
  const auto flat =
      check(Inputs<double>{{0.0, max_span(m) + 0.005, 0, 0, 0, 0}}, Constraint::LinkageMargin, 0);
  EXPECT_LT(flat.value, deg(17.2));
  EXPECT_NEAR(flat.min, deg(17.2), 1e-12);
  check(Inputs<double>{{0.0, m.gear_distance_m + 2 * m.link_m + 0.01, 0, 0, 0, 0}},
        Constraint::Reach, 0);
  const double span = 0.4;
  for (int i = 0; i < 3; ++i) {  // theta4's range is a full turn
    Inputs<double> q{{0.2, 0.2 + span, 0, 0, 0, 0}};
    q[2 + i] = m.joint_rad[i].max + 0.01;
    const auto v = check(q, Constraint::JointRange, 3 + i);
    EXPECT_NEAR(v.max, m.joint_rad[i].max, 1e-15);
  }
  EXPECT_FALSE(check_limits(m, Inputs<double>{{0.2, 0.2 + span, 0, 0, 0, 0}}).violated);
}

TEST(LingxtendFk, ValuesOnALimitAreClampedOntoIt) {
  const auto m = default_model<double>();
  Inputs<double> q{{-1e-15, 0.5, m.joint_rad[0].max + 1e-15, 0, m.joint_rad[2].min - 1e-15, 0}};
  EXPECT_FALSE(enforce_limits(m, q).violated);
  EXPECT_EQ(q[0], 0.0);
  EXPECT_EQ(q[2], m.joint_rad[0].max);
  EXPECT_EQ(q[4], m.joint_rad[2].min);
}

TEST(LingxtendFk, LinksThatCannotCloseAndNaN) {
  const auto m = default_model<double>();
  EXPECT_EQ(forward(m, Inputs<double>{{0.0, 1.0, 0, 0, 0, 0}}).status, Status::OutOfReach);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(forward(m, Inputs<double>{{0.1, 0.5, nan, 0, 0, 0}}).status, Status::InvalidArgument);
  Mat4<double> h{};
  EXPECT_EQ(pose(m, Inputs<double>{{0.0, 1.0, 0, 0, 0, 0}}, h), Status::OutOfReach);
}

TEST(LingxtendFk, FloatAgreesWithDouble) {
  const auto md = default_model<double>();
  const auto mf = default_model<float>();
  std::mt19937_64 rng(test::sweep_seed() + 3);
  for (int n = 0; n < 20000; ++n) {
    const Inputs<double> q = random_inputs(md, rng);
    Inputs<float> qf{};
    for (int i = 0; i < 6; ++i) qf[i] = static_cast<float>(q[i]);
    const Endpoint<double> e = forward(md, q);
    const Endpoint<float> ef = forward(mf, qf);
    ASSERT_EQ(ef.status, Status::Ok);
    for (int r = 0; r < 3; ++r) ASSERT_NEAR(ef.p_m[r], e.p_m[r], 2e-6);
  }
}

}  // namespace
}  // namespace tendril::lingxtend
