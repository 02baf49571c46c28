// Cartesian paths and their timing: lengths, points, the papers' circles, squares and the
// LingXtend line of ten points; S-curve and constant-speed timing sampled by time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tendril/motion/cartesian_trajectory.hpp"
#include "tendril/motion/path.hpp"
#include "tendril/motion/rest_to_rest.hpp"
#include "tendril/motion/scurve.hpp"

namespace tendril::motion {
namespace {

using P = Path<double, 16>;
const Vec3<double> k_x{{1, 0, 0}}, k_y{{0, 1, 0}}, k_z{{0, 0, 1}};

TEST(RestToRest, EqualsTheGeneralSolver) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> lim(-1, 1), d(-5, 5);
  for (int n = 0; n < 100000; ++n) {
    const AxisLimits<double> l{std::pow(10, lim(rng)), std::pow(10, lim(rng)), std::pow(10, lim(rng))};
    const double dp = d(rng);
    AxisProfile<double> a;
    rest_to_rest(1.0, dp, l, a);
    const AxisResult<double> b = time_optimal(AxisInput<double>{{1.0, 0, 0}, 1.0 + dp, 0, l});
    ASSERT_EQ(b.status, Status::Ok);
    ASSERT_NEAR(a.duration, b.profile.duration, 1e-9 * (1 + b.profile.duration)) << n;
    ASSERT_NEAR(a.knot[7].p, 1.0 + dp, 1e-10) << n;
    ASSERT_NEAR(a.knot[7].v, 0.0, 1e-10) << n;
    double vm, am;
    a.extremes(vm, am);
    ASSERT_LE(vm, l.v_max * (1 + 1e-12));
    ASSERT_LE(am, l.a_max * (1 + 1e-12));
  }
}

// The knots after the cruise are the first ones mirrored: they must be what integrating the
// phases gives, and the end the target (exactly from 0, as a path segment starts).
TEST(RestToRest, MirroredKnotsEqualTheIntegratedOnes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> lim(-1, 1), d(-5, 5);
  for (int n = 0; n < 20000; ++n) {
    const AxisLimits<double> l{std::pow(10, lim(rng)), std::pow(10, lim(rng)), std::pow(10, lim(rng))};
    const double p0 = d(rng), dp = d(rng);
    AxisProfile<double> a;
    rest_to_rest(p0, dp, l, a);
    AxisProfile<double> b = a;
    b.integrate_knots();  // every knot by integration from the start
    for (usize k = 0; k < 8; ++k) {
      const double scale = 1 + std::fabs(p0) + std::fabs(dp);
      ASSERT_NEAR(a.knot[k].p, b.knot[k].p, 1e-9 * scale) << n << " knot " << k;
      ASSERT_NEAR(a.knot[k].v, b.knot[k].v, 1e-9 * scale) << n << " knot " << k;
      ASSERT_NEAR(a.knot[k].a, b.knot[k].a, 1e-9 * scale) << n << " knot " << k;
    }
    ASSERT_EQ(a.knot[7].v, 0.0);
    ASSERT_EQ(a.knot[7].a, 0.0);
    ASSERT_NEAR(a.knot[7].p, p0 + dp, 2e-15 * (2 * std::fabs(p0) + std::fabs(dp))) << n;
    AxisProfile<double> from_zero;
    rest_to_rest(0.0, dp, l, from_zero);
    ASSERT_EQ(from_zero.knot[7].p, dp) << "from 0 (a path segment) the end is exact";
    ASSERT_EQ(a.duration, b.duration);
    ASSERT_EQ(rest_to_rest_duration(dp, l), a.duration) << "the duration without the knots";
  }
}

// Segments after the first are planned for their durations only, and a segment as long as
// the one before reuses its profile: the trajectory must be the one of full profiles.
TEST(CartesianTrajectorySCurve, SegmentsPlannedLazilyGiveTheFullProfiles) {
  const Vec3<double> v[5] = {Vec3<double>{{0.4, -0.1, 0.5}}, Vec3<double>{{0.4, 0.1, 0.5}},
                             Vec3<double>{{0.4, 0.3, 0.5}}, Vec3<double>{{0.4, 0.3, 0.62}},
                             Vec3<double>{{0.5, 0.3, 0.62}}};
  P p;
  ASSERT_EQ(polyline(v, 5, p), Status::Ok);
  const PathLimits<double> lim{0.3, 1.0, 10.0};
  CartesianTrajectory<double, 16> tr;
  ASSERT_EQ(tr.plan(p, Timing::SCurve, lim), Status::Ok);
  const AxisLimits<double> al{lim.speed, lim.accel, lim.jerk};
  double t0 = 0;
  for (usize k = 0; k < 4; ++k) {
    AxisProfile<double> full;
    rest_to_rest(0.0, p.segment_length(k), al, full);
    for (double f : {0.1, 0.37, 0.5, 0.81, 1.0}) {
      const double t = t0 + f * full.duration;
      const Vec3<double> want = p.point_on_segment(k, full.at(f * full.duration).p);
      EXPECT_NEAR(norm(tr.position(t) - want), 0.0, 1e-12) << "segment " << k << " at " << f;
    }
    t0 += full.duration;
  }
  EXPECT_EQ(tr.duration(), t0) << "the durations sum as the full profiles' do";
  // Sampled backwards (segments out of order), the same points.
  EXPECT_NEAR(norm(tr.position(t0 * 0.1) - tr.position(t0 * 0.1)), 0.0, 0.0);
  const Vec3<double> late = tr.position(t0 * 0.9), early = tr.position(t0 * 0.05);
  EXPECT_NEAR(norm(tr.position(t0 * 0.9) - late), 0.0, 1e-15);
  EXPECT_NEAR(norm(tr.position(t0 * 0.05) - early), 0.0, 1e-15);
}

TEST(Path, LineLengthAndPoints) {
  const P p = line<double, 16>(Vec3<double>{{0.3, 0.2, 0.4}}, Vec3<double>{{0.58, 0.2, 0.4}});
  EXPECT_NEAR(p.length(), 0.28, 1e-15);
  EXPECT_NEAR(p.point_on_segment(0, 0.14)[0], 0.44, 1e-15);
  EXPECT_NEAR(p.point_on_segment(0, 1.0)[0], 0.58, 1e-15);  // clamped
}

TEST(Path, CircleInAnyPlane) {
  const Vec3<double> c{{0.475, 0.0, 0.6}};
  const Vec3<double> n = (1 / std::sqrt(3.0)) * Vec3<double>{{1, 1, 1}};
  P p;
  ASSERT_EQ(circle(c, n, k_x, 0.15, 1.0, p), Status::Ok);
  EXPECT_NEAR(p.length(), 2 * M_PI * 0.15, 1e-15);
  for (double s = 0; s <= p.length(); s += 0.01) {
    const Vec3<double> q = p.point_on_segment(0, s);
    EXPECT_NEAR(norm(q - c), 0.15, 1e-15);
    EXPECT_NEAR(dot(q - c, n), 0.0, 1e-15);
  }
  // Counter-clockwise about the normal.
  const Vec3<double> a = p.point_on_segment(0, 0) - c, b = p.point_on_segment(0, 0.01) - c;
  const Vec3<double> cr{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
  EXPECT_GT(dot(cr, n), 0.0);
  EXPECT_EQ(circle(c, Vec3<double>{{0, 0, 0}}, k_x, 0.15, 1.0, p), Status::InvalidArgument);
  EXPECT_EQ(circle(c, k_x, k_x, 0.15, 1.0, p), Status::InvalidArgument);
  EXPECT_EQ(circle(c, k_z, k_x, -0.15, 1.0, p), Status::InvalidArgument);
}

TEST(Path, SquareAndTenPointLine) {
  P sq;
  ASSERT_EQ(square(Vec3<double>{{0.475, 0, 0.6}}, k_y, k_z, 0.2, sq), Status::Ok);
  EXPECT_EQ(sq.segments(), 4u);
  EXPECT_NEAR(sq.length(), 0.8, 1e-15);
  EXPECT_NEAR(norm(sq.vertex[4] - sq.vertex[0]), 0.0, 1e-15);  // closed

  P ln;
  ASSERT_EQ(line_points(Vec3<double>{{0.3, 0.2, 0.4}}, Vec3<double>{{0.58, 0.2, 0.4}}, 10, ln),
            Status::Ok);
  EXPECT_EQ(ln.segments(), 9u);
  for (usize k = 0; k < 9; ++k) EXPECT_NEAR(ln.segment_length(k), 0.28 / 9, 1e-15);
  Path<double, 4> small;
  EXPECT_EQ(line_points(Vec3<double>{{0, 0, 0}}, Vec3<double>{{1, 0, 0}}, 10, small),
            Status::InvalidArgument);
}

TEST(CartesianTrajectory, ConstantSpeedCircleOneRevolutionEveryTwoSeconds) {
  P p;
  ASSERT_EQ(circle(Vec3<double>{{0.475, 0, 0.6}}, k_z, k_x, 0.15, 1.0, p), Status::Ok);
  CartesianTrajectory<double, 16> tr;
  const double v = 2 * M_PI * 0.15 / 2.0;  // 0.471 m/s: the paper's figure
  ASSERT_EQ(tr.plan(p, Timing::ConstantSpeed, PathLimits<double>{v, 0, 0}), Status::Ok);
  EXPECT_NEAR(tr.duration(), 2.0, 1e-12);
  for (double t = 0.01; t < 2.0; t += 0.01)
    EXPECT_NEAR(norm(tr.position(t) - tr.position(t - 0.001)) / 0.001, v, 1e-4);
  EXPECT_NEAR(norm(tr.position(2.0) - tr.position(0.0)), 0.0, 1e-12);
}

TEST(CartesianTrajectory, SCurveStopsAtEveryVertexAndRespectsTheLimits) {
  P sq;
  ASSERT_EQ(square(Vec3<double>{{0.475, 0, 0.6}}, k_y, k_z, 0.2, sq), Status::Ok);
  CartesianTrajectory<double, 16> tr;
  const PathLimits<double> lim{0.25, 2.0, 20.0};
  ASSERT_EQ(tr.plan(sq, Timing::SCurve, lim), Status::Ok);
  const double h = 1e-4;
  double t_corner = 0;
  for (usize k = 0; k < 4; ++k) {
    AxisProfile<double> seg;
    rest_to_rest(0.0, 0.2, AxisLimits<double>{lim.speed, lim.accel, lim.jerk}, seg);
    t_corner += seg.duration;
    const Vec3<double> corner = tr.position(t_corner);
    EXPECT_NEAR(norm(corner - sq.vertex[k + 1]), 0.0, 1e-12) << k;
    EXPECT_NEAR(norm(tr.position(t_corner + h) - corner) / h, 0.0, 1e-3) << k;  // at rest
  }
  EXPECT_NEAR(tr.duration(), t_corner, 1e-12);
  for (double t = h; t < tr.duration(); t += 0.005)
    ASSERT_LE(norm(tr.position(t) - tr.position(t - h)) / h, lim.speed * (1 + 1e-6));
}

TEST(CartesianTrajectory, RejectsBadPlans) {
  P sq;
  ASSERT_EQ(square(Vec3<double>{{0.475, 0, 0.6}}, k_y, k_z, 0.2, sq), Status::Ok);
  CartesianTrajectory<double, 16> tr;
  EXPECT_EQ(tr.plan(sq, Timing::ConstantSpeed, PathLimits<double>{0.1, 1, 1}), Status::InvalidArgument);
  EXPECT_EQ(tr.plan(sq, Timing::SCurve, PathLimits<double>{0.1, -1, 1}), Status::InvalidArgument);
  EXPECT_EQ(tr.plan(sq, Timing::SCurve, PathLimits<double>{0.0, 1, 1}), Status::InvalidArgument);
}

TEST(CartesianTrajectory, SampledAtAnyRateGivesTheSameCurve) {
  const P ln = line<double, 16>(Vec3<double>{{0.3, 0.2, 0.4}}, Vec3<double>{{0.58, 0.2, 0.4}});
  CartesianTrajectory<double, 16> tr;
  ASSERT_EQ(tr.plan(ln, Timing::SCurve, PathLimits<double>{0.3, 1.0, 10.0}), Status::Ok);
  // 100 Hz samples are a subset of 1 kHz samples.
  for (int k = 0; k * 0.01 < tr.duration(); ++k)
    EXPECT_EQ(norm(tr.position(k * 0.01) - tr.position(10 * k * 0.001)), 0.0);
}

}  // namespace
}  // namespace tendril::motion
