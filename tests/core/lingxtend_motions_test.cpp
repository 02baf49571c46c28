// The LingXtend arm's signature motions (section IV.A): rotating about a fixed point, ducking
// under a bar, holding the end pose while the base moves. Each plan is sampled here on its own,
// independently of the planner's check: every limit at every sample, the motion's property
// (1e-6 m and 1e-6 rad in double), the rates against differences of the positions, and the
// refusals with their constraint, input, numbers and time. Double and float.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "lingxtend_testing.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_duck.hpp"
#include "tendril/arms/lingxtend_hold_pose.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_rotate_about.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"

namespace tendril::lingxtend {
namespace {

template <typename T>
Inputs<T> inputs(double s1, double s2, double t1, double t2, double t3, double t4) {
  return Inputs<T>{{static_cast<T>(s1), static_cast<T>(s2), static_cast<T>(deg(t1)),
                    static_cast<T>(deg(t2)), static_cast<T>(deg(t3)), static_cast<T>(deg(t4))}};
}

// The tool tip of q in double, whatever q's scalar.
template <typename T>
Vec3<double> tip(const Inputs<T>& q) {
  Inputs<double> qd{};
  for (int i = 0; i < 6; ++i) qd[i] = static_cast<double>(q[i]);
  return forward(default_model<double>(), qd).p_m;
}

template <typename T>
double distance(const Vec3<double>& a, const Vec3<T>& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += std::pow(a[i] - static_cast<double>(b[i]), 2);
  return std::sqrt(s);
}

// Every sample of a trajectory, 1 ms apart and at its end: inside every mechanism limit, every
// rate and acceleration inside its limit (with the relative slack of rate_tolerance()).
template <typename T, typename Traj>
void expect_within_limits(const Model<T>& m, const Traj& traj, const InputLimits<T>& lim) {
  const double dur = static_cast<double>(traj.duration());
  const int n = static_cast<int>(std::ceil(dur / 1e-3));
  const double slack = 1 + 1e-6;
  for (int k = 0; k <= n; ++k) {
    const T t = static_cast<T>(std::min(k * 1e-3, dur));
    const Sample<T> s = traj.sample(t);
    ASSERT_EQ(s.status, Status::Ok) << "t = " << t;
    Inputs<T> q = s.q;
    const LimitViolation<T> v = enforce_limits(m, q);
    ASSERT_FALSE(v.violated) << "t = " << t << " " << constraint_name(v.constraint) << " input "
                             << int(v.input) << " = " << v.value;
    for (int i = 0; i < 6; ++i) {
      ASSERT_LE(std::fabs(s.qd[i]), lim.speed[i] * slack) << "t = " << t << " input " << i + 1;
      ASSERT_LE(std::fabs(s.qdd[i]), lim.accel[i] * slack) << "t = " << t << " input " << i + 1;
    }
  }
}

// Rates and accelerations are the derivatives of the positions (central differences, double).
template <typename Traj>
void expect_rates_are_derivatives(const Traj& traj, double tol) {
  const double h = 1e-6, dur = traj.duration();
  for (int k = 1; k < 50; ++k) {
    const double t = dur * k / 50.0;
    const Sample<double> a = traj.sample(t - h), b = traj.sample(t), c = traj.sample(t + h);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(b.qd[i], (c.q[i] - a.q[i]) / (2 * h), tol) << "t = " << t << " input " << i + 1;
      EXPECT_NEAR(b.qdd[i], (c.qd[i] - a.qd[i]) / (2 * h), tol * 10)
          << "t = " << t << " input " << i + 1;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Rotating about a point

// A start on the positive branch of the family of P = (600, 401, 400) mm at 30 deg pitch (the
// example of docs/kinematics.md), slider 1 at 100 mm; its heading is 104.07 deg.
template <typename T>
Inputs<T> rotate_start() {
  const Model<T> m = default_model<T>();
  const IkFamily<T> f =
      solve(m, Target<T>{{{static_cast<T>(0.6), static_cast<T>(0.401), static_cast<T>(0.4)}},
                         static_cast<T>(deg(30)),
                         0});
  return member(m, f, static_cast<T>(0.1), Elbow::Positive).q;
}

template <typename T>
RotateRequest<T> rotate_request(const Inputs<T>& start, double sweep_deg, double pitch_deg) {
  const motion::AxisLimits<T> l{static_cast<T>(deg(90)), static_cast<T>(deg(360)),
                                static_cast<T>(deg(3600))};
  return RotateRequest<T>{start, static_cast<T>(deg(sweep_deg)), static_cast<T>(deg(pitch_deg)), l,
                          l};
}

template <typename T>
void rotate_keeps_the_tip(double tip_tol) {
  const Model<T> m = default_model<T>();
  const InputLimits<T> lim = input_limits(m);
  const Inputs<T> start = rotate_start<T>();
  const RotatePlan<T> p =
      plan_rotate_about(m, rotate_request(start, 30, 0), lim, static_cast<T>(1e-3));
  ASSERT_EQ(p.status, Status::Ok) << constraint_name(p.check.constraint);
  const RotateTrajectory<T>& tr = p.trajectory;
  const RotateSampler<T> traj{m, tr};
  EXPECT_GT(tr.duration(), 0);
  expect_within_limits(m, traj, lim);
  const Vec3<double> p0 = tip(start);
  const double h0 = static_cast<double>(start[2] + start[3]);
  double worst = 0;
  for (int k = 0; k <= 1000; ++k) {
    const T t = tr.duration() * static_cast<T>(k) / 1000;
    const Sample<T> s = traj.sample(t);
    worst = std::max(worst, distance(p0, tip(s.q)));  // the configuration, evaluated in double
    EXPECT_NEAR(static_cast<double>(s.q[4]), static_cast<double>(start[4]), 1e-12);
    EXPECT_NEAR(static_cast<double>(s.q[5]), static_cast<double>(start[5]), 1e-12);
  }
  EXPECT_LE(worst, tip_tol);
  // The heading sweeps from its start to start + 30 deg, monotonically, within its limits.
  const Sample<T> end = traj.sample(tr.duration());
  EXPECT_NEAR(static_cast<double>(end.q[2] + end.q[3]), h0 + deg(30), 1e-5);
  EXPECT_NEAR(static_cast<double>(traj.sample(0).q[0]), static_cast<double>(start[0]), 1e-5);
  double prev = h0 - 1e-9;
  for (int k = 0; k <= 200; ++k) {
    const Jet<T> h = tr.heading(tr.duration() * static_cast<T>(k) / 200);
    EXPECT_GE(static_cast<double>(h.v), prev - 1e-6);
    prev = static_cast<double>(h.v);
    EXPECT_LE(std::fabs(static_cast<double>(h.d)), deg(90) * (1 + 1e-6));
    EXPECT_LE(std::fabs(static_cast<double>(h.dd)), deg(360) * (1 + 1e-6));
  }
  // The planner's own check agrees, and its peaks are inside the limits.
  EXPECT_EQ(p.check.status, Status::Ok);
  EXPECT_GT(p.check.samples, 500u);
  for (int i = 0; i < 6; ++i) EXPECT_LE(p.check.peak_speed[i], lim.speed[i] * 1.000001);
  EXPECT_GT(p.check.peak_speed[0], 0.1);  // the sliders do move: the family slides along the rail
}

TEST(LingxtendRotateAbout, TipStaysWhileTheHeadingSweepsDouble) {
  rotate_keeps_the_tip<double>(1e-6);
}
TEST(LingxtendRotateAbout, TipStaysWhileTheHeadingSweepsFloat) {
  rotate_keeps_the_tip<float>(5e-5);
}

TEST(LingxtendRotateAbout, RatesAreTheDerivativesOfThePositions) {
  const Model<double> m = default_model<double>();
  const RotatePlan<double> p =
      plan_rotate_about(m, rotate_request(rotate_start<double>(), 15, 10), input_limits(m), 1e-3);
  ASSERT_EQ(p.status, Status::Ok) << constraint_name(p.check.constraint);
  expect_rates_are_derivatives(RotateSampler<double>{m, p.trajectory}, 1e-5);
}

// With the pitch too, the tip still stays; C moves up or down and the sliders split or close.
TEST(LingxtendRotateAbout, HeadingAndPitchTogether) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  const Inputs<double> start = rotate_start<double>();
  const RotatePlan<double> p = plan_rotate_about(m, rotate_request(start, 15, 10), lim, 1e-3);
  ASSERT_EQ(p.status, Status::Ok);
  const RotateSampler<double> traj{m, p.trajectory};
  expect_within_limits(m, traj, lim);
  for (int k = 0; k <= 500; ++k) {
    const Sample<double> s = traj.sample(p.trajectory.duration() * k / 500);
    EXPECT_LE(distance(tip(start), tip(s.q)), 1e-6);
  }
  const Sample<double> end = traj.sample(p.trajectory.duration());
  EXPECT_NEAR(end.q[4], start[4] + deg(10), 1e-12);
  EXPECT_NEAR(end.q[2] + end.q[3], start[2] + start[3] + deg(15), 1e-9);
  // A higher pitch lowers C, so the sliders are farther apart at the end.
  EXPECT_GT(end.q[1] - end.q[0], start[1] - start[0] + 0.01);
}

// The family's interval on this branch ends at the rail's end (slider 2) on one side and its
// start (slider 1) on the other: a range beyond is refused at exactly the heading of the
// interval's end, with the constraint that ends it.
TEST(LingxtendRotateAbout, RangeOutsideTheFamilyIsRefusedAtTheHeadingItLeaves) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  const Inputs<double> start = rotate_start<double>();
  const IkFamily<double> f = solve(m, Target<double>{tip(start), start[4], start[5]});
  ASSERT_EQ(f.status, Status::Ok);
  const SliderInterval<double>* iv = nullptr;
  for (usize i = 0; i < f.count; ++i)
    if (f.interval[i].elbow == Elbow::Positive) iv = &f.interval[i];
  ASSERT_NE(iv, nullptr);
  const Inputs<double> at_min = member(m, f, iv->s1_min_m, Elbow::Positive).q;
  const Inputs<double> at_max = member(m, f, iv->s1_max_m, Elbow::Positive).q;

  const RotatePlan<double> up = plan_rotate_about(m, rotate_request(start, 200, 0), lim, 1e-3);
  EXPECT_EQ(up.status, Status::JointLimit);
  EXPECT_EQ(up.check.quantity, Quantity::Position);
  EXPECT_EQ(up.check.constraint, Constraint::RailEnd);
  EXPECT_EQ(up.check.input, 2);
  EXPECT_NEAR(up.leave_heading_rad, at_max[2] + at_max[3], 1e-9);
  EXPECT_NEAR(up.check.max, m.rail_length_m - m.slider_length_m, 1e-12);
  EXPECT_GT(up.leave_fraction, 0.2);
  EXPECT_LT(up.leave_fraction, 0.3);

  const RotatePlan<double> down = plan_rotate_about(m, rotate_request(start, -60, 0), lim, 1e-3);
  EXPECT_EQ(down.status, Status::JointLimit);
  EXPECT_EQ(down.check.constraint, Constraint::RailStart);
  EXPECT_EQ(down.check.input, 1);
  EXPECT_NEAR(down.leave_heading_rad, at_min[2] + at_min[3], 1e-9);
  EXPECT_NEAR(iv->s1_min_m, 0.0, 1e-12);
}

// Where the elbow would be farther than d2 from C's line, the family turns back (theta1 at 90
// deg): reported as Reach, with d2 as the limit. A pitch sweep that needs the carriages closer
// than their gap is refused for the gap.
TEST(LingxtendRotateAbout, TheFamilyTurnsBackWhereLinkD2IsAcrossTheRail) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  const Inputs<double> start = inputs<double>(0.3, 0.6, 60, 30, 0, 0);
  const RotatePlan<double> p = plan_rotate_about(m, rotate_request(start, -40, 0), lim, 1e-3);
  EXPECT_EQ(p.status, Status::OutOfReach);
  EXPECT_EQ(p.check.constraint, Constraint::Reach);
  EXPECT_NEAR(p.check.max, m.d2_m, 1e-15);
  // There sin(theta1) = (y' - run sin(psi)) / d2 = 1.
  const double y = tip(start)[1] - m.apex_lateral_m, run = m.d3_m + m.d4_m;
  EXPECT_NEAR((y - run * std::sin(p.leave_heading_rad)) / m.d2_m, 1.0, 1e-9);
  EXPECT_NEAR(p.leave_heading_rad, deg(66.707), 1e-4);

  const RotatePlan<double> g = plan_rotate_about(m, rotate_request(start, 0, -60), lim, 1e-3);
  EXPECT_EQ(g.status, Status::JointLimit);
  EXPECT_EQ(g.check.constraint, Constraint::SliderGap);
  EXPECT_NEAR(g.check.value, m.min_gap_m, 1e-9);
  EXPECT_LT(g.leave_pitch_rad, 0);
}

// A heading limit faster than the arm can follow: the whole motion is slowed by time scaling
// until every input is inside its limits, and the limiting input is named.
TEST(LingxtendRotateAbout, FastHeadingLimitsAreScaledToTheInputs) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  RotateRequest<double> rq = rotate_request(rotate_start<double>(), 40, 0);
  rq.heading_limits = motion::AxisLimits<double>{20, 200, 2000};
  const RotatePlan<double> p = plan_rotate_about(m, rq, lim, 1e-3);
  ASSERT_EQ(p.status, Status::Ok);
  EXPECT_LT(p.speed_scale, 0.5);
  EXPECT_GE(p.limiting_input, 1);
  EXPECT_LE(p.limiting_input, 6);
  expect_within_limits(m, RotateSampler<double>{m, p.trajectory}, lim);
  // Within 1 % of the limiting input's speed or acceleration limit: not needlessly slow.
  const int i = p.limiting_input - 1;
  const double use = std::max(p.check.peak_speed[i] / lim.speed[i],
                              std::sqrt(p.check.peak_accel[i] / lim.accel[i]));
  EXPECT_GT(use, 0.99);
}

TEST(LingxtendRotateAbout, BadRequestsAreRefused) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  // The start outside the limits: nothing of the range is inside.
  const RotatePlan<double> out = plan_rotate_about(
      m, rotate_request(inputs<double>(-0.01, 0.3, 0, 0, 0, 0), 10, 0), lim, 1e-3);
  EXPECT_EQ(out.status, Status::JointLimit);
  EXPECT_EQ(out.check.constraint, Constraint::RailStart);
  EXPECT_EQ(out.leave_fraction, 0);
  RotateRequest<double> rq = rotate_request(rotate_start<double>(), 10, 0);
  rq.heading_limits.v_max = 0;
  EXPECT_EQ(plan_rotate_about(m, rq, lim, 1e-3).status, Status::InvalidArgument);
  rq = rotate_request(rotate_start<double>(), NAN, 0);
  EXPECT_EQ(plan_rotate_about(m, rq, lim, 1e-3).status, Status::InvalidArgument);
  // No sweep: a trajectory of no duration, at the start.
  const RotatePlan<double> none =
      plan_rotate_about(m, rotate_request(rotate_start<double>(), 0, 0), lim, 1e-3);
  EXPECT_EQ(none.status, Status::Ok);
  EXPECT_EQ(none.trajectory.duration(), 0);
}

// ---------------------------------------------------------------------------------------------
// Ducking under a bar

// The arm's lines seen from the side, sampled densely: an oracle for highest_within().
template <typename T>
double brute_highest(const Model<T>& md, const Inputs<T>& qt, double lo, double hi, bool& any) {
  const Model<double> m = default_model<double>();
  (void)md;
  Inputs<double> q{};
  for (int i = 0; i < 6; ++i) q[i] = static_cast<double>(qt[i]);
  const Linkage<double> l = linkage(m, q[0], q[1]);
  const Endpoint<double> e = forward(m, q);
  const double h = m.pivot_height_m, top = h + l.rise_m, zc = l.apex_m[2];
  const double p1 = q[0] + m.slider_length_m / 2, g1 = p1 + l.spread_m, g2 = g1 + m.gear_distance_m,
               p2 = q[1] + m.slider_length_m / 2;
  const double ex = l.apex_m[0] + m.d2_m * std::cos(q[2]);
  const double wx = ex + m.d3_m * std::cos(q[2] + q[3]);
  const double seg[][4] = {{q[0], h, q[0] + m.slider_length_m, h},
                           {q[1], h, q[1] + m.slider_length_m, h},
                           {p1, h, g1, top},
                           {g1, top, g2, top},
                           {g2, top, p2, h},
                           {g1, top, g1, zc},
                           {l.apex_m[0], zc, ex, zc},
                           {ex, zc, wx, zc},
                           {wx, zc, e.p_m[0], e.p_m[2]}};
  double best = -1;
  any = false;
  for (const auto& s : seg) {
    for (int k = 0; k <= 4000; ++k) {
      const double x = s[0] + (s[2] - s[0]) * k / 4000.0, z = s[1] + (s[3] - s[1]) * k / 4000.0;
      if (x < lo || x > hi) continue;
      any = true;
      best = std::max(best, z);
    }
  }
  return best;
}

TEST(LingxtendDuck, HighestWithinIsTheArmsLinesOverTheInterval) {
  const Model<double> m = default_model<double>();
  const Inputs<double> qs[] = {inputs<double>(0.1, 0.5, 30, -60, 20, 0),
                               inputs<double>(0.0, 0.216, 90, 90, 20, 0),
                               inputs<double>(0.3, 0.9, -120, 100, -40, 10)};
  for (const Inputs<double>& q : qs) {
    for (double lo = -0.3; lo < 1.5; lo += 0.05) {
      const double hi = lo + 0.1;
      bool any = false;
      const double brute = brute_highest(m, q, lo, hi, any);
      const HeightWithin<double> h = highest_within(m, q, lo, hi);
      EXPECT_EQ(h.any, any) << lo;
      if (any) {
        EXPECT_GE(h.top_m, brute - 1e-12) << lo;
        EXPECT_LE(h.top_m, brute + 1e-3) << lo;  // the oracle's sampling
      }
    }
    const ArmOutline<double> o = outline(m, q);
    bool any = false;
    EXPECT_NEAR(o.top_m, brute_highest(m, q, -10, 10, any), 1e-9);
  }
}

// A 100 mm wide bar at 300 mm, 20 mm clearance: the arm starts at the rail's start with its tool
// turned back and pitched up, and ends beyond the bar.
template <typename T>
DuckRequest<T> duck_request(double underside_m) {
  return DuckRequest<T>{inputs<T>(0.0, 0.216, 90, 90, 20, 0),
                        inputs<T>(0.8, 1.016, 0, 0, 0, 0),
                        {static_cast<T>(underside_m), static_cast<T>(0.55), static_cast<T>(0.65)},
                        static_cast<T>(0.02)};
}

template <typename T>
void duck_passes_under_the_bar() {
  const Model<T> m = default_model<T>();
  const InputLimits<T> lim = input_limits(m);
  const DuckRequest<T> rq = duck_request<T>(0.30);
  const DuckPlan<T> p = plan_duck(m, rq, lim, static_cast<T>(1e-3));
  ASSERT_EQ(p.status, Status::Ok) << quantity_name(p.check.quantity) << " at " << p.check.time_s;
  const DuckTrajectory<T>& tr = p.trajectory;
  expect_within_limits(m, tr, lim);
  const double ceiling = 0.28, tol = 64 * std::numeric_limits<T>::epsilon();
  EXPECT_NEAR(p.ceiling_m, ceiling, 1e-7);
  EXPECT_NEAR(p.duck_apex_m, ceiling, 1e-6);
  double worst = -1, lowest_c = 1;
  for (int k = 0; k <= 3000; ++k) {
    const T t = tr.duration() * static_cast<T>(k) / 3000;
    const Sample<T> s = tr.sample(t);
    bool any = false;
    const double top = brute_highest(m, s.q, 0.53, 0.67, any);
    if (any) worst = std::max(worst, top);
    const HeightWithin<T> h = highest_within(m, s.q, static_cast<T>(0.53), static_cast<T>(0.67));
    if (h.any) {
      ASSERT_LE(static_cast<double>(h.top_m), ceiling + tol) << "t = " << t;
    }
    lowest_c = std::min(lowest_c, static_cast<double>(linkage(m, s.q[0], s.q[1]).apex_m[2]));
  }
  EXPECT_LE(worst, ceiling + tol);
  EXPECT_NEAR(lowest_c, ceiling, 1e-5);  // lowered just enough
  // Three phases, from the start to the goal, at rest between.
  for (int i = 0; i < 3; ++i) EXPECT_GT(tr.phase[i].duration, 0) << i;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(static_cast<double>(tr.sample(0).q[i]), static_cast<double>(rq.start[i]), 1e-6);
    EXPECT_NEAR(static_cast<double>(tr.sample(tr.duration()).q[i]), static_cast<double>(rq.goal[i]),
                1e-6);
    EXPECT_NEAR(static_cast<double>(tr.sample(tr.start_s[1]).qd[i]), 0, 1e-6);
  }
  EXPECT_EQ(tr.phase_at(tr.start_s[1] + static_cast<T>(0.01)), DuckPhase::Pass);
  EXPECT_NEAR(static_cast<double>(p.ducked_start[4]), 0, 1e-12);  // the raised tool levelled
}

TEST(LingxtendDuck, PassesUnderTheBarDouble) {
  duck_passes_under_the_bar<double>();
}
TEST(LingxtendDuck, PassesUnderTheBarFloat) {
  duck_passes_under_the_bar<float>();
}

// The split is made away from the bar: the slider nearer to it stays where it is, the other
// moves away, so C goes down and back.
TEST(LingxtendDuck, TheSplitMovesTheSliderFartherFromTheBar) {
  const Model<double> m = default_model<double>();
  DuckRequest<double> rq = duck_request<double>(0.40);
  rq.start = inputs<double>(0.5, 0.716, 0, 0, 0, 0);
  rq.goal = inputs<double>(0.55, 0.766, 0, 0, 0, 0);
  rq.bar.x_start_m = 1.3;  // ahead of both
  rq.bar.x_end_m = 1.4;
  const DuckPlan<double> p = plan_duck(m, rq, input_limits(m), 1e-3);
  ASSERT_EQ(p.status, Status::Ok);
  EXPECT_EQ(p.ducked_start[1], rq.start[1]);
  EXPECT_LT(p.ducked_start[0], rq.start[0] - 0.1);
  EXPECT_LT(linkage(m, p.ducked_start[0], p.ducked_start[1]).apex_m[0],
            linkage(m, rq.start[0], rq.start[1]).apex_m[0]);
  rq.bar.x_start_m = -0.5;  // behind both
  rq.bar.x_end_m = -0.4;
  rq.goal = inputs<double>(0.3, 0.516, 0, 0, 0, 0);
  const DuckPlan<double> b = plan_duck(m, rq, input_limits(m), 1e-3);
  ASSERT_EQ(b.status, Status::Ok);
  EXPECT_EQ(b.ducked_goal[0], rq.goal[0]);
  EXPECT_GT(b.ducked_goal[1], rq.goal[1] + 0.1);
}

TEST(LingxtendDuck, ABarBelowTheArmsLowestReachIsRefused) {
  const Model<double> m = default_model<double>();
  const DuckPlan<double> p = plan_duck(m, duck_request<double>(0.22), input_limits(m), 1e-3);
  EXPECT_EQ(p.status, Status::Infeasible);
  EXPECT_EQ(p.check.quantity, Quantity::Clearance);
  EXPECT_EQ(p.check.constraint, Constraint::LinkageMargin);
  // C at the margin: h + e1 + d1 sin(17.2 deg) = 206.2 mm, against 220 - 20 mm.
  EXPECT_NEAR(p.check.value, 0.05 + 0.04 + 0.393 * std::sin(deg(17.2)), 1e-12);
  EXPECT_NEAR(p.lowest_top_m, 0.2062, 1e-4);
  EXPECT_NEAR(p.check.max, 0.20, 1e-12);
  // 1 mm above it, the arm is planned to duck with C there (whether the pass then fits on the
  // rail is the check's to say).
  const DuckPlan<double> q =
      plan_duck(m, duck_request<double>(p.lowest_top_m + 0.001 + 0.02), input_limits(m), 1e-3);
  EXPECT_NE(q.check.constraint, Constraint::LinkageMargin);
  EXPECT_NEAR(q.duck_apex_m, p.lowest_top_m + 0.001, 1e-9);
}

// A start too close to a wide bar: while the linkage splits, its platform comes over the bar's
// zone above the ceiling. Refused at that time, in the lowering phase.
TEST(LingxtendDuck, AStartTooCloseIsRefusedAtTheFirstOffendingTime) {
  const Model<double> m = default_model<double>();
  DuckRequest<double> rq = duck_request<double>(0.35);
  rq.bar.x_start_m = 0.45;
  rq.bar.x_end_m = 0.70;
  rq.goal = inputs<double>(0.75, 0.966, 0, 0, 0, 0);
  const DuckPlan<double> p = plan_duck(m, rq, input_limits(m), 1e-3);
  EXPECT_EQ(p.status, Status::Infeasible);
  EXPECT_EQ(p.check.quantity, Quantity::Clearance);
  EXPECT_EQ(p.phase, DuckPhase::Lower);
  EXPECT_GT(p.check.value, 0.33);
  EXPECT_NEAR(p.check.max, 0.33, 1e-12);
  EXPECT_GT(p.check.time_s, 0.1);
  const Sample<double> s = p.trajectory.sample(p.check.time_s);
  EXPECT_GT(highest_within(m, s.q, 0.43, 0.72).top_m, 0.33);
  const Sample<double> before = p.trajectory.sample(p.check.time_s - 1e-3);
  const HeightWithin<double> hb = highest_within(m, before.q, 0.43, 0.72);
  EXPECT_TRUE(!hb.any || hb.top_m <= 0.33 + 1e-12);
  EXPECT_GT(p.refused_outline.x_max_m, 0.43);
}

TEST(LingxtendDuck, StartOrGoalOutsideTheLimitsIsRefused) {
  const Model<double> m = default_model<double>();
  DuckRequest<double> rq = duck_request<double>(0.30);
  rq.goal = inputs<double>(0.9, 1.116, 0, 0, 0, 0);
  const DuckPlan<double> p = plan_duck(m, rq, input_limits(m), 1e-3);
  EXPECT_EQ(p.status, Status::JointLimit);
  EXPECT_EQ(p.check.constraint, Constraint::RailEnd);
  EXPECT_EQ(p.check.input, 2);
  EXPECT_EQ(p.phase, DuckPhase::Rise);
  rq = duck_request<double>(0.30);
  rq.start[2] = deg(175);
  const DuckPlan<double> s = plan_duck(m, rq, input_limits(m), 1e-3);
  EXPECT_EQ(s.status, Status::JointLimit);
  EXPECT_EQ(s.check.input, 3);
  EXPECT_EQ(s.phase, DuckPhase::Lower);
  rq = duck_request<double>(0.30);
  rq.clearance_m = -0.01;
  EXPECT_EQ(plan_duck(m, rq, input_limits(m), 1e-3).status, Status::InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// Holding the pose while the base moves

template <typename T>
void expect_pose_held(const Model<T>& m, const HoldPlan<T>& p, double tol_m, double tol_rad) {
  const HoldTrajectory<T>& tr = p.trajectory;
  const Endpoint<T> e0 = forward(m, tr.start);
  for (int k = 0; k <= 1000; ++k) {
    const T t = tr.duration() * static_cast<T>(k) / 1000;
    const Sample<T> s = tr.sample(t);
    const Endpoint<T> e = forward(m, s.q);
    Vec3<double> world = tip(s.q);
    world[0] += static_cast<double>(tr.base.at(t).p);
    ASSERT_LE(distance(world, e0.p_m), tol_m) << "t = " << t;
    ASSERT_LE(std::fabs(static_cast<double>(math::wrap_angle(e.heading_rad - e0.heading_rad))),
              tol_rad);
    ASSERT_EQ(e.pitch_rad, e0.pitch_rad);
    ASSERT_EQ(e.roll_rad, e0.roll_rad);
  }
}

template <typename T>
void constant_velocity_until_the_rail_start(double time_tol, double tol_m) {
  const Model<T> m = default_model<T>();
  const InputLimits<T> lim = input_limits(m);
  // Slider 1 at 300 mm, the base forward at 100 mm/s for 10 s: slider 1 reaches the start of
  // the rail after 3 s.
  const HoldRequest<T> rq{inputs<T>(0.3, 0.7, 30, -50, 10, 20),
                          {BaseProfile::ConstantVelocity, static_cast<T>(0.1), 10, 0, {1, 1, 1}}};
  const HoldPlan<T> p = plan_hold_pose(m, rq, lim, static_cast<T>(1e-3));
  EXPECT_EQ(p.status, Status::JointLimit);
  EXPECT_EQ(p.ending.quantity, Quantity::Position);
  EXPECT_EQ(p.ending.constraint, Constraint::RailStart);
  EXPECT_EQ(p.ending.input, 1);
  EXPECT_NEAR(static_cast<double>(p.held_s), 3.0, time_tol);
  EXPECT_NEAR(static_cast<double>(p.ending.time_s), 3.0, time_tol);
  EXPECT_NEAR(static_cast<double>(p.base_duration_s), 10.0, 1e-6);
  EXPECT_EQ(p.check.status, Status::Ok);
  EXPECT_NEAR(static_cast<double>(p.trajectory.duration()), 3.0, time_tol);
  EXPECT_NEAR(static_cast<double>(p.peak_slider_speed_m_s), 0.1, 1e-6);
  EXPECT_NEAR(static_cast<double>(p.slider_speed_limit_m_s), 1.5, 1e-6);
  expect_within_limits(m, p.trajectory, lim);
  expect_pose_held(m, p, tol_m, tol_m);
  // The serial joints never move.
  const Sample<T> end = p.trajectory.sample(p.trajectory.duration());
  for (int i = 2; i < 6; ++i) EXPECT_EQ(end.q[i], rq.start[i]);
  EXPECT_NEAR(static_cast<double>(end.q[0]), 0.0, time_tol);
}

TEST(LingxtendHoldPose, ConstantVelocityUntilTheRailStartDouble) {
  constant_velocity_until_the_rail_start<double>(1e-9, 1e-6);
}
TEST(LingxtendHoldPose, ConstantVelocityUntilTheRailStartFloat) {
  // The rail's tolerance, 64 float epsilons of a metre, lets slider 1 pass the rail's start by
  // 7.6 um: 76 us at 100 mm/s.
  constant_velocity_until_the_rail_start<float>(1e-4, 5e-5);
}

TEST(LingxtendHoldPose, BaseMovingBackRunsSlider2ToTheRailEnd) {
  const Model<double> m = default_model<double>();
  const Inputs<double> start = inputs<double>(0.3, 0.7, 0, 90, 0, 0);
  const HoldPlan<double> p = plan_hold_pose(
      m, HoldRequest<double>{start, {BaseProfile::ConstantVelocity, -0.2, 10, 0, {1, 1, 1}}},
      input_limits(m), 1e-3);
  EXPECT_EQ(p.status, Status::JointLimit);
  EXPECT_EQ(p.ending.constraint, Constraint::RailEnd);
  EXPECT_EQ(p.ending.input, 2);
  EXPECT_NEAR(p.held_s, (1.016 - 0.7) / 0.2, 1e-9);
  expect_pose_held(m, p, 1e-6, 1e-6);
}

// A rest-to-rest S-curve of the base that the rail can take: held for the whole move.
TEST(LingxtendHoldPose, SCurveMoveIsHeldToItsEnd) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  const Inputs<double> start = inputs<double>(0.3, 0.7, 30, -50, 10, 20);
  const HoldPlan<double> p = plan_hold_pose(
      m, HoldRequest<double>{start, {BaseProfile::Move, 0, 0, 0.25, {0.5, 1.0, 10.0}}}, lim, 1e-3);
  ASSERT_EQ(p.status, Status::Ok);
  EXPECT_EQ(p.ending.status, Status::Ok);
  EXPECT_EQ(p.held_s, p.base_duration_s);
  EXPECT_GT(p.held_s, 0.5);
  // The sampled peak (1 ms apart) of a profile without cruise: within 1e-5 of the true one.
  EXPECT_NEAR(p.peak_slider_speed_m_s, motion::rest_to_rest_peak(0.25, {0.5, 1.0, 10.0}), 1e-5);
  const Sample<double> end = p.trajectory.sample(p.held_s);
  EXPECT_NEAR(end.q[0], 0.05, 1e-12);
  EXPECT_NEAR(end.q[1], 0.45, 1e-12);
  EXPECT_NEAR(end.qd[0], 0, 1e-12);
  expect_within_limits(m, p.trajectory, lim);
  expect_pose_held(m, p, 1e-6, 1e-6);
  expect_rates_are_derivatives(p.trajectory, 1e-5);
}

// A base faster than the sliders: the hold ends when the base passes their speed (or
// acceleration) limit, at the time the base's own profile says.
TEST(LingxtendHoldPose, ABaseFasterThanTheSlidersEndsTheHoldAtTheirLimit) {
  const Model<double> m = default_model<double>();
  // Within 3 m/s^2 no base move reaches 1.5 m/s on slider 1's 800 mm: give the sliders more.
  InputLimits<double> lim = input_limits(m);
  lim.accel[0] = lim.accel[1] = 10;
  const Inputs<double> start = inputs<double>(0.8, 1.016, 0, 0, 0, 0);
  const BaseMotion<double> fast{BaseProfile::Move, 0, 0, 0.75, {2.0, 5.0, 50.0}};
  const HoldPlan<double> p = plan_hold_pose(m, HoldRequest<double>{start, fast}, lim, 1e-3);
  EXPECT_EQ(p.status, Status::Infeasible);
  EXPECT_EQ(p.ending.quantity, Quantity::Velocity);
  EXPECT_TRUE(p.ending.input == 1 || p.ending.input == 2);
  EXPECT_NEAR(p.ending.max, 1.5, 1e-12);
  // When the base reaches 1.5 m/s, by bisection on its own profile.
  BaseTrajectory<double> b;
  ASSERT_TRUE(base_trajectory(fast, b));
  double lo = 0, hi = b.duration() / 2;
  for (int i = 0; i < 100; ++i) (b.at((lo + hi) / 2).v < 1.5 ? lo : hi) = (lo + hi) / 2;
  EXPECT_NEAR(p.held_s, lo, 1e-9);
  EXPECT_NEAR(p.peak_slider_speed_m_s, 1.5, 1e-6);
  expect_within_limits(m, p.trajectory, lim);

  // A constant 2 m/s: over the limit from the start.
  const HoldPlan<double> c = plan_hold_pose(
      m, HoldRequest<double>{start, {BaseProfile::ConstantVelocity, 2.0, 1, 0, {1, 1, 1}}}, lim,
      1e-3);
  EXPECT_EQ(c.status, Status::Infeasible);
  EXPECT_EQ(c.ending.quantity, Quantity::Velocity);
  EXPECT_EQ(c.held_s, 0);

  // Faster acceleration than the sliders' 3 m/s^2: the jerk phase passes it at 3 / 100 s.
  const BaseMotion<double> jerky{BaseProfile::Move, 0, 0, 0.5, {1.0, 5.0, 100.0}};
  const HoldPlan<double> a =
      plan_hold_pose(m, HoldRequest<double>{start, jerky}, input_limits(m), 1e-3);
  EXPECT_EQ(a.status, Status::Infeasible);
  EXPECT_EQ(a.ending.quantity, Quantity::Acceleration);
  EXPECT_NEAR(a.held_s, 0.03, 1e-9);
}

TEST(LingxtendHoldPose, BadRequestsAreRefused) {
  const Model<double> m = default_model<double>();
  const InputLimits<double> lim = input_limits(m);
  const HoldPlan<double> out =
      plan_hold_pose(m,
                     HoldRequest<double>{inputs<double>(0.3, 0.31, 0, 0, 0, 0),
                                         {BaseProfile::ConstantVelocity, 0.1, 1, 0, {1, 1, 1}}},
                     lim, 1e-3);
  EXPECT_EQ(out.status, Status::JointLimit);
  EXPECT_EQ(out.ending.constraint, Constraint::SliderGap);
  EXPECT_EQ(out.held_s, 0);
  const HoldPlan<double> bad =
      plan_hold_pose(m,
                     HoldRequest<double>{inputs<double>(0.3, 0.7, 0, 0, 0, 0),
                                         {BaseProfile::Move, 0, 0, 0.1, {1, 0, 1}}},
                     lim, 1e-3);
  EXPECT_EQ(bad.status, Status::InvalidArgument);
}

// The refusals in float: the same constraint, input and numbers as in double, to float's
// precision.
TEST(LingxtendMotions, RefusalsInFloat) {
  const Model<float> m = default_model<float>();
  const Model<double> md = default_model<double>();
  const RotatePlan<float> up =
      plan_rotate_about(m, rotate_request(rotate_start<float>(), 200, 0), input_limits(m), 1e-3f);
  const RotatePlan<double> upd =
      plan_rotate_about(md, rotate_request(rotate_start<double>(), 200, 0), input_limits(md), 1e-3);
  EXPECT_EQ(up.status, Status::JointLimit);
  EXPECT_EQ(up.check.constraint, Constraint::RailEnd);
  EXPECT_EQ(up.check.input, 2);
  EXPECT_NEAR(up.leave_heading_rad, upd.leave_heading_rad, 1e-4);

  const DuckPlan<float> low = plan_duck(m, duck_request<float>(0.22), input_limits(m), 1e-3f);
  EXPECT_EQ(low.status, Status::Infeasible);
  EXPECT_EQ(low.check.constraint, Constraint::LinkageMargin);
  EXPECT_NEAR(low.check.value, 0.05 + 0.04 + 0.393 * std::sin(deg(17.2)), 1e-6);

  const HoldPlan<float> back =
      plan_hold_pose(m,
                     HoldRequest<float>{inputs<float>(0.3, 0.7, 0, 90, 0, 0),
                                        {BaseProfile::ConstantVelocity, -0.2f, 10, 0, {1, 1, 1}}},
                     input_limits(m), 1e-3f);
  EXPECT_EQ(back.status, Status::JointLimit);
  EXPECT_EQ(back.ending.constraint, Constraint::RailEnd);
  EXPECT_NEAR(back.held_s, (1.016 - 0.7) / 0.2, 1e-4);
}

// ---------------------------------------------------------------------------------------------
// The common check

TEST(LingxtendMotionCheck, ReportsTheFirstOffendingSample) {
  const Model<double> m = default_model<double>();
  InputLimits<double> lim = input_limits(m);
  motion::Trajectory<double, 6> mv{};
  const Inputs<double> a = inputs<double>(0.1, 0.4, 0, 0, 0, 0);
  const Inputs<double> b = inputs<double>(0.5, 0.8, 90, 0, 0, 0);
  ASSERT_EQ(joint_move(a, b, lim, mv).status, Status::Ok);
  struct Move {
    const motion::Trajectory<double, 6>& tr;
    double duration() const { return tr.duration; }
    Sample<double> sample(double t) const { return joint_move_sample(tr, t); }
  } traj{mv};
  const MotionCheck<double> ok = check(m, traj, lim, 1e-3);
  EXPECT_EQ(ok.status, Status::Ok);
  EXPECT_EQ(ok.samples, static_cast<u32>(std::ceil(mv.duration / 1e-3)) + 1);
  // Tighter limits than the move was planned for: the first sample over them is reported.
  InputLimits<double> tight = lim;
  tight.speed[2] = 0.5;
  const MotionCheck<double> v = check(m, traj, tight, 1e-3);
  EXPECT_EQ(v.status, Status::Infeasible);
  EXPECT_EQ(v.quantity, Quantity::Velocity);
  EXPECT_EQ(v.input, 3);
  EXPECT_GT(std::fabs(v.value), 0.5);
  EXPECT_NEAR(v.max, 0.5, 1e-15);
  EXPECT_LE(std::fabs(traj.sample(v.time_s - 1e-3).qd[2]), 0.5);
  EXPECT_EQ(check(m, traj, lim, 0.0).status, Status::InvalidArgument);
  EXPECT_EQ(check(m, traj, lim, 1e-12).status, Status::InvalidArgument);  // too many samples
}

}  // namespace
}  // namespace tendril::lingxtend
