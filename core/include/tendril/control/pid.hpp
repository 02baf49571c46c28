// The joint controller: a PID with the protections a real actuator needs.
//
// The worm-drive paper's controller (section 7.9, paper_pid.hpp) is the textbook PID: it
// differentiates the error (a kick on every setpoint step), sums the error without the time
// step (so the integral gain changes meaning with the loop rate) and has none of the
// protections below. This one is the form industrial drives use:
//
//   r --->(+)-- e --+--> kp ------------------------------>[  +  ]-- v --> rate limit --+--> u
//          ^ -      |                                       ^ ^ ^        and [min, max] |
//          |        +--> ki -->(+)--> integral I -----------+ | |                       |
//          |                    ^  (paused while u is limited | |                       |
//          |                    |   in the direction of e)    | |                       |
//          |                    +-- kt <-- (u - v) <----------|-|-----------------------+
//          |                                                  | |
//   y -----+-----> -kd s / (tf_s s + 1) ----------------------+ |
//                                                               |
//   v_ff ----------> kff ---------------------------------------+
//
//   * error e = setpoint - measurement; a positive output drives the measurement up;
//   * the derivative acts on the measurement only, so a setpoint step moves the output by
//     kp * step and nothing more; it is low-passed (time constant tf_s) against encoder noise;
//   * the integral is held in output units, and is protected against windup twice: it does not
//     integrate while the output is limited in the direction the error would push it
//     (conditional integration), and it is pulled back by kt * (u - v) (back-calculation,
//     which unwinds it towards zero but never past it);
//   * the output is limited in value and, optionally, in rate of change;
//   * gain changes, manual -> automatic and resets are bumpless: the integral absorbs the
//     difference, so the output continues from where it was.
//
// Time is an argument: step() takes the period dt (s) of the cycle that just ended. A dt that
// is not positive and finite, or a NaN input, is refused: the last output is held and
// last_status() says InvalidArgument. Units are the caller's (for the worm arm: rad in, V out);
// every gain's unit follows from them and is listed in docs/control.md.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace control {

// Gains and limits of one PID. `Y` is the measurement's unit (rad, m), `U` the output's (V,
// m/s). Zero-initialisation gives a controller whose output is pinned at 0.
template <typename T>
struct PidGains {
  T kp;                // proportional gain (U / Y)
  T ki;                // integral gain (U / (Y s)); 0 = no integral action
  T kd;                // derivative gain on the measurement (U s / Y)
  T tf_s;              // time constant of the derivative's first-order low-pass (s); 0 = none
  T out_min;           // lowest output (U)
  T out_max;           // highest output (U), >= out_min
  T rate_limit_per_s;  // largest |du/dt| (U / s); 0 = unlimited
  T kt_per_s;          // back-calculation gain (1/s); 0 = conditional integration only
  T kff;               // velocity feed-forward gain (U s / Y), applied to step()'s v_ff
  bool unprotected_integrator;  // true only for baselines: no anti-windup at all
};

// Whether every gain is finite, non-negative where it must be, and out_min <= out_max.
template <typename T>
inline bool valid(const PidGains<T>& g) {
  return math::isfinite(g.kp) && math::isfinite(g.ki) && math::isfinite(g.kd) &&
         math::isfinite(g.tf_s) && math::isfinite(g.out_min) && math::isfinite(g.out_max) &&
         math::isfinite(g.rate_limit_per_s) && math::isfinite(g.kt_per_s) &&
         math::isfinite(g.kff) && !(g.kp < 0) && !(g.ki < 0) && !(g.kd < 0) && !(g.tf_s < 0) &&
         !(g.rate_limit_per_s < 0) && !(g.kt_per_s < 0) && !(g.out_max < g.out_min);
}

// Whether step() accepts these inputs: dt positive and finite, the others finite.
template <typename T>
inline bool step_inputs_valid(T setpoint, T measurement, T dt_s, T v_ff) {
  return dt_s > 0 && math::isfinite(dt_s) && math::isfinite(setpoint) &&
         math::isfinite(measurement) && math::isfinite(v_ff);
}

enum class PidMode : u8 {
  Automatic = 0,  // the output is computed from setpoint and measurement
  Manual = 1,     // the output is the value given to set_manual(); the state tracks it
};

// The parts of the last output, for logs, tuning and tests.
template <typename T>
struct PidTerms {
  T p;           // kp * e
  T i;           // the integral before this cycle's update (U)
  T d;           // -kd * filtered dy/dt
  T ff;          // kff * v_ff
  T unlimited;   // p + i + d + ff (automatic) or the manual output, before the limits (U)
  T output;      // after the rate limit and the output limits (U)
  bool limited;  // output != unlimited
};

template <typename T>
class Pid {
 public:
  // A controller with zero gains and limits [0, 0]: it outputs 0 until given gains.
  Pid() : gains_{}, terms_{} {}

  // A controller with these gains; if they are not valid() it outputs 0 and every step()
  // reports InvalidArgument until set_gains() succeeds.
  explicit Pid(const PidGains<T>& g) : gains_{}, terms_{} {
    if (valid(g)) {
      gains_ = g;
    } else {
      gains_ok_ = false;
      status_ = Status::InvalidArgument;
    }
  }

  // Replaces the gains without a bump: the integral is re-initialised so that, for the inputs
  // of the last cycle, the new gains give the output already applied. With ki = 0 what the
  // integral absorbed stays as a constant output bias until reset(). Invalid gains are
  // refused: InvalidArgument, the old gains stay.
  Status set_gains(const PidGains<T>& g) {
    if (!valid(g)) return Status::InvalidArgument;
    gains_ = g;
    gains_ok_ = true;
    filter_dt_s_ = 0;  // tf may have changed
    transfer();
    return Status::Ok;
  }

  const PidGains<T>& gains() const { return gains_; }

  // One control cycle. `setpoint` and `measurement` in Y, `dt_s` the time since the last
  // cycle (s), `v_ff` the setpoint's velocity (Y/s) for the feed-forward. Returns the output
  // (U). A non-positive or non-finite dt, or a non-finite input, returns the last output
  // unchanged, leaves the state untouched and sets last_status() to InvalidArgument.
  T step(T setpoint, T measurement, T dt_s, T v_ff = 0) {
    if (!gains_ok_ || !step_inputs_valid(setpoint, measurement, dt_s, v_ff)) {
      status_ = Status::InvalidArgument;
      return u_;
    }
    status_ = Status::Ok;
    const PidGains<T>& g = gains_;

    // Filtered derivative of the measurement, backward Euler of tf * d' + d = dy/dt: stable
    // for every tf >= 0 and dt > 0; tf = 0 is the plain backward difference.
    // The factor 1 / (tf + dt) is kept for the last dt (a fixed-rate loop divides once).
    if (has_measurement_) {
      if (!(dt_s == filter_dt_s_)) {
        filter_dt_s_ = dt_s;
        inv_filter_ = static_cast<T>(1) / (g.tf_s + dt_s);
      }
      dy_ = (g.tf_s * dy_ + (measurement - y_)) * inv_filter_;
    } else {
      dy_ = 0;  // no history yet: no derivative rather than a kick from an unknown past
    }
    y_ = measurement;
    has_measurement_ = true;

    const T e = setpoint - measurement;
    const T p = g.kp * e;
    const T d = -g.kd * dy_;
    const T ff = g.kff * v_ff;
    if (transfer_pending_) {
      i_ = u_ - (p + d + ff);
      transfer_pending_ = false;
    }
    const T unlimited = mode_ == PidMode::Manual ? manual_u_ : p + i_ + d + ff;

    T u = unlimited;
    if (g.rate_limit_per_s > 0) {
      const T du = g.rate_limit_per_s * dt_s;
      u = math::clamp(u, u_ - du, u_ + du);
    }
    u = math::clamp(u, g.out_min, g.out_max);

    terms_ = PidTerms<T>{p, i_, d, ff, unlimited, u, u != unlimited};

    if (mode_ == PidMode::Manual) {
      i_ = u - (p + d + ff);  // track, so that automatic starts from this output
    } else {
      // Conditional integration: no integrating further into a limit.
      const bool into_limit = (u < unlimited && e > 0) || (u > unlimited && e < 0);
      if (g.unprotected_integrator || !into_limit) i_ += g.ki * e * dt_s;
      if (!g.unprotected_integrator && g.kt_per_s > 0) {
        // Back-calculation, kt * dt capped at 1 (a one-cycle return to the limit). It unwinds
        // the integral towards zero but never reverses its sign: when kp * e alone exceeds the
        // limit (a large step, a blocked axis) the classic form drives the integral to
        // u - kp * e, far to the other side, and the axis runs the wrong way once released.
        const T c = math::min(g.kt_per_s * dt_s, static_cast<T>(1)) * (u - unlimited);
        if (c < 0 && i_ > 0) i_ = math::max(i_ + c, static_cast<T>(0));
        if (c > 0 && i_ < 0) i_ = math::min(i_ + c, static_cast<T>(0));
      }
    }
    u_ = u;
    e_ = e;
    v_ff_ = v_ff;
    has_inputs_ = true;
    return u_;
  }

  // Back to the state of a new controller, keeping the gains and the mode: no integral, no
  // derivative history, last output 0.
  void reset() {
    i_ = 0;
    dy_ = 0;
    y_ = 0;
    u_ = 0;
    e_ = 0;
    v_ff_ = 0;
    has_measurement_ = false;
    has_inputs_ = false;
    transfer_pending_ = false;
    terms_ = PidTerms<T>{};
  }

  // Bumpless start from an actuator already at `current_output` (U) with the plant at
  // `measurement` (Y): the next step() returns current_output (rate and output limits still
  // apply) and continues from there. Non-finite values are refused with InvalidArgument.
  Status reset(T measurement, T current_output) {
    if (!math::isfinite(measurement) || !math::isfinite(current_output)) {
      return Status::InvalidArgument;
    }
    reset();
    y_ = measurement;
    u_ = current_output;
    has_measurement_ = true;
    transfer_pending_ = true;
    return Status::Ok;
  }

  // Manual mode: from the next step() the output is `output` (U), within the rate and output
  // limits; the integral tracks it. Non-finite values are refused with InvalidArgument.
  Status set_manual(T output) {
    if (!math::isfinite(output)) return Status::InvalidArgument;
    manual_u_ = output;
    mode_ = PidMode::Manual;
    return Status::Ok;
  }

  // Back to automatic without a bump: the integral is re-initialised to the output applied.
  void set_automatic() {
    if (mode_ == PidMode::Automatic) return;
    mode_ = PidMode::Automatic;
    transfer();
  }

  PidMode mode() const { return mode_; }
  T output() const { return u_; }
  T integral() const { return i_; }                    // the integral term (U)
  const PidTerms<T>& terms() const { return terms_; }  // of the last accepted step()

  // Ok after an accepted step(); InvalidArgument after a refused one or with invalid gains.
  Status last_status() const { return status_; }

 private:
  // Re-initialises the integral so that the last cycle's inputs give the applied output.
  // Before the first cycle there is nothing to continue from (or reset(measurement, output)
  // has already arranged it for the next cycle).
  void transfer() {
    if (has_inputs_) i_ = u_ - (gains_.kp * e_ - gains_.kd * dy_ + gains_.kff * v_ff_);
  }

  PidGains<T> gains_;
  PidTerms<T> terms_;
  T i_ = 0;         // integral term (U)
  T dy_ = 0;        // filtered dy/dt (Y/s)
  T y_ = 0;         // last measurement (Y)
  T u_ = 0;         // last output (U)
  T e_ = 0;         // last error (Y)
  T v_ff_ = 0;      // last feed-forward velocity (Y/s)
  T manual_u_ = 0;  // manual output (U)
  T filter_dt_s_ = 0;  // the dt inv_filter_ is for (s); 0 = none yet
  T inv_filter_ = 0;   // 1 / (tf_s + filter_dt_s_) (1/s)
  PidMode mode_ = PidMode::Automatic;
  Status status_ = Status::Ok;
  bool gains_ok_ = true;
  bool has_measurement_ = false;   // y_ holds a measurement
  bool has_inputs_ = false;        // e_ and v_ff_ hold the last accepted cycle's
  bool transfer_pending_ = false;  // set the integral on the next step for a bumpless start
};

}  // namespace control
}  // namespace tendril
