// Are the S-curves really time-optimal? An independent oracle: a linear program over N steps
// of piecewise-constant jerk decides whether any motion within the limits reaches the target
// in a given time. For a sample of random inputs the LP must be infeasible slightly below our
// duration and feasible slightly above it (which also shows the LP itself is not vacuous).
#include <glpk.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "scurve_testing.hpp"
#include "support/sweep.hpp"
#include "tendril/motion/scurve.hpp"

namespace tendril::motion {
namespace {

// Whether some jerk sequence j_0..j_{n-1} in [-J, J], each held for T/n, takes the start state
// to the target with |a| <= A and |v| <= V at every step boundary.
bool lp_feasible(const AxisInput<double>& in, double duration, int n) {
  const double dt = duration / n;
  const double V = in.limits.v_max, A = in.limits.a_max, J = in.limits.j_max;
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_cols(lp, n);
  for (int i = 1; i <= n; ++i) glp_set_col_bnds(lp, i, GLP_DB, -J, J);
  // Rows: a_k and v_k for k = 1..n (bounded), then p_n, v_n, a_n (fixed).
  glp_add_rows(lp, 2 * n + 3);
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  auto free_response = [&](int k) {  // state after k steps with zero jerk
    const double t = k * dt;
    return AxisState<double>{in.start.p + in.start.v * t + in.start.a * t * t / 2,
                             in.start.v + in.start.a * t, in.start.a};
  };
  // Effect of a unit jerk in step i on the state after step k (k > i).
  auto unit = [&](int i, int k) {
    AxisState<double> s = integrate(AxisState<double>{0, 0, 0}, 1.0, dt);
    return integrate(s, 0.0, (k - 1 - i) * dt);
  };
  int row = 0;
  auto add_row = [&](int k, int which, int type, double lo, double hi) {
    ++row;
    const AxisState<double> f = free_response(k);
    const double base = which == 0 ? f.p : which == 1 ? f.v : f.a;
    glp_set_row_bnds(lp, row, type, lo - base, hi - base);
    for (int i = 0; i < k; ++i) {
      const AxisState<double> u = unit(i, k);
      ia.push_back(row);
      ja.push_back(i + 1);
      ar.push_back(which == 0 ? u.p : which == 1 ? u.v : u.a);
    }
  };
  for (int k = 1; k <= n; ++k) {
    add_row(k, 2, GLP_DB, -A, A);
    add_row(k, 1, GLP_DB, -V, V);
  }
  add_row(n, 0, GLP_FX, in.target_p, in.target_p);
  add_row(n, 1, GLP_FX, in.target_v, in.target_v);
  add_row(n, 2, GLP_FX, 0, 0);
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_ON;
  const int rc = glp_simplex(lp, &parm);
  const bool feasible = rc == 0 && glp_get_status(lp) == GLP_OPT;
  glp_delete_prob(lp);
  return feasible;
}

TEST(SCurveMinimality, NoMotionIsFasterAndOursIsAchievable) {
  std::mt19937_64 rng(test::sweep_seed() + 17);
  const long samples = test::sweep_count(100000) / 500;  // 200 by default
  for (long n = 0; n < samples; ++n) {
    const AxisInput<double> in = test::random_axis_input<double>(rng, n);
    const AxisResult<double> r = time_optimal(in);
    ASSERT_EQ(r.status, Status::Ok);
    const double t = r.profile.duration;
    if (t < 1e-6) continue;
    EXPECT_FALSE(lp_feasible(in, t * (1 - 2e-3), 120))
        << "sample " << n << ": a motion " << 2e-3 * 100 << " % faster than " << t << " s exists";
    EXPECT_TRUE(lp_feasible(in, t * 1.03, 120))
        << "sample " << n << ": the LP finds no motion even 3 % slower than " << t << " s";
  }
}

}  // namespace
}  // namespace tendril::motion
