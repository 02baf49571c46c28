// The closed-form IK family of the LingXtend arm: round trips over the limits (double and
// float), membership exactly on the intervals, every failure code, full poses by heading, the
// chooser's policies, and the properties the signature motions build on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "lingxtend_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_ik_choose.hpp"

namespace tendril::lingxtend {
namespace {

template <typename T>
Target<T> target_of(const Model<T>& m, const Inputs<T>& q) {
  return Target<T>{forward(m, q).p_m, q[4], q[5]};
}

// Tool-tip error of a configuration, evaluated in double.
template <typename T>
double tip_error(const Inputs<T>& q, const Target<T>& t) {
  const Model<double> md = default_model<double>();
  Inputs<double> qd{};
  for (int i = 0; i < 6; ++i) qd[i] = static_cast<double>(q[i]);
  const Endpoint<double> e = forward(md, qd);
  double s = 0;
  for (int r = 0; r < 3; ++r) s += std::pow(e.p_m[r] - static_cast<double>(t.p_m[r]), 2);
  return std::sqrt(s);
}

template <typename T>
bool in_family(const IkFamily<T>& f, double s1, Elbow e, double tol) {
  for (usize i = 0; i < f.count; ++i)
    if (f.interval[i].elbow == e && s1 >= f.interval[i].s1_min_m - tol &&
        s1 <= f.interval[i].s1_max_m + tol)
      return true;
  return false;
}

Elbow elbow_of(double theta2) {
  return theta2 >= 0 ? Elbow::Positive : Elbow::Negative;
}

// Every interval's ends, middle and a random point are members: within the limits and on the
// target. The configuration the target came from lies in the family.
template <typename T>
void round_trip_sweep(double tip_tol_m, double s1_tol_m) {
  const auto m = default_model<T>();
  const long count = test::sweep_count(100000);
  std::mt19937_64 rng(test::sweep_seed());
  std::uniform_real_distribution<double> unit(0, 1);
  long members = 0;
  double worst = 0;
  for (long n = 0; n < count; ++n) {
    const Inputs<T> q = random_inputs(m, rng);
    const Target<T> t = target_of(m, q);
    const IkFamily<T> f = solve(m, t);
    ASSERT_EQ(f.status, Status::Ok)
        << "sample " << n << ": " << constraint_name(f.limit.constraint);
    ASSERT_GT(f.count, 0u);
    ASSERT_LE(f.count, kMaxIntervals);
    ASSERT_TRUE(
        in_family(f, static_cast<double>(q[0]), elbow_of(static_cast<double>(q[3])), s1_tol_m))
        << "sample " << n << " s1 = " << q[0];
    for (usize i = 0; i < f.count; ++i) {
      const SliderInterval<T>& iv = f.interval[i];
      ASSERT_LE(iv.s1_min_m, iv.s1_max_m);
      if (i > 0) {
        ASSERT_LE(f.interval[i - 1].s1_min_m, iv.s1_min_m);
      }
      const T len = iv.s1_max_m - iv.s1_min_m;
      const T at[4] = {iv.s1_min_m, iv.s1_max_m, iv.s1_min_m + len / 2,
                       iv.s1_min_m + static_cast<T>(unit(rng)) * len};
      for (const T s1 : at) {
        const Member<T> mem = member(m, f, s1, iv.elbow);
        ASSERT_EQ(mem.status, Status::Ok)
            << "sample " << n << " interval " << i << " s1 = " << s1 << ": "
            << constraint_name(mem.limit.constraint) << " input " << int(mem.limit.input)
            << " value " << mem.limit.value << " range " << mem.limit.min << ".." << mem.limit.max;
        ASSERT_FALSE(check_limits(m, mem.q).violated);
        const double err = tip_error(mem.q, t);
        worst = std::max(worst, err);
        ASSERT_LE(err, tip_tol_m) << "sample " << n;
        ASSERT_EQ(mem.q[4], t.pitch_rad);
        ASSERT_EQ(mem.q[5], t.roll_rad);
        ASSERT_EQ(elbow_of(static_cast<double>(mem.q[3])) == iv.elbow ||
                      std::fabs(static_cast<double>(mem.q[3])) < 1e-6,
                  true);
        ++members;
      }
    }
  }
  testing::Test::RecordProperty("largest_tip_error_m", std::to_string(worst));
  EXPECT_GT(members, 4 * count);
}

TEST(LingxtendIk, RoundTripSweepDouble) {
  round_trip_sweep<double>(1e-9, 1e-9);
}
TEST(LingxtendIk, RoundTripSweepFloat) {
  round_trip_sweep<float>(5e-5, 5e-5);
}

// member() checks every limit itself: it must be Ok exactly inside the intervals.
TEST(LingxtendIk, MembersAreExactlyTheIntervals) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 1);
  std::uniform_real_distribution<double> s1_any(-0.05, 0.85);
  for (int n = 0; n < 5000; ++n) {
    const Target<double> t = target_of(m, random_inputs(m, rng));
    const IkFamily<double> f = solve(m, t);
    ASSERT_EQ(f.status, Status::Ok);
    for (int k = 0; k < 100; ++k) {
      const double s1 = s1_any(rng);
      for (const Elbow e : {Elbow::Positive, Elbow::Negative}) {
        const bool inside = in_family(f, s1, e, 0);
        const bool near_end = in_family(f, s1, e, 1e-9) && !in_family(f, s1, e, -1e-9);
        if (near_end) continue;
        ASSERT_EQ(member(m, f, s1, e).status == Status::Ok, inside)
            << "sample " << n << " s1 = " << s1 << " elbow " << elbow_name(e);
      }
    }
  }
}

// The paper's "rotating around a point": along an interval the tip stays, the heading turns.
TEST(LingxtendIk, HeadingTurnsAlongTheFamily) {
  const auto m = default_model<double>();
  const Target<double> t{{{0.6, 0.151 + 0.25, 0.40}}, deg(30), 0};
  const IkFamily<double> f = solve(m, t);
  ASSERT_EQ(f.status, Status::Ok);
  double lo = 1e9, hi = -1e9;
  for (usize i = 0; i < f.count; ++i) {
    for (int k = 0; k <= 50; ++k) {
      const SliderInterval<double>& iv = f.interval[i];
      const double s1 = iv.s1_min_m + (iv.s1_max_m - iv.s1_min_m) * k / 50;
      const Member<double> mem = member(m, f, s1, iv.elbow);
      ASSERT_EQ(mem.status, Status::Ok);
      ASSERT_LE(tip_error(mem.q, t), 1e-12);
      const double heading = forward(m, mem.q).heading_rad;
      lo = std::min(lo, heading);
      hi = std::max(hi, heading);
    }
  }
  EXPECT_GT(hi - lo, deg(90));
}

// "Moving with pose unchanged": when the base moves by d along the rail, the same tool pose
// in the base's frame is the family shifted by -d, as far as the rail allows.
TEST(LingxtendIk, FamilyShiftsWithTheTargetAlongTheRail) {
  const auto m = default_model<double>();
  const Target<double> t{{{0.55, 0.151 - 0.2, 0.40}}, deg(-20), deg(10)};
  Target<double> moved = t;
  moved.p_m[0] += 0.1;
  const IkFamily<double> a = solve(m, t), b = solve(m, moved);
  ASSERT_EQ(a.status, Status::Ok);
  ASSERT_EQ(b.status, Status::Ok);
  EXPECT_NEAR(a.span_m, b.span_m, 1e-15);
  const double travel = slider1_travel(m, a.span_m).max;
  for (usize i = 0; i < a.count; ++i) {
    const SliderInterval<double>& iv = a.interval[i];
    const double lo = std::min(iv.s1_min_m + 0.1, travel), hi = std::min(iv.s1_max_m + 0.1, travel);
    if (hi - lo < 1e-6) continue;
    EXPECT_TRUE(in_family(b, lo + 1e-9, iv.elbow, 0));
    EXPECT_TRUE(in_family(b, hi - 1e-9, iv.elbow, 0));
  }
}

TEST(LingxtendIk, FullPoseByHeading) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 2);
  for (int n = 0; n < 20000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    const Target<double> t = target_of(m, q);
    const IkFamily<double> f = solve(m, t);
    Inputs<double> out[2];
    const usize k = members_at_heading(m, f, forward(m, q).heading_rad, out);
    ASSERT_GE(k, 1u);
    bool found = false;
    for (usize i = 0; i < k; ++i) {
      ASSERT_LE(tip_error(out[i], t), 1e-9);
      ASSERT_NEAR(forward(m, out[i]).heading_rad, forward(m, q).heading_rad, 1e-9);
      ASSERT_TRUE(in_family(f, out[i][0], elbow_of(out[i][3]), 1e-9));
      double d = 0;
      for (int j = 0; j < 6; ++j) d = std::max(d, std::fabs(out[i][j] - q[j]));
      found = found || d < 1e-8;
    }
    ASSERT_TRUE(found) << "sample " << n;
  }
}

// ---------------------------------------------------------------------------------------------
// Failures name the constraint

void expect_failure(const IkFamily<double>& f, Status st, Constraint c, int input) {
  EXPECT_EQ(f.status, st) << status_name(f.status);
  EXPECT_EQ(f.count, 0u);
  EXPECT_TRUE(f.limit.violated);
  EXPECT_EQ(f.limit.constraint, c) << constraint_name(f.limit.constraint);
  EXPECT_EQ(f.limit.input, input);
  EXPECT_TRUE(f.limit.value < f.limit.min || f.limit.value > f.limit.max)
      << f.limit.value << " in " << f.limit.min << ".." << f.limit.max;
}

TEST(LingxtendIk, EveryFailureNamesItsConstraint) {
  const auto m = default_model<double>();
  const Range<double> z = apex_height_range(m);
  const double base = m.pivot_height_m + m.apex_height_m;
  const double y0 = m.apex_lateral_m;
  // Pitch outside theta3's range.
  expect_failure(solve(m, Target<double>{{{0.5, y0 + 0.2, 0.4}}, deg(100), 0}), Status::JointLimit,
                 Constraint::JointRange, 5);
  // Higher than the links reach; below their pivots.
  expect_failure(solve(m, Target<double>{{{0.5, y0 + 0.2, base + m.link_m + 0.01}}, 0, 0}),
                 Status::OutOfReach, Constraint::Reach, 0);
  expect_failure(solve(m, Target<double>{{{0.5, y0 + 0.2, base - 0.01}}, 0, 0}), Status::OutOfReach,
                 Constraint::Reach, 0);
  // Higher than the minimum gap allows, lower than the margin allows.
  const IkFamily<double> high = solve(m, Target<double>{{{0.5, y0 + 0.2, z.max + 0.002}}, 0, 0});
  expect_failure(high, Status::JointLimit, Constraint::SliderGap, 0);
  EXPECT_LT(high.limit.value, m.min_gap_m);
  const IkFamily<double> low = solve(m, Target<double>{{{0.5, y0 + 0.2, z.min - 0.002}}, 0, 0});
  expect_failure(low, Status::JointLimit, Constraint::LinkageMargin, 0);
  EXPECT_LT(low.limit.value, deg(17.2));
  // Farther across the rail than the serial part reaches (pitch 0: d2 + d3 + d4 = 423 mm).
  const IkFamily<double> wide = solve(m, Target<double>{{{0.5, y0 + 0.43, 0.4}}, 0, 0});
  expect_failure(wide, Status::OutOfReach, Constraint::Reach, 0);
  EXPECT_NEAR(wide.limit.value, 0.43, 1e-12);
  EXPECT_NEAR(wide.limit.max, 0.423, 1e-12);
  // Beyond either end of the rail.
  const IkFamily<double> end = solve(m, Target<double>{{{1.9, y0, 0.4}}, 0, 0});
  expect_failure(end, Status::JointLimit, Constraint::RailEnd, 2);
  EXPECT_GT(end.limit.value, m.rail_length_m - m.slider_length_m);
  const IkFamily<double> start = solve(m, Target<double>{{{-0.6, y0, 0.4}}, 0, 0});
  expect_failure(start, Status::JointLimit, Constraint::RailStart, 1);
  EXPECT_LT(start.limit.value, 0.0);
}

TEST(LingxtendIk, SerialJointLimitsAreNamed) {
  const double y0 = default_model<double>().apex_lateral_m;
  // theta2 within 30..150 degrees: the serial part cannot stretch; a target 420 mm across the
  // rail (reach 423 mm) needs |theta2| < 8 degrees wherever the sliders are.
  auto m2 = default_model<double>();
  m2.joint_rad[1] = {deg(30), deg(150)};
  const IkFamily<double> f2 = solve(m2, Target<double>{{{0.6, y0 + 0.420, 0.4}}, 0, 0});
  expect_failure(f2, Status::JointLimit, Constraint::JointRange, 4);
  EXPECT_LT(f2.limit.value, deg(30));
  // theta1 within +-10 degrees: link d2 along the rail reaches at most d2 sin 10 + 263 mm across.
  auto m1 = default_model<double>();
  m1.joint_rad[0] = {deg(-10), deg(10)};
  const IkFamily<double> f = solve(m1, Target<double>{{{0.6, y0 + 0.400, 0.4}}, 0, 0});
  expect_failure(f, Status::JointLimit, Constraint::JointRange, 3);
  EXPECT_GT(f.limit.value, deg(10));
  // Roll outside theta4's range.
  auto m4 = default_model<double>();
  m4.joint_rad[3] = {deg(-90), deg(90)};
  expect_failure(solve(m4, Target<double>{{{0.6, y0 + 0.2, 0.4}}, 0, deg(120)}), Status::JointLimit,
                 Constraint::JointRange, 6);
}

TEST(LingxtendIk, NonFiniteTargetIsInvalid) {
  const auto m = default_model<double>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve(m, Target<double>{{{nan, 0.2, 0.4}}, 0, 0}).status, Status::InvalidArgument);
  EXPECT_EQ(solve(m, Target<double>{{{0.5, 0.2, 0.4}}, nan, 0}).status, Status::InvalidArgument);
  const IkFamily<double> f = solve(m, Target<double>{{{0.5, 0.35, 0.4}}, 0, 0});
  ASSERT_EQ(f.status, Status::Ok);
  EXPECT_EQ(member(m, f, nan, Elbow::Positive).status, Status::InvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// The chooser

// The policy's cost over a fine grid of every interval: the chooser must not be beaten.
double grid_best(const Model<double>& m, const IkFamily<double>& f,
                 const ChooseOptions<double>& o) {
  const detail::PolicyCost<double> cost{m, f, o};
  double best = 1e30;
  for (usize i = 0; i < f.count; ++i) {
    const SliderInterval<double>& iv = f.interval[i];
    for (int k = 0; k <= 2000; ++k) {
      const double s1 = iv.s1_min_m + (iv.s1_max_m - iv.s1_min_m) * k / 2000;
      best = std::min(best, cost(s1, iv.elbow));
    }
  }
  return best;
}

TEST(LingxtendIkChoose, EveryPolicyFindsItsBestMember) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 3);
  const Policy policies[4] = {Policy::Nearest, Policy::LeastSliderTravel, Policy::MostClearance,
                              Policy::Preferred};
  for (int n = 0; n < 300; ++n) {
    const Target<double> t = target_of(m, random_inputs(m, rng));
    const IkFamily<double> f = solve(m, t);
    ASSERT_EQ(f.status, Status::Ok);
    for (const Policy p : policies) {
      const ChooseOptions<double> o{p, random_inputs(m, rng), 0.4};
      const Choice<double> c = choose(m, f, o);
      ASSERT_EQ(c.status, Status::Ok) << policy_name(p);
      ASSERT_LE(tip_error(c.q, t), 1e-9);
      ASSERT_FALSE(check_limits(m, c.q).violated);
      // Not beaten by a fine grid (clearance: the breakpoints are taken 1 um off the steps).
      const double slack = p == Policy::MostClearance ? 1e-5 : 1e-9;
      ASSERT_LE(c.cost, grid_best(m, f, o) + slack) << policy_name(p) << " sample " << n;
    }
  }
}

TEST(LingxtendIkChoose, NearestKeepsACurrentConfigurationThatIsAMember) {
  const auto m = default_model<double>();
  std::mt19937_64 rng(test::sweep_seed() + 4);
  for (int n = 0; n < 2000; ++n) {
    const Inputs<double> q = random_inputs(m, rng);
    const Choice<double> c =
        inverse(m, target_of(m, q), ChooseOptions<double>{Policy::Nearest, q, 0});
    ASSERT_EQ(c.status, Status::Ok);
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(c.q[i], q[i], 1e-6) << "sample " << n << " input " << i;
  }
}

TEST(LingxtendIkChoose, PreferredAndLeastSliderTravelAreClosedForm) {
  const auto m = default_model<double>();
  const Target<double> t{{{0.6, 0.151 + 0.25, 0.40}}, deg(30), 0};
  const IkFamily<double> f = solve(m, t);
  ASSERT_EQ(f.status, Status::Ok);
  // A preference inside an interval is met exactly.
  const SliderInterval<double>& iv = f.interval[0];
  const double mid = (iv.s1_min_m + iv.s1_max_m) / 2;
  const Inputs<double> here{
      {mid, mid + f.span_m, 0, iv.elbow == Elbow::Positive ? 0.5 : -0.5, 0, 0}};
  const Choice<double> p = choose(m, f, ChooseOptions<double>{Policy::Preferred, here, mid});
  ASSERT_EQ(p.status, Status::Ok);
  EXPECT_NEAR(p.q[0], mid, 1e-12);
  EXPECT_EQ(p.elbow, iv.elbow);  // both branches may contain mid: the current one wins the tie
  // Sliders already where a member needs them: no travel.
  const Choice<double> l = choose(m, f, ChooseOptions<double>{Policy::LeastSliderTravel, here, 0});
  ASSERT_EQ(l.status, Status::Ok);
  EXPECT_NEAR(l.cost, 0.0, 1e-12);
  EXPECT_NEAR(l.q[0], mid, 1e-12);
}

TEST(LingxtendIkChoose, ClearanceIsTheTipAboveTheMechanism) {
  const auto m = default_model<double>();
  // Serial part folded back (theta1 = 0, theta2 = -150 deg) with the tool pointing down: the
  // pitch axis lands 34 mm past C, over the platform between the gears, e1 below C.
  const double s1 = 0.3, span = 0.4;
  const Inputs<double> down{{s1, s1 + span, 0, deg(-150), deg(-90), 0}};
  EXPECT_NEAR(clearance(m, down), m.apex_height_m - m.d4_m, 1e-12);
  // Level, the tip 102 mm further back: over link 1, whose height there is below the platform.
  const Inputs<double> level{{s1, s1 + span, 0, deg(-150), 0, 0}};
  EXPECT_GT(clearance(m, level), m.apex_height_m);
  // Stretched along the rail past slider 2's carriage: only the rail is below the tip.
  const Inputs<double> out{{0.1, 0.1 + min_span(m), 0, 0, deg(-90), 0}};
  const Endpoint<double> e = forward(m, out);
  ASSERT_GT(e.p_m[0], out[1] + m.slider_length_m);
  EXPECT_NEAR(clearance(m, out), e.p_m[2], 1e-12);
  // Over a carriage: the pivot height.
  const Inputs<double> on{{0.1, 0.1 + min_span(m), deg(180 - 1e-9) - deg(10), deg(10), 0, 0}};
  const Endpoint<double> eo = forward(m, on);
  if (eo.p_m[0] >= on[0] && eo.p_m[0] <= on[0] + m.slider_length_m) {
    EXPECT_NEAR(clearance(m, on), eo.p_m[2] - m.pivot_height_m, 1e-12);
  }
}

// Moving the sliders under a fixed tip: the policy finds the member that puts the rail, not the
// linkage, under the tool.
TEST(LingxtendIkChoose, MostClearanceMovesTheLinkageFromUnderTheTool) {
  const auto m = default_model<double>();
  // Sliders close together (C at 470 mm): the mechanism is 412 mm long and the tip, pitched
  // down 60 degrees, can be held beyond either carriage, over nothing but the rail.
  const Target<double> t{
      {{0.6, m.apex_lateral_m + 0.15, 0.47 - m.d4_m * std::sin(deg(60))}}, deg(-60), 0};
  const IkFamily<double> f = solve(m, t);
  ASSERT_EQ(f.status, Status::Ok);
  const Choice<double> c =
      choose(m, f, ChooseOptions<double>{Policy::MostClearance, Inputs<double>{}, 0});
  ASSERT_EQ(c.status, Status::Ok);
  EXPECT_NEAR(clearance(m, c.q), -c.cost, 1e-12);
  EXPECT_NEAR(clearance(m, c.q), t.p_m[2], 1e-12);  // nothing but the rail below the tip
}

TEST(LingxtendIkChoose, EmptyFamilyPassesItsDiagnosticOn) {
  const auto m = default_model<double>();
  const Choice<double> c = inverse(m, Target<double>{{{1.9, 0.151, 0.4}}, 0, 0},
                                   ChooseOptions<double>{Policy::Nearest, Inputs<double>{}, 0});
  EXPECT_EQ(c.status, Status::JointLimit);
  EXPECT_EQ(c.limit.constraint, Constraint::RailEnd);
}

TEST(LingxtendIkChoose, FloatChoiceReachesTheTarget) {
  const auto m = default_model<float>();
  std::mt19937_64 rng(test::sweep_seed() + 5);
  for (int n = 0; n < 2000; ++n) {
    const Inputs<float> q = random_inputs(m, rng);
    const Target<float> t = target_of(m, q);
    for (const Policy p : {Policy::Nearest, Policy::LeastSliderTravel, Policy::MostClearance}) {
      const Choice<float> c = inverse(m, t, ChooseOptions<float>{p, q, 0.4f});
      ASSERT_EQ(c.status, Status::Ok) << policy_name(p);
      ASSERT_LE(tip_error(c.q, t), 5e-5);
    }
  }
}

}  // namespace
}  // namespace tendril::lingxtend
