// Helpers shared by the LingXtend servo axis tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tendril/sim/lingxtend/servo_axis.hpp"

namespace tendril::sim::lingxtend::test {

// An axis of the paper's arm, enabled, in `mode`, settled for 50 ms.
inline ServoAxis enabled_axis(int axis, DriveMode mode = DriveMode::Position) {
  ServoAxis a(paper_servo_params(axis));
  a.set_mode(mode);
  a.enable(true);
  a.run_us(50'000);
  return a;
}

// The measured position every `every_us` for `total_us`.
inline std::vector<double> record_position(ServoAxis& a, std::uint64_t total_us,
                                           std::uint64_t every_us) {
  std::vector<double> out;
  for (std::uint64_t t = 0; t < total_us; t += every_us) {
    a.run_us(every_us);
    out.push_back(a.state().measured_position);
  }
  return out;
}

// First time (s) the series crosses `level` going from below, or -1.
inline double first_crossing(const std::vector<double>& x, double level, double every_s) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] >= level) return static_cast<double>(i + 1) * every_s;
  }
  return -1;
}

// Moves `a` from `from` to `to` on a trapezoidal profile (`speed`, `accel`), a CSP target with
// its velocity feed-forward every 1 ms as the master's cycle sends them, then holds `to` for
// `dwell_us`. Calls `each(a)` after every cycle when given.
template <typename Each>
void move_trapezoid(ServoAxis& a, double from, double to, double speed, double accel,
                    std::uint64_t dwell_us, Each each) {
  const double cycle = 0.001;
  const double d = std::fabs(to - from), dir = to > from ? 1.0 : -1.0;
  double ta = speed / accel, da = 0.5 * accel * ta * ta;
  if (2 * da > d) ta = std::sqrt(d / accel), da = 0.5 * d, speed = accel * ta;
  const double tc = (d - 2 * da) / speed, total = 2 * ta + tc;
  for (double t = cycle; t < total + cycle; t += cycle) {
    const double tt = std::min(t, total);
    double s = 0, v = 0;
    if (tt < ta) {
      s = 0.5 * accel * tt * tt, v = accel * tt;
    } else if (tt < ta + tc) {
      s = da + speed * (tt - ta), v = speed;
    } else {
      const double r = total - tt;
      s = d - 0.5 * accel * r * r, v = accel * r;
    }
    a.set_setpoint(Setpoint{from + dir * s, dir * v, 0}, cycle);
    a.run_us(1000);
    each(a);
  }
  a.set_setpoint(Setpoint{to, 0, 0}, cycle);
  a.run_us(dwell_us);
}

inline void move_trapezoid(ServoAxis& a, double from, double to, double speed, double accel,
                           std::uint64_t dwell_us) {
  move_trapezoid(a, from, to, speed, accel, dwell_us, [](ServoAxis&) {});
}

}  // namespace tendril::sim::lingxtend::test
