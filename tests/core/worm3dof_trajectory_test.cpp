// Trajectories on the worm-drive arm: the paper's circles checked against the drive limits
// before motion, rejection naming the first offending time, axis and value, slowing a path
// down to what the motors allow, and synchronised joint moves.
#include <gtest/gtest.h>

#include <cmath>

#include "tendril/arms/worm3dof_trajectory.hpp"
#include "worm3dof_testing.hpp"

namespace tendril::worm3dof {
namespace {

using motion::CartesianTrajectory;
using motion::Path;
using motion::PathLimits;
using motion::Timing;
using test::deg;

const Vec3<double> k_centre{{0.475, 0.0, 0.600}};  // the canonical endpoint (section 8.1)
const double k_paper_speed = 2 * M_PI * 0.15 / 2.0;  // one revolution of r = 150 mm per 2 s

CartesianTrajectory<double, 8> paper_circle(const Vec3<double>& normal, const Vec3<double>& start,
                                            double speed) {
  Path<double, 8> p;
  EXPECT_EQ(motion::circle(k_centre, normal, start, 0.15, 1.0, p), Status::Ok);
  CartesianTrajectory<double, 8> tr;
  EXPECT_EQ(tr.plan(p, Timing::ConstantSpeed, PathLimits<double>{speed, 0, 0}), Status::Ok);
  return tr;
}

TEST(Worm3dofTrajectory, XyAndYzCirclesAtThePapersSpeedPass) {
  const auto m = default_model<double>();
  const auto lim = axis_motion_limits(m);
  const TrajectoryCheck<double> xy =
      check(m, paper_circle({{0, 0, 1}}, {{1, 0, 0}}, k_paper_speed), lim, 0.001);
  EXPECT_EQ(xy.status, Status::Ok);
  EXPECT_LT(xy.peak_ratio, 1.0);
  EXPECT_GT(xy.peak_ratio, 0.8);  // the circle needs 1.58 rad/s of the 1.76 available
  const TrajectoryCheck<double> yz =
      check(m, paper_circle({{1, 0, 0}}, {{0, 1, 0}}, k_paper_speed), lim, 0.001);
  EXPECT_EQ(yz.status, Status::Ok);
}

// In the XZ plane the shoulder must turn at up to 1.886 rad/s, over the 1.7593 rad/s the motor
// gives through its belt: rejected before motion, naming time, axis, value and limit. Going
// slower does not save this circle: at its point farthest from the shoulder the elbow would
// need theta3 = -33.7 degrees, outside its range of -145..-35 degrees.
TEST(Worm3dofTrajectory, XzCircleOfThePaperIsOutsideTheElbowRange) {
  const auto m = default_model<double>();
  const auto lim = axis_motion_limits(m);
  const TrajectoryCheck<double> c =
      check(m, paper_circle({{0, 1, 0}}, {{1, 0, 0}}, k_paper_speed), lim, 0.001);
  ASSERT_EQ(c.status, Status::Infeasible);
  EXPECT_EQ(c.quantity, Quantity::Velocity);
  EXPECT_EQ(c.index, 2);
  EXPECT_GT(std::fabs(c.value), c.limit);
  EXPECT_LT(std::fabs(c.value), c.limit * 1.01);  // the first sample over the limit
  EXPECT_NEAR(c.limit, max_axis_speed_rad_s(m), 1e-12);
  EXPECT_NEAR(c.time_s, 0.589, 0.002);

  const TrajectoryCheck<double> slow =
      check(m, paper_circle({{0, 1, 0}}, {{1, 0, 0}}, 0.5 * k_paper_speed), lim, 0.001);
  ASSERT_EQ(slow.status, Status::JointLimit);
  EXPECT_EQ(slow.quantity, Quantity::Position);
  EXPECT_EQ(slow.index, 3);
  EXPECT_NEAR(slow.limit, deg<double>(-35), 1e-12);
  EXPECT_GT(slow.value, slow.limit);
}

TEST(Worm3dofTrajectory, TooFastCircleIsSlowedToWhatTheMotorsAllow) {
  const auto m = default_model<double>();
  const auto lim = axis_motion_limits(m);
  // One revolution per second: twice the paper's speed.
  EXPECT_EQ(check(m, paper_circle({{0, 0, 1}}, {{1, 0, 0}}, 2 * k_paper_speed), lim, 0.001).status,
            Status::Infeasible);
  Path<double, 8> p;
  ASSERT_EQ(motion::circle(k_centre, Vec3<double>{{0, 0, 1}}, Vec3<double>{{1, 0, 0}}, 0.15, 1.0, p),
            Status::Ok);
  CartesianTrajectory<double, 8> fitted;
  const TrajectoryCheck<double> ok = plan_within_limits(
      m, p, Timing::ConstantSpeed, PathLimits<double>{2 * k_paper_speed, 0, 0}, lim, 0.001, fitted);
  ASSERT_EQ(ok.status, Status::Ok);
  // The XY circle needs 1.577 rad/s at 0.471 m/s, so the motors allow about 0.526 m/s.
  EXPECT_NEAR(fitted.limits().speed, k_paper_speed / 0.8963, 0.003);
  EXPECT_GT(ok.peak_ratio, 0.99);
  EXPECT_LE(ok.peak_ratio, 1.0);
}

TEST(Worm3dofTrajectory, PathOutOfTheBaseRangeNamesJoint1AndTime) {
  const auto m = default_model<double>();
  const auto p = motion::line<double, 8>(k_centre, Vec3<double>{{0.2, 0.4, 0.6}});
  CartesianTrajectory<double, 8> tr;
  ASSERT_EQ(tr.plan(p, Timing::SCurve, PathLimits<double>{0.25, 2, 20}), Status::Ok);
  const TrajectoryCheck<double> c = check(m, tr, axis_motion_limits(m), 0.001);
  ASSERT_EQ(c.status, Status::JointLimit);
  EXPECT_EQ(c.quantity, Quantity::Position);
  EXPECT_EQ(c.index, 1);
  EXPECT_NEAR(c.value, deg<double>(45), deg<double>(0.2));  // caught just past the limit
  EXPECT_NEAR(c.limit, deg<double>(45), 1e-12);
  // The time is when the line crosses the 45 degree plane.
  const Vec3<double> at = tr.position(c.time_s);
  EXPECT_NEAR(std::atan2(at[1], at[0]), deg<double>(45), deg<double>(0.2));
  // Going slower does not help a position violation.
  CartesianTrajectory<double, 8> out;
  EXPECT_EQ(plan_within_limits(m, p, Timing::SCurve, PathLimits<double>{0.25, 2, 20},
                               axis_motion_limits(m), 0.001, out)
                .status,
            Status::JointLimit);
}

TEST(Worm3dofTrajectory, SquareAndLingxtendLineInReducedSpeedPass) {
  const auto m = default_model<double>();
  Path<double, 16> sq;
  ASSERT_EQ(motion::square(k_centre, Vec3<double>{{0, 1, 0}}, Vec3<double>{{0, 0, 1}}, 0.2, sq),
            Status::Ok);
  CartesianTrajectory<double, 16> tr;
  const PathLimits<double> reduced{m.motion.reduced_speed_m_s, m.motion.path_accel_m_s2,
                                   m.motion.path_jerk_m_s3};
  ASSERT_EQ(tr.plan(sq, Timing::SCurve, reduced), Status::Ok);
  EXPECT_EQ(check(m, tr, axis_motion_limits(m), 0.001).status, Status::Ok);
  Path<double, 16> ln;
  ASSERT_EQ(motion::line_points(Vec3<double>{{0.40, 0.10, 0.50}}, Vec3<double>{{0.55, 0.10, 0.50}},
                                10, ln),
            Status::Ok);
  ASSERT_EQ(tr.plan(ln, Timing::SCurve, reduced), Status::Ok);
  EXPECT_EQ(check(m, tr, axis_motion_limits(m), 0.001).status, Status::Ok);
}

TEST(Worm3dofTrajectory, JointMoveIsSynchronisedInDriveAxes) {
  const auto m = default_model<double>();
  const Joints<double> q0 = complete(m, 0.0, deg<double>(90), deg<double>(-90));
  const Joints<double> q1 = complete(m, deg<double>(30), deg<double>(60), deg<double>(-100));
  motion::Trajectory<double, 3> tr{};
  ASSERT_EQ(joint_move(q0, q1, axis_motion_limits(m), tr).status, Status::Ok);
  const Joints<double> end = joint_move_at(m, tr, tr.duration);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(end[i], q1[i], 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(tr.axis[i].duration, tr.duration, 1e-9);
  // Every axis within its speed limit.
  for (int i = 0; i < 3; ++i) {
    double v, a;
    tr.axis[i].extremes(v, a);
    EXPECT_LE(v, max_axis_speed_rad_s(m) * (1 + 1e-9));
    EXPECT_LE(a, m.motion.axis_accel_rad_s2 * (1 + 1e-9));
  }
}

TEST(Worm3dofTrajectory, PointModeRefusesStepsOutOfTheWorkspace) {
  const auto m = default_model<double>();
  motion::PointMode<double> pm;
  pm.reset(k_centre);
  // Up in 10 mm steps: fine until the arm is stretched out of its elbow range.
  int accepted = 0;
  IkResult<double> r{};
  for (int k = 0; k < 100; ++k) {
    r = point_mode_step(m, pm, 2, 0.010);
    if (r.status != Status::Ok) break;
    ++accepted;
  }
  EXPECT_GT(accepted, 5);
  EXPECT_LT(accepted, 100);
  EXPECT_NE(r.status, Status::Ok);
  // The refused step left the target where it was, and that target is reachable.
  EXPECT_NEAR(pm.target()[2], 0.600 + 0.010 * accepted, 1e-12);
  EXPECT_EQ(inverse(m, pm.target()).status, Status::Ok);
}

}  // namespace
}  // namespace tendril::worm3dof
