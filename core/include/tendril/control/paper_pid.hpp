// The worm-drive paper's joint controller, kept as a baseline to compare against.
//
// Section 7.9 gives the PID as
//
//   e_p = theta_M - Phi;  h = T_now - T_last;  de/dt = (e_p - e_last) / h;
//   e_i = e_p + e_i;      U = kp e_p + ki e_i + kd de/dt
//
// and sections 7.6 and 8.2 say it ran with ki = 0 (a PD) at about 100 Hz (section 9.6), its
// output being a motor velocity command sent through the L298N's PWM. Three things in it are
// wrong or fragile (docs/control.md):
//   1. the error's sign: with e = measured - target a positive gain is positive feedback,
//      unless the motor's wiring happens to invert it. PaperPid takes e = Phi - theta_M, the
//      convention of the whole core (a positive output drives the measurement up);
//   2. the integral sums e without h, so ki's effect scales with the loop rate (kept here, it
//      is what the paper's ki means; harmless with its ki = 0);
//   3. the derivative acts on the error, so every setpoint step kicks the output by
//      kd * step / h, and the unfiltered difference amplifies encoder quantisation (kept).
// It has no limits and no anti-windup. Pid (pid.hpp) is the controller to use;
// paper_pd_gains() configures Pid like the paper's PD (ki = 0, no filter) for fair baselines.
#pragma once

#include "tendril/control/pid.hpp"
#include "tendril/port/math.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace control {

// The paper's loop period: the Mega's update rate of about 100 Hz (section 9.6).
template <typename T>
constexpr T paper_loop_period_s() {
  return static_cast<T>(0.01);
}

// Pid gains that reproduce the paper's PD: kp (U / Y), kd (U s / Y), no integral, no
// derivative filter, no rate limit, no feed-forward, the output limited to +-out_limit (U).
// The one difference left is the derivative on the measurement rather than on the error.
template <typename T>
constexpr PidGains<T> paper_pd_gains(T kp, T kd, T out_limit) {
  return PidGains<T>{kp,
                     static_cast<T>(0),
                     kd,
                     static_cast<T>(0),
                     -out_limit,
                     out_limit,
                     static_cast<T>(0),
                     static_cast<T>(0),
                     static_cast<T>(0),
                     false};
}

// Section 7.9's PID with the sign corrected (e = target - measured) and nothing else changed.
template <typename T>
class PaperPid {
 public:
  constexpr PaperPid(T kp, T ki, T kd) : kp_(kp), ki_(ki), kd_(kd) {}

  // The paper's reset: last error and error sum to zero.
  void reset() {
    e_last_ = 0;
    e_sum_ = 0;
  }

  // One cycle with time step h_s (s). Returns U. A non-positive or non-finite h_s (the paper
  // does not guard against it) returns the last U and sets last_status() to InvalidArgument.
  T step(T target, T measured, T h_s) {
    if (!(h_s > 0) || !math::isfinite(h_s) || !math::isfinite(target) ||
        !math::isfinite(measured)) {
      status_ = Status::InvalidArgument;
      return u_;
    }
    status_ = Status::Ok;
    const T e = target - measured;
    const T de_dt = (e - e_last_) / h_s;
    e_last_ = e;
    e_sum_ = e + e_sum_;  // no h: as printed
    u_ = e * kp_ + e_sum_ * ki_ + de_dt * kd_;
    return u_;
  }

  Status last_status() const { return status_; }

 private:
  T kp_;
  T ki_;
  T kd_;
  T e_last_ = 0;
  T e_sum_ = 0;
  T u_ = 0;
  Status status_ = Status::Ok;
};

}  // namespace control
}  // namespace tendril
