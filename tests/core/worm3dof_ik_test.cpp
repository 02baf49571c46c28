// Inverse kinematics of the worm-drive arm: round trips over the joint ranges, both elbow
// branches, the back-reach solution, and every failure code.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "support/sweep.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "worm3dof_testing.hpp"

namespace tendril::worm3dof {
namespace {

using test::deg;

template <typename T>
bool inside_ranges(const Model<T>& m, const Joints<T>& q) {
  for (usize i = 0; i < 4; ++i) {
    const Range<T> r = joint_range(m, i);
    if (!(q[i] >= r.min && q[i] <= r.max)) return false;
  }
  return true;
}

TEST(Worm3dofIk, CanonicalTargetGivesCanonicalPosture) {
  const auto m = default_model<double>();
  const IkResult<double> r = inverse(m, Vec3<double>{{0.475, 0.0, 0.600}});
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_NEAR(r.q[0], 0.0, 1e-12);
  EXPECT_NEAR(r.q[1], deg<double>(90), 1e-12);
  EXPECT_NEAR(r.q[2], deg<double>(-90), 1e-12);
  EXPECT_NEAR(r.q[3], 0.0, 1e-12);
  EXPECT_EQ(r.reach, Reach::Front);
  EXPECT_EQ(r.elbow, Elbow::Down);
}

// The paper's pseudocode (section 7.8), transcribed, as a reference where it applies: the
// front, elbow-down solution with theta_end = 0.
bool paper_ik(double x, double y, double z, double q[4]) {
  const double l1 = 0.3, l2 = 0.3, l3 = 0.3, l4 = 0.175;
  q[0] = std::atan2(y, x);
  const double xp2 = std::sqrt(x * x + y * y) - l4;
  const double yp2 = z - l1;
  const double c3 = (xp2 * xp2 + yp2 * yp2 - l2 * l2 - l3 * l3) / (2 * l2 * l3);
  if (1 - c3 * c3 < 0) return false;
  const double s3 = std::sqrt(1 - c3 * c3);
  q[2] = -std::atan2(s3, c3);
  // k2 = -L3 s3 is L3 sin(theta3) on this negative branch.
  const double k1 = l2 + l3 * c3, k2 = -l3 * s3;
  q[1] = std::atan2(yp2, xp2) - std::atan2(k2, k1);
  q[3] = 0 - q[1] - q[2];
  return true;
}

TEST(Worm3dofIk, AgreesWithThePaperPseudocodeWhereItApplies) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed());
  int compared = 0;
  for (int n = 0; n < 20000; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    if (planar_radius(m, q) < 1e-3) continue;  // the pseudocode has no back-reach solution
    const Vec3<double> p = forward(m, q).p_m;
    double ref[4];
    ASSERT_TRUE(paper_ik(p[0], p[1], p[2], ref));
    const IkResult<double> r = inverse(m, p);
    ASSERT_EQ(r.status, Status::Ok);
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(r.q[i], ref[i], 1e-9) << "joint " << i + 1;
    ++compared;
  }
  EXPECT_GT(compared, 10000);
}

template <typename T>
void round_trip_sweep(double tol_m) {
  const auto m = default_model<T>();
  const long count = test::sweep_count(100000);
  std::mt19937_64 rng(test::sweep_seed());
  long back = 0;
  for (long n = 0; n < count; ++n) {
    const Joints<T> q = test::random_joints(m, rng);
    const Vec3<T> p = forward(m, q).p_m;
    const IkResult<T> r = inverse(m, p);
    ASSERT_EQ(r.status, Status::Ok) << "sample " << n << " q = " << q[0] << ", " << q[1] << ", "
                                    << q[2] << " (" << status_name(r.status) << ")";
    ASSERT_TRUE(inside_ranges(m, r.q)) << "sample " << n;
    const Vec3<T> p2 = forward(m, r.q).p_m;
    ASSERT_LE(test::distance(p, p2), tol_m) << "sample " << n;
    if (r.reach == Reach::Back) ++back;
  }
  // A share of the joint box leans back over the base axis: the paper's solver misses those.
  EXPECT_GT(back, 0);
}

TEST(Worm3dofIk, RoundTripSweepDouble) { round_trip_sweep<double>(1e-9); }
TEST(Worm3dofIk, RoundTripSweepFloat) { round_trip_sweep<float>(1e-4); }

TEST(Worm3dofIk, RecoversTheSameJointsAwayFromTheAxis) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 1);
  for (int n = 0; n < 50000; ++n) {
    const Joints<double> q = test::random_joints(m, rng);
    if (std::fabs(planar_radius(m, q)) < 1e-3) continue;
    const IkResult<double> r = inverse(m, forward(m, q).p_m);
    ASSERT_EQ(r.status, Status::Ok);
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(r.q[i], q[i], 1e-8) << "sample " << n << " joint " << i;
  }
}

TEST(Worm3dofIk, BackReachSolutionLeansOverTheBase) {
  const auto m = default_model<double>();
  const Joints<double> q = complete(m, deg<double>(10), deg<double>(145), deg<double>(-35));
  ASSERT_LT(planar_radius(m, q), 0.0);
  const Vec3<double> p = forward(m, q).p_m;
  const IkResult<double> r = inverse(m, p);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.reach, Reach::Back);
  EXPECT_NEAR(r.q[0], q[0], 1e-12);
  EXPECT_NEAR(r.q[1], q[1], 1e-12);
  EXPECT_NEAR(r.q[2], q[2], 1e-12);

  IkOptions<double> front_only = default_ik_options<double>();
  front_only.allow_back = false;
  const IkResult<double> f = inverse(m, p, front_only);
  EXPECT_EQ(f.status, Status::JointLimit);
  EXPECT_EQ(f.limit.joint, 1);  // the front solution would turn the base by 180 degrees
}

TEST(Worm3dofIk, ElbowUpIsOutsideJoint3Range) {
  const auto m = default_model<double>();
  IkOptions<double> up = default_ik_options<double>();
  up.elbow = Elbow::Up;
  // Wrist 500 mm straight above the shoulder: elbow down is theta2 = 123.6, theta3 = -67.1;
  // elbow up mirrors it to theta2 = 56.4 (in range) and theta3 = +67.1 (not).
  const Vec3<double> p{{0.175, 0.0, 0.800}};
  ASSERT_EQ(inverse(m, p).status, Status::Ok);
  const IkResult<double> r = inverse(m, p, up);
  ASSERT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.limit.joint, 3);
  EXPECT_NEAR(r.limit.value_rad, std::acos((0.25 - 0.18) / 0.18), 1e-12);
  EXPECT_NEAR(r.limit.min_rad, deg<double>(-145), 1e-12);
  EXPECT_NEAR(r.limit.max_rad, deg<double>(-35), 1e-12);
}

TEST(Worm3dofIk, ElbowUpSolutionIsGeometricallyRight) {
  // Widen joint 3's range so that the elbow-up branch is allowed, and check it reaches.
  auto m = default_model<double>();
  m.joint_rad[2] = {deg<double>(-179), deg<double>(179)};
  m.joint_rad[1] = {deg<double>(-179), deg<double>(179)};
  IkOptions<double> up = default_ik_options<double>();
  up.elbow = Elbow::Up;
  const Vec3<double> p{{0.5, 0.1, 0.4}};
  const IkResult<double> r = inverse(m, p, up);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_GT(r.q[2], 0.0);
  EXPECT_LE(test::distance(forward(m, r.q).p_m, p), 1e-12);
}

TEST(Worm3dofIk, FarTargetIsOutOfReach) {
  const auto m = default_model<double>();
  const IkResult<double> r = inverse(m, Vec3<double>{{1.5, 0.0, 0.3}});
  ASSERT_EQ(r.status, Status::OutOfReach);
  EXPECT_GT(r.wrist_distance_m, r.reach_max_m);
  EXPECT_NEAR(r.reach_max_m, 0.6, 1e-15);
  EXPECT_NEAR(r.reach_min_m, 0.0, 1e-15);
}

TEST(Worm3dofIk, ReachableTargetBeyondBaseRangeNamesJoint1) {
  const auto m = default_model<double>();
  const double a = deg<double>(60);
  const IkResult<double> r = inverse(m, Vec3<double>{{0.475 * std::cos(a), 0.475 * std::sin(a), 0.6}});
  ASSERT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.limit.joint, 1);
  EXPECT_NEAR(r.limit.value_rad, a, 1e-12);
  EXPECT_NEAR(r.limit.max_rad, deg<double>(45), 1e-12);
}

TEST(Worm3dofIk, LowTargetNamesTheShoulderOrElbowLimit) {
  const auto m = default_model<double>();
  // Just above the base plane near the base: reachable by the links, not within the ranges.
  const IkResult<double> r = inverse(m, Vec3<double>{{0.30, 0.0, 0.05}});
  ASSERT_EQ(r.status, Status::JointLimit);
  EXPECT_GE(r.limit.joint, 2);
  EXPECT_TRUE(r.limit.value_rad < r.limit.min_rad || r.limit.value_rad > r.limit.max_rad);
}

TEST(Worm3dofIk, NonFiniteTargetIsInvalid) {
  const auto m = default_model<double>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(inverse(m, Vec3<double>{{nan, 0.0, 0.6}}).status, Status::InvalidArgument);
  EXPECT_EQ(inverse(m, Vec3<double>{{0.4, inf, 0.6}}).status, Status::InvalidArgument);
  IkResult<double> all[4];
  EXPECT_EQ(inverse_all(m, Vec3<double>{{0.4, 0.0, nan}}, all), 0u);
}

TEST(Worm3dofIk, TargetOnTheBaseAxisUsesTheGivenTheta1) {
  const auto m = default_model<double>();
  // theta2 = 140, theta3 chosen so that the planar radius is zero (-60.5 degrees).
  const double t2 = deg<double>(140);
  // R = L2 c2 + L3 c23 + L4 = 0  =>  c23 = -(L2 c2 + L4) / L3
  const double t23 = std::acos(-(m.l2_m * std::cos(t2) + m.l4_m) / m.l3_m);
  const Joints<double> q = complete(m, 0.0, t2, t23 - t2);
  ASSERT_NEAR(planar_radius(m, q), 0.0, 1e-12);
  Vec3<double> p = forward(m, q).p_m;
  p[0] = 0.0;
  p[1] = 0.0;
  IkOptions<double> opt = default_ik_options<double>();
  opt.theta1_on_axis_rad = deg<double>(20);
  const IkResult<double> r = inverse(m, p, opt);
  ASSERT_EQ(r.status, Status::Ok);
  EXPECT_NEAR(r.q[0], deg<double>(20), 1e-12);
  EXPECT_LE(test::distance(forward(m, r.q).p_m, p), 1e-9);
}

// Whatever the target, a returned Ok is inside every range and reaches it; a failure says why.
TEST(Worm3dofIk, NeverReturnsAnglesOutsideTheRanges) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  std::uniform_real_distribution<double> xy(-1.2, 1.2), z(-0.6, 1.5);
  long ok = 0, reach = 0, limit = 0;
  for (long n = 0; n < test::sweep_count(100000); ++n) {
    const Vec3<double> p{{xy(rng), xy(rng), z(rng)}};
    const IkResult<double> r = inverse(m, p);
    switch (r.status) {
      case Status::Ok:
        ++ok;
        ASSERT_TRUE(inside_ranges(m, r.q));
        ASSERT_LE(test::distance(forward(m, r.q).p_m, p), 1e-9);
        break;
      case Status::OutOfReach:
        ++reach;
        ASSERT_TRUE(r.wrist_distance_m > r.reach_max_m || r.wrist_distance_m < r.reach_min_m);
        break;
      case Status::JointLimit:
        ++limit;
        ASSERT_GE(r.limit.joint, 1);
        ASSERT_LE(r.limit.joint, 4);
        ASSERT_TRUE(r.limit.value_rad < r.limit.min_rad || r.limit.value_rad > r.limit.max_rad);
        break;
      default:
        FAIL() << "unexpected status " << status_name(r.status);
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_GT(reach, 0);
  EXPECT_GT(limit, 0);
}

TEST(Worm3dofIk, InverseAllListsEverySolutionInRange) {
  auto m = default_model<double>();
  m.joint_rad[2] = {deg<double>(-179), deg<double>(179)};
  m.joint_rad[1] = {deg<double>(-179), deg<double>(179)};
  m.joint_rad[0] = {deg<double>(-179), deg<double>(179)};
  const Vec3<double> p{{0.2, 0.05, 0.5}};
  IkResult<double> all[4];
  const usize n = inverse_all(m, p, all);
  EXPECT_EQ(n, 4u);  // front/back x elbow down/up, once every range is wide
  for (usize i = 0; i < n; ++i) EXPECT_LE(test::distance(forward(m, all[i].q).p_m, p), 1e-12);

  const auto paper = default_model<double>();
  EXPECT_EQ(inverse_all(paper, Vec3<double>{{0.475, 0.0, 0.6}}, all), 1u);
}

}  // namespace
}  // namespace tendril::worm3dof
