// The paper's inverse kinematics of the LingXtend arm (section III.A, step 3), kept as the
// reference the closed-form family is tested and benchmarked against.
//
// "We used joint variable a as the reference variable and traversed its range of values from
// 0 to 800 mm at 1 mm intervals. We then outputted the sequence of valid solutions." For each
// slider-1 position a on the grid: the parallel part from eq. 15 (the split from the height, C
// from eq. 1), then the serial part from eqs. 12-14 on both elbow branches, each candidate kept
// when it passes every limit. With the model's numbers the grid covers slider 1's whole travel
// (L - 2 e3 - gap_min = 800 mm). Equations as corrected in docs/kinematics.md: atan2 for eq.
// 12's atan, eq. 13's denominator 2 d2 (d3 + d4 cos theta3), eq. 15's d4 sin theta3.
//
// The output buffer's capacity is the caller's (a template size); nothing is allocated.
#pragma once

#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_ik.hpp"
#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace lingxtend {

template <typename T>
struct SweepOptions {
  T from_m;   // first slider-1 position
  T step_m;   // grid spacing
  u32 steps;  // grid points: from, from + step, ..., from + (steps - 1) step
};

// The paper's grid: 0 to 800 mm in 1 mm steps (801 points).
template <typename T>
constexpr SweepOptions<T> paper_sweep() {
  return SweepOptions<T>{static_cast<T>(0), static_cast<T>(0.001), 801};
}

template <typename T>
struct SweepSolution {
  Inputs<T> q;
  Elbow elbow;
};

struct SweepResult {
  Status status;  // Ok (possibly with no solution), InvalidArgument for a non-finite target
  usize count;    // solutions written
  usize found;    // solutions found (more than count when the buffer was too small)
};

// Every valid configuration on the grid, in grid order (Positive before Negative at a point).
template <typename T, usize N>
inline SweepResult sweep(const Model<T>& m, const Target<T>& t, SweepSolution<T> (&out)[N],
                         const SweepOptions<T>& opt = paper_sweep<T>()) {
  SweepResult res{Status::Ok, 0, 0};
  if (!all_finite(t.p_m) || !math::isfinite(t.pitch_rad) || !math::isfinite(t.roll_rad)) {
    res.status = Status::InvalidArgument;
    return res;
  }
  // Step 2 first, as it does not depend on a: eq. 15's first line gives the split b.
  const T z_c = t.p_m[2] - m.d4_m * math::sin(t.pitch_rad);
  const T rise = z_c - m.pivot_height_m - m.apex_height_m;
  const T w2 = m.link_m * m.link_m - rise * rise;
  if (!(w2 >= 0) || rise < 0) return res;
  const T spread = math::sqrt(w2);  // (b + e3 - e2) / 2
  const T b = static_cast<T>(2) * spread + m.gear_distance_m - m.slider_length_m;
  const T d3p = m.d3_m + m.d4_m * math::cos(t.pitch_rad);  // d3 + d4 cos(theta3)
  const T y = t.p_m[1] - m.apex_lateral_m;                 // y' (eq. 3: Y_C = e4)
  for (u32 k = 0; k < opt.steps; ++k) {
    const T a = opt.from_m + opt.step_m * static_cast<T>(k);
    // Eq. 15's second line with eq. 1's X_C (C above slider 1's gear).
    const T x_c = m.slider_length_m / static_cast<T>(2) + a + spread;
    const T x = t.p_m[0] - x_c;
    const T r2 = x * x + y * y;
    // Eq. 13: cos(theta2).
    const T c2 = (r2 - m.d2_m * m.d2_m - d3p * d3p) / (static_cast<T>(2) * m.d2_m * d3p);
    if (!(c2 >= static_cast<T>(-1) && c2 <= static_cast<T>(1))) continue;
    const T r = math::sqrt(r2);
    if (!(r > 0)) continue;
    // Eq. 14: the angle phi between the target direction and link d2.
    const T cphi = (d3p * d3p - r2 - m.d2_m * m.d2_m) / (static_cast<T>(-2) * m.d2_m * r);
    const T phi = detail::acos_clamped(cphi);
    const T gamma = math::atan2(y, x);
    const T theta2 = detail::acos_clamped(c2);
    const Elbow elbows[2] = {Elbow::Positive, Elbow::Negative};
    for (usize e = 0; e < 2; ++e) {
      // Eq. 12: theta1 = atan(y'/x') -+ phi for theta2 >= 0 / < 0.
      const T sign = e == 0 ? static_cast<T>(1) : static_cast<T>(-1);
      Inputs<T> q{{a, a + m.slider_length_m + b, math::wrap_angle(gamma - sign * phi),
                   sign * theta2, t.pitch_rad, t.roll_rad}};
      q[2] = detail::into_range(q[2], m.joint_rad[0]);
      if (enforce_limits(m, q).violated) continue;
      if (res.count < N) out[res.count++] = SweepSolution<T>{q, elbows[e]};
      ++res.found;
    }
  }
  return res;
}

}  // namespace lingxtend
}  // namespace tendril
