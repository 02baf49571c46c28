// A bracketed root of a smooth scalar function: Newton's method kept inside a bracket.
//
// The S-curve solvers (motion/scurve.hpp) find peak velocities as roots of piecewise-smooth
// functions whose pieces they know; on each piece the function is smooth (after a change of
// variable at a square-root end) and its derivative is cheap, so Newton converges in a few
// steps. Where Newton would leave the bracket or stalls, a bisection step is taken instead, so
// the bracket always shrinks and the loop ends. Everything is bounded; nothing is allocated.
#pragma once

#include "tendril/port/math.hpp"

namespace tendril {
namespace math {

// Largest number of evaluations newton_bracketed() makes.
constexpr int k_newton_max_evaluations = 100;

// A root of f on [lo, hi] (lo < hi) where f(lo) = flo and f(hi) = fhi do not have the same
// sign. `f(y, df)` returns f(y) and stores f'(y) in df. Starts from the secant point; stops
// when f is exactly zero, or a step or the bracket is at most rel |y| + abs wide (rel of a
// few machine epsilons: the last Newton step is then far more precise still). The result is
// always inside [lo, hi].
template <typename T, typename F>
inline T newton_bracketed(F f, T lo, T flo, T hi, T fhi, T rel, T abs) {
  if (flo == 0) return lo;
  if (fhi == 0) return hi;
  T neg = flo < 0 ? lo : hi;  // f(neg) < 0 < f(pos)
  T pos = flo < 0 ? hi : lo;
  T x = (lo * fhi - hi * flo) / (fhi - flo);
  if (!(x > lo && x < hi)) x = lo + (hi - lo) / 2;
  T step = hi - lo, prev_step = step;
  for (int it = 0; it < k_newton_max_evaluations; ++it) {
    T df = 0;
    const T fx = f(x, df);
    if (fx == 0) return x;
    if (fx < 0)
      neg = x;
    else
      pos = x;
    const T newton = fx / df;
    T next = x - newton;
    const T tol = rel * fabs(x) + abs;
    const T side = (next - neg) * (next - pos);  // negative strictly inside; NaN fails
    // Converged (next may round to x); an infinite slope gives a zero step and proves nothing.
    if (fabs(newton) <= tol && side <= 0 && isfinite(df)) return next;
    // Newton only while it lands strictly inside the bracket and at least halves the step
    // before last (NaN and infinite steps fail the first test).
    if (side < 0 && fabs(newton) <= fabs(prev_step) / 2) {
      prev_step = step;
      step = newton;
    } else {
      next = neg + (pos - neg) / 2;
      prev_step = step;
      step = next - x;
    }
    if (fabs(step) <= tol || fabs(pos - neg) <= tol) return next;
    x = next;
  }
  return x;
}

}  // namespace math
}  // namespace tendril
