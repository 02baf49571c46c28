// A DC gearmotor driving a position, for closed-loop tests of the joint controller.
//
//   tau * w' + w = K * (u - u_load),   theta' = w
//
// u is the applied voltage (V) or velocity command, w the axis speed, theta its angle. The
// plant is advanced exactly over each sub-step with u held (zero-order hold), so the only
// approximation is the hold itself; it is sampled every sub-step (1e-4 s) so that overshoot
// and settling are measured between the controller's samples too.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace tendril::control::test {

struct MotorPlant {
  double tau_s;          // mechanical time constant (s)
  double gain;           // K: steady speed per unit of input ((rad/s)/V, or 1 for a servo)
  double theta = 0;      // position
  double omega = 0;      // speed
  double u_load = 0;     // input-referred load (friction, gravity), same unit as u
  bool blocked = false;  // held still (an obstacle): omega = 0 whatever u is

  void advance(double u, double h) {
    if (blocked) {
      omega = 0;
      return;
    }
    const double w_ss = gain * (u - u_load);
    const double a = std::exp(-h / tau_s);
    theta += w_ss * h + (omega - w_ss) * tau_s * (1 - a);
    omega = w_ss + (omega - w_ss) * a;
  }
};

// The worm arm's axis as seen from its motor voltage: 24 V gives the unloaded axis speed of
// eq. 1 (28 rpm at the gearbox through 40:24, 1.759 rad/s), and a 50 ms mechanical time
// constant is assumed for the small 24 V gearmotor (the paper gives none).
inline MotorPlant worm_axis_plant() {
  return MotorPlant{0.05, (28.0 * 2.0 * M_PI / 60.0) * 24.0 / 40.0 / 24.0};
}

// One sample of a closed-loop run, at sub-step resolution.
struct Sample {
  double t_s;
  double setpoint;
  double theta;
  double u;
};

// Runs `controller(t, setpoint, measurement, v_ff) -> u` every `ctrl_dt_s`, the plant every
// `substep_s` in between, for `duration_s`. `reference(t, p, v)` gives the setpoint and its
// velocity; `on_step(t, plant)` may change the plant (block it, load it) before each cycle.
inline std::vector<Sample> simulate(
    MotorPlant& plant, double duration_s, double ctrl_dt_s,
    const std::function<void(double, double&, double&)>& reference,
    const std::function<double(double, double, double, double)>& controller,
    const std::function<void(double, MotorPlant&)>& on_step = nullptr, double substep_s = 1e-4) {
  std::vector<Sample> out;
  const long n_sub = std::lround(ctrl_dt_s / substep_s);
  const long cycles = std::lround(duration_s / ctrl_dt_s);
  out.reserve(static_cast<std::size_t>(cycles * n_sub));
  for (long k = 0; k < cycles; ++k) {
    const double t = k * ctrl_dt_s;
    if (on_step) on_step(t, plant);
    double r = 0, v = 0;
    reference(t, r, v);
    const double u = controller(t, r, plant.theta, v);
    for (long j = 0; j < n_sub; ++j) {
      plant.advance(u, substep_s);
      out.push_back(Sample{t + (j + 1) * substep_s, r, plant.theta, u});
    }
  }
  return out;
}

struct StepMetrics {
  double overshoot;   // (max - target) / step, >= 0
  double settling_s;  // last time |theta - target| > band * |step|, from the step
  double final_error;
};

// Metrics of a step from `start` to `target` taken at t = 0.
inline StepMetrics step_metrics(const std::vector<Sample>& s, double start, double target,
                                double band = 0.02) {
  const double step = target - start;
  double peak = 0;
  double settle = 0;
  for (const Sample& x : s) {
    const double rel = (x.theta - start) / step;  // 0 -> 1
    peak = std::max(peak, rel);
    if (std::fabs(x.theta - target) > band * std::fabs(step)) settle = x.t_s;
  }
  return StepMetrics{std::max(0.0, peak - 1), settle, s.back().theta - target};
}

}  // namespace tendril::control::test
