// A slow, independent S-curve solver to check the fast one against.
//
// It shares only the velocity change (velocity_change.hpp) and the constant-jerk integration
// with the core. The distance both changes cover is integrated phase by phase (not the closed
// form the core uses), the peak velocity is sampled at every breakpoint of the family and at
// `subdivisions` points inside each piece, every sign change is refined by bisection to the
// last bit, and every candidate is kept: no shortcut, no pruning. For a prescribed duration the
// peaks whose changes fit are found by bisection, and the distance is bisected on each of them.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "tendril/motion/scurve.hpp"

namespace tendril::test::reference {

using motion::AxisInput;

struct Candidate {
  double vp;
  double cruise;  // s
  double time;    // s
};

// Time and distance of both velocity changes at peak velocity vp (no cruise).
inline void changes(const AxisInput<double>& in, double vp, double& time, double& dist) {
  const double A = in.limits.a_max, J = in.limits.j_max;
  const motion::VelocityChange<double> c[2] = {
      motion::velocity_change(in.start.v, in.start.a, vp, A, J),
      motion::velocity_change(vp, 0.0, in.target_v, A, J)};
  motion::AxisState<double> s{0, in.start.v, in.start.a};
  time = 0;
  for (const auto& ch : c)
    for (int k = 0; k < 3; ++k) {
      s = motion::integrate(s, ch.j[k], ch.t[k]);
      time += ch.t[k];
    }
  dist = s.p;
}

inline double changes_time(const AxisInput<double>& in, double vp) {
  double t, d;
  changes(in, vp, t, d);
  return t;
}

// A sign change of f between lo and hi, bisected until the bracket cannot shrink.
template <typename F>
double bisect(F f, double lo, double flo, double hi) {
  for (int it = 0; it < 2000; ++it) {
    const double mid = lo + (hi - lo) / 2;
    if (!(mid > lo && mid < hi)) break;
    const double fm = f(mid);
    if (fm == 0) return mid;
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return lo + (hi - lo) / 2;
}

// Every profile of the family that reaches the target. The input must be valid.
inline std::vector<Candidate> candidates(AxisInput<double> in, int subdivisions = 7) {
  const double V = in.limits.v_max, A = in.limits.a_max, J = in.limits.j_max;
  in.start.v = std::clamp(in.start.v, -V, V);
  in.start.a = std::clamp(in.start.a, -A, A);
  in.target_v = std::clamp(in.target_v, -V, V);
  const double v0 = in.start.v, a0 = in.start.a, vf = in.target_v;
  const double dp = in.target_p - in.start.p;
  auto gap = [&](double vp) {
    double t, d;
    changes(in, vp, t, d);
    return d - dp;
  };
  std::vector<Candidate> out;
  auto zero_cruise = [&](double vp) { out.push_back({vp, 0, changes_time(in, vp)}); };
  const double g_hi = gap(V), g_lo = gap(-V);
  if (g_hi <= 0) out.push_back({V, -g_hi / V, changes_time(in, V) - g_hi / V});
  if (g_lo >= 0) out.push_back({-V, g_lo / V, changes_time(in, -V) + g_lo / V});
  const double reach = (A * A - a0 * a0 / 2) / J;
  std::vector<double> pts;
  for (double p : {-V, V, v0 + a0 * std::fabs(a0) / (2 * J), v0 + reach, v0 - reach, vf,
                   vf + A * A / J, vf - A * A / J})
    if (p >= -V && p <= V) pts.push_back(p);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  std::vector<double> xs;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i > 0)
      for (int s = 1; s <= subdivisions; ++s)
        xs.push_back(pts[i - 1] + (pts[i] - pts[i - 1]) * s / (subdivisions + 1));
    xs.push_back(pts[i]);
  }
  double prev_x = xs[0], prev_g = gap(xs[0]);
  if (prev_g == 0) zero_cruise(prev_x);
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const double x = xs[i], g = gap(x);
    if (g == 0)
      zero_cruise(x);
    else if (prev_g != 0 && (g < 0) != (prev_g < 0))
      zero_cruise(bisect(gap, prev_x, prev_g, x));
    prev_x = x;
    prev_g = g;
  }
  return out;
}

// The profile of a candidate, built from velocity_change() phase by phase.
inline motion::AxisProfile<double> profile(AxisInput<double> in, const Candidate& c) {
  const double V = in.limits.v_max, A = in.limits.a_max, J = in.limits.j_max;
  in.start.v = std::clamp(in.start.v, -V, V);
  in.start.a = std::clamp(in.start.a, -A, A);
  in.target_v = std::clamp(in.target_v, -V, V);
  const motion::VelocityChange<double> first =
      motion::velocity_change(in.start.v, in.start.a, c.vp, A, J);
  const motion::VelocityChange<double> second =
      motion::velocity_change(c.vp, 0.0, in.target_v, A, J);
  motion::AxisProfile<double> p{};
  for (int k = 0; k < 3; ++k) {
    p.t[k] = first.t[k];
    p.j[k] = first.j[k];
    p.t[4 + k] = second.t[k];
    p.j[4 + k] = second.j[k];
  }
  p.t[3] = c.cruise;
  p.knot[0] = in.start;
  p.integrate_knots();
  return p;
}

// The shortest of them.
inline Candidate time_optimal(const AxisInput<double>& in, int subdivisions = 7) {
  const std::vector<Candidate> c = candidates(in, subdivisions);
  return *std::min_element(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) {
    return a.time < b.time;
  });
}

// Whether some profile of the family takes exactly `duration`, by a dense scan of the peak
// velocity: on every interval where both changes fit into the duration, the distance covered
// with the rest spent cruising is bisected. `vp` gets the solution of smallest |vp|.
inline bool with_duration(AxisInput<double> in, double duration, double& vp, int samples = 64) {
  const double V = in.limits.v_max, A = in.limits.a_max;
  in.start.v = std::clamp(in.start.v, -V, V);
  in.start.a = std::clamp(in.start.a, -A, A);
  in.target_v = std::clamp(in.target_v, -V, V);
  const double dp = in.target_p - in.start.p;
  auto spare = [&](double x) { return changes_time(in, x) - duration; };
  auto gap = [&](double x) {
    double t, d;
    changes(in, x, t, d);
    return d + x * std::max(duration - t, 0.0) - dp;
  };
  // The fitting set, as intervals found by scanning the spare time and bisecting its sign
  // changes; the changes' time is concave between its kinks, so each piece of the scan has at
  // most one valid interval end unless the scan is too coarse.
  const double J = in.limits.j_max, v0 = in.start.v, a0 = in.start.a, vf = in.target_v;
  const double c1 = std::clamp(v0 + a0 * std::fabs(a0) / (2 * J), -V, V);
  // The kinks of the changes' time, and its top between them (where the peaks are equal).
  const double top = std::clamp(c1 <= vf ? (v0 + vf - a0 * a0 / (2 * J)) / 2
                                         : (v0 + vf + a0 * a0 / (2 * J)) / 2,
                                std::min(c1, vf), std::max(c1, vf));
  std::vector<double> xs{-V, V, c1, vf, top};
  for (int i = 1; i < samples; ++i) xs.push_back(-V + 2 * V * i / samples);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<double> ends;  // alternating starts and ends of fitting intervals
  bool inside = false;
  double prev_x = xs[0], prev_s = spare(xs[0]);
  if (prev_s <= 0) {
    ends.push_back(prev_x);
    inside = true;
  }
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const double x = xs[i], s = spare(x);
    if ((s <= 0) != inside) {
      ends.push_back(bisect([&](double v) { return spare(v) <= 0 ? -1.0 : 1.0; }, prev_x,
                            prev_s <= 0 ? -1.0 : 1.0, x));
      inside = !inside;
    }
    prev_x = x;
    prev_s = s;
  }
  if (inside) ends.push_back(V);
  bool found = false;
  for (std::size_t k = 0; k + 1 < ends.size(); k += 2) {
    const double a = ends[k], b = ends[k + 1], ga = gap(a), gb = gap(b);
    // Accept a root at an end within rounding of the bisected ends.
    const double tol = 1e-12 * (1 + std::fabs(dp) + V * duration);
    double x;
    if (std::fabs(ga) <= tol)
      x = a;
    else if (std::fabs(gb) <= tol)
      x = b;
    else if ((ga < 0) != (gb < 0))
      x = bisect(gap, a, ga, b);
    else
      continue;
    if (!found || std::fabs(x) < std::fabs(vp)) vp = x;
    found = true;
  }
  return found;
}

}  // namespace tendril::test::reference
