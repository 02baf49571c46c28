// The bracketed Newton solver (math/roots.hpp) against bisection on random polynomials, and on
// the square-root ends and flat stretches the S-curve solver meets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "tendril/math/roots.hpp"

namespace tendril::math {
namespace {

constexpr double kEps = 2.220446049250313e-16;

// p(x) = c * prod (x - r_i) * prod (x^2 + b_k x + q_k), the quadratics without real roots.
struct Poly {
  std::vector<double> coef;  // ascending powers

  double operator()(double x, double& d) const {
    double v = 0;
    d = 0;
    for (std::size_t i = coef.size(); i-- > 0;) {
      d = d * x + v;
      v = v * x + coef[i];
    }
    return v;
  }
  double value(double x) const {
    double d;
    return (*this)(x, d);
  }
  // Sum of |c_i| |x|^i: the scale of p's rounding at x.
  double magnitude(double x) const {
    double m = 0;
    for (std::size_t i = coef.size(); i-- > 0;) m = m * std::fabs(x) + std::fabs(coef[i]);
    return m;
  }
  void times(const std::vector<double>& f) {
    std::vector<double> out(coef.size() + f.size() - 1, 0.0);
    for (std::size_t i = 0; i < coef.size(); ++i)
      for (std::size_t k = 0; k < f.size(); ++k) out[i + k] += coef[i] * f[k];
    coef = out;
  }
};

// Bisection to the last bit: the oracle.
double bisect(const Poly& p, double lo, double hi) {
  double flo = p.value(lo);
  for (int it = 0; it < 3000; ++it) {
    const double mid = lo + (hi - lo) / 2;
    if (!(mid > lo && mid < hi)) break;
    const double fm = p.value(mid);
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

TEST(NewtonBracketed, FindsEachSimpleRootOfRandomPolynomials) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> degree(1, 6), pairs(0, 2);
  int worst_evaluations = 0;
  for (int n = 0; n < 20000; ++n) {
    Poly p{{std::pow(10.0, 2 * u(rng))}};
    std::vector<double> roots;
    const int k = degree(rng);
    for (int i = 0; i < k; ++i) {
      roots.push_back(10 * u(rng));
      p.times({-roots.back(), 1.0});
    }
    for (int i = pairs(rng); i > 0; --i) {
      const double b = 10 * u(rng), q = b * b / 4 + std::pow(10.0, 2 * u(rng));  // b^2 < 4q
      p.times({q, b, 1.0});
    }
    std::sort(roots.begin(), roots.end());
    for (std::size_t i = 0; i < roots.size(); ++i) {
      // A bracket holding exactly this root: halfway to its neighbours, or 1 beyond.
      const double lo = i == 0 ? roots[i] - 1 : (roots[i - 1] + roots[i]) / 2;
      const double hi = i + 1 == roots.size() ? roots[i] + 1 : (roots[i] + roots[i + 1]) / 2;
      if (!(hi - lo > 1e-6)) continue;  // roots too close to bracket apart reliably
      int evaluations = 0;
      auto f = [&](double x, double& d) {
        ++evaluations;
        return p(x, d);
      };
      const double x = newton_bracketed(f, lo, p.value(lo), hi, p.value(hi), 2 * kEps, 1e-300);
      ASSERT_GE(x, lo) << n;
      ASSERT_LE(x, hi) << n;
      ASSERT_LT(evaluations, k_newton_max_evaluations) << n;
      worst_evaluations = std::max(worst_evaluations, evaluations);
      // Backward error: p(x) is within rounding of zero, and x agrees with bisection as far as
      // the root's conditioning allows (|p'| at the root).
      double d;
      const double px = p(x, d);
      ASSERT_LE(std::fabs(px), 64 * kEps * p.magnitude(x)) << n << " root " << roots[i];
      const double xb = bisect(p, lo, hi);
      ASSERT_LE(std::fabs(x - xb), 128 * kEps * p.magnitude(xb) / std::fabs(d) + 4 * kEps * std::fabs(xb))
          << n << " root " << roots[i];
    }
  }
  EXPECT_LE(worst_evaluations, 60);
}

TEST(NewtonBracketed, SquareRootEndWithInfiniteSlope) {
  // f(y) = sqrt(y) - c has an infinite slope at y = 0 and a root at c^2; tiny c puts the root
  // right against the singular end.
  for (double c : {0.5, 1e-3, 1e-6, 1e-9}) {
    int evaluations = 0;
    auto f = [&](double y, double& d) {
      ++evaluations;
      d = 0.5 / std::sqrt(y);
      return std::sqrt(y) - c;
    };
    const double x = newton_bracketed(f, 0.0, -c, 1.0, 1 - c, 2 * kEps, 1e-300);
    EXPECT_NEAR(x, c * c, 8 * kEps * c * c) << c;
    EXPECT_LT(evaluations, k_newton_max_evaluations) << c;
  }
}

TEST(NewtonBracketed, FlatStretchesAndKinksStillConverge) {
  // Zero slope on a stretch of the bracket (Newton undefined there), and a kink at the root.
  auto flat = [](double x, double& d) {
    d = x < 0 ? 0.0 : 3 * x * x;
    return x < 0 ? -1.0 : x * x * x - 0.125;
  };
  EXPECT_NEAR(newton_bracketed(flat, -4.0, -1.0, 1.0, 0.875, 2 * kEps, 1e-300), 0.5, 1e-15);
  auto kink = [](double x, double& d) {
    d = x < 0.3 ? 1.0 : 100.0;
    return x < 0.3 ? x - 0.3 : 100 * (x - 0.3);
  };
  EXPECT_NEAR(newton_bracketed(kink, 0.0, -0.3, 1.0, 70.0, 2 * kEps, 1e-300), 0.3, 1e-15);
}

TEST(NewtonBracketed, ZeroAtAnEndAndEitherOrientation) {
  auto line = [](double x, double& d) {
    d = -2;
    return 1 - 2 * x;
  };
  EXPECT_EQ(newton_bracketed(line, 0.5, 0.0, 2.0, -3.0, 2 * kEps, 0.0), 0.5);
  EXPECT_EQ(newton_bracketed(line, -1.0, 3.0, 0.5, 0.0, 2 * kEps, 0.0), 0.5);
  EXPECT_NEAR(newton_bracketed(line, -1.0, 3.0, 2.0, -3.0, 2 * kEps, 0.0), 0.5, 1e-16);
}

TEST(NewtonBracketed, FloatStopsAtItsOwnResolution) {
  auto cubic = [](float x, float& d) {
    d = 3 * x * x - 2;
    return x * x * x - 2 * x - 5;  // root 2.0945515
  };
  const float x = newton_bracketed(cubic, 2.0f, -1.0f, 3.0f, 16.0f, 2 * 1.1920929e-7f, 0.0f);
  EXPECT_NEAR(x, 2.0945514815f, 4e-7f);
}

}  // namespace
}  // namespace tendril::math
