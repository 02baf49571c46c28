// The fast S-curve solver (closed-form family, Newton on each piece, a shortcut and pruning)
// against the slow reference (scurve_reference.hpp: phase-by-phase integration, every piece
// sampled eight times as finely, bisection, every candidate kept). On ordinary inputs they
// must agree to 1e-9; on inputs at the family's edges, where a peak velocity can sit within
// rounding of a square-root end, the fast solver's profiles must still be exact and no slower
// than any reference profile that really reaches the target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "scurve_reference.hpp"
#include "scurve_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/motion/scurve.hpp"

namespace tendril::motion {
namespace {

// Final state error of a profile.
double miss(const AxisInput<double>& in, const AxisProfile<double>& p) {
  const AxisState<double>& e = p.knot[7];
  return std::max({std::fabs(e.p - in.target_p), std::fabs(e.v - in.target_v), std::fabs(e.a)});
}

// Tolerance on the final state for a profile of duration t: 1e-8, and over very long
// profiles (hours at a low acceleration limit) the rounding of integrating them.
double state_tolerance(const AxisInput<double>& in, double t) {
  return 1e-8 + 1e-12 * (in.limits.v_max + in.limits.a_max * t) * t;
}

TEST(SCurveReference, FastestAgreesWithTheReference) {
  std::mt19937_64 rng(test::sweep_seed() + 101);
  const long count = test::sweep_count(100000) * 2;  // 200 000 by default
  for (long n = 0; n < count; ++n) {
    const AxisInput<double> in = test::random_axis_input<double>(rng, n);
    const AxisResult<double> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << n;
    const test::reference::Candidate ref = test::reference::time_optimal(in);
    // Neither is shorter: the fast solver misses no faster profile, and finds none that the
    // reference does not know.
    ASSERT_NEAR(r.profile.duration, ref.time, 1e-9 * ref.time + 1e-12)
        << "sample " << n << ": vp " << r.peak_velocity << ", reference vp " << ref.vp;
  }
}

TEST(SCurveReference, FastestOnTheFamilysEdges) {
  std::mt19937_64 rng(test::sweep_seed() + 102);
  const long count = test::sweep_count(100000) * 2;
  long faster = 0;
  for (long n = 0; n < count; ++n) {
    const AxisInput<double> in = test::edge_axis_input<double>(rng);
    const AxisResult<double> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok) << n;
    const double t = r.profile.duration;
    ASSERT_TRUE(test::check_profile(in, r.profile, 1e-9, state_tolerance(in, t), n));
    // The fastest reference profile that reaches the target to 1e-10 (some of its candidates
    // sit between two representable peaks and miss it: the fast solver cruises those out).
    double best = -1;
    for (const test::reference::Candidate& c : test::reference::candidates(in)) {
      const AxisProfile<double> p = test::reference::profile(in, c);
      if (miss(in, p) <= 1e-10 && (best < 0 || p.duration < best)) best = p.duration;
    }
    if (best < 0) continue;
    ASSERT_LE(t, best * (1 + 1e-6) + 1e-7) << "sample " << n;  // 0.1 us: rounding of a peak
    if (t < best * (1 - 1e-9)) ++faster;
  }
  // The fast solver is sometimes faster where the reference's profiles miss the target by
  // more than rounding; not often.
  EXPECT_LT(faster, count / 100);
}

// A prescribed duration: as long as the optimum, just longer, or up to three times as long.
double stretched(std::mt19937_64& rng, double t_opt) {
  std::uniform_int_distribution<int> pick(0, 3);
  std::uniform_real_distribution<double> stretch(1.0, 3.0);
  const int k = pick(rng);
  return k == 0 ? t_opt : k == 1 ? t_opt * (1 + 1e-12) : t_opt * stretch(rng);
}

TEST(SCurveReference, PrescribedDurationsAgreeWithTheReference) {
  std::mt19937_64 rng(test::sweep_seed() + 103);
  const long count = test::sweep_count(100000) / 2;
  long met = 0, met_only_here = 0;
  for (long n = 0; n < count; ++n) {
    const AxisInput<double> in = test::random_axis_input<double>(rng, n);
    const double t = stretched(rng, time_optimal(in).profile.duration);
    const AxisResult<double> r = with_duration(in, t);
    double ref_vp = 0;
    const bool ref_met = test::reference::with_duration(in, t, ref_vp);
    if (ref_met) {
      ASSERT_EQ(r.status, Status::Ok) << "sample " << n << ": the reference meets " << t;
    }
    if (r.status != Status::Ok) continue;
    ++met;
    ASSERT_NEAR(r.profile.duration, t, 1e-9 * (1 + t)) << n;
    ASSERT_TRUE(test::check_profile(in, r.profile, 1e-9, 1e-8, n));
    if (!ref_met) {
      ++met_only_here;
      continue;
    }
    // The same choice: the smaller peak speed.
    ASSERT_NEAR(std::fabs(r.peak_velocity), std::fabs(ref_vp), 1e-6 * in.limits.v_max)
        << "sample " << n;
  }
  EXPECT_GT(met, count * 9 / 10);
  EXPECT_LT(met_only_here, count / 1000);  // the reference's scan is coarser
}

TEST(SCurveReference, PrescribedDurationsOnTheFamilysEdges) {
  std::mt19937_64 rng(test::sweep_seed() + 104);
  const long count = test::sweep_count(100000) / 2;
  for (long n = 0; n < count; ++n) {
    const AxisInput<double> in = test::edge_axis_input<double>(rng);
    const double t = stretched(rng, time_optimal(in).profile.duration);
    const AxisResult<double> r = with_duration(in, t);
    if (r.status == Status::Ok) {
      ASSERT_NEAR(r.profile.duration, t, 1e-9 * (1 + t)) << n;
      ASSERT_TRUE(test::check_profile(in, r.profile, 1e-9, state_tolerance(in, t), n));
      continue;
    }
    // Where the reference's solution, built and integrated, really takes t and ends within
    // rounding of the target (1e-14 of the distances involved), the fast solver must have
    // found one too. (The reference accepts ends 1e-12 off; some durations are blocked by
    // less than that.)
    double vp = 0;
    if (!test::reference::with_duration(in, t, vp)) continue;
    double h, d;
    test::reference::changes(in, vp, h, d);
    const AxisProfile<double> p = test::reference::profile(in, {vp, std::max(t - h, 0.0), t});
    const double scale = std::fabs(in.target_p - in.start.p) + in.limits.v_max * t;
    EXPECT_FALSE(miss(in, p) <= 1e-14 * scale && std::fabs(p.duration - t) <= 1e-9 * (1 + t))
        << "sample " << n << ": the reference meets " << t << " with vp " << vp;
  }
}

TEST(SCurveReference, CandidatesInsideAPieceAreFound) {
  // Here the distance crosses dp three times: once between the breakpoints -2.893 and vf, and
  // twice inside the next piece, whose ends are both beyond dp. The second pair ends a blocked
  // interval of durations (9.548 s to 11.873 s).
  const AxisInput<double> in{{0, 1.9791633739494343, -0.19014591245137796},
                             0.49793004124098061,
                             -1.3193331759948088,
                             {3.270418848769173, 0.49644925859185823, 0.15661560577673378}};
  double c[detail::k_max_candidates];
  const usize n = detail::candidate_durations(in, c);
  std::vector<double> ours(c, c + n), theirs;
  for (const test::reference::Candidate& k : test::reference::candidates(in))
    theirs.push_back(k.time);
  std::sort(ours.begin(), ours.end());
  std::sort(theirs.begin(), theirs.end());
  ASSERT_EQ(ours.size(), 3u);
  ASSERT_EQ(theirs.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(ours[i], theirs[i], 1e-9 * theirs[i]);
  EXPECT_NEAR(ours[0], time_optimal(in).profile.duration, 1e-12);
  EXPECT_NEAR(ours[2], 11.8728859575, 1e-9);
}

}  // namespace
}  // namespace tendril::motion
