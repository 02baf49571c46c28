// Online trajectory generation for N axes: jerk-limited, time-optimal, synchronised.
//
// The shape follows Ruckig: plain input/output structs and one call per control cycle,
//
//   motion::Generator<double, 3> otg(0.001);            // 1 kHz
//   while (otg.update(input, output) == motion::Result::Working) {
//     apply(output.new_position);
//     output.pass_to_input(input);
//   }
//
// and an offline calculate() that returns the whole trajectory, to be sampled at any time.
// With synchronisation (the default) every axis finishes at the same time: the slowest axis
// moves time-optimally and the others take the same duration with a lower cruise velocity.
// Time is always an argument; nothing is allocated.
#pragma once

#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/scurve.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace motion {

template <typename T, usize N>
struct Input {
  T current_position[N];
  T current_velocity[N];
  T current_acceleration[N];
  T target_position[N];
  T target_velocity[N];  // target acceleration is zero
  T max_velocity[N];
  T max_acceleration[N];
  T max_jerk[N];
  bool synchronize;  // finish all axes together
};

template <typename T, usize N>
struct Trajectory {
  AxisProfile<T> axis[N];
  T duration;  // s, the latest axis's end

  // State of every axis at time t (s) from the start of the trajectory.
  void at_time(T t, T (&p)[N], T (&v)[N], T (&a)[N]) const {
    for (usize i = 0; i < N; ++i) {
      const AxisState<T> s = axis[i].at(t);
      p[i] = s.p;
      v[i] = s.v;
      a[i] = s.a;
    }
  }
};

// Why a calculation failed: the status, and for input errors which axis and what.
struct CalculationError {
  Status status;
  u8 axis;  // 0-based, meaningful when status != Ok
  AxisFault fault;
};

namespace detail {

template <typename T, usize N>
inline AxisInput<T> axis_input(const Input<T, N>& in, usize i) {
  return AxisInput<T>{{in.current_position[i], in.current_velocity[i], in.current_acceleration[i]},
                      in.target_position[i],
                      in.target_velocity[i],
                      {in.max_velocity[i], in.max_acceleration[i], in.max_jerk[i]}};
}

// One axis of a calculation: its input, checked and clamped onto its limits, and its family.
template <typename T>
struct AxisPlan {
  AxisInput<T> input;
  Family<T> family;
};

// Fits every axis but `exempt` to `duration`; false if one cannot meet it. With `blocked`,
// every axis is tried and those that cannot are marked there.
template <typename T, usize N>
inline bool fit_all(const AxisPlan<T> (&plan)[N], T duration, usize exempt,
                    Trajectory<T, N>& out, bool* blocked = nullptr) {
  bool all = true;
  for (usize i = 0; i < N; ++i) {
    T vp;
    if (i == exempt || fit_profile(plan[i].input, plan[i].family, duration, out.axis[i], vp))
      continue;
    all = false;
    if (!blocked) return false;
    blocked[i] = true;
  }
  out.duration = duration;
  return all;
}

}  // namespace detail

// Computes the trajectory for `in`. On failure `out` is unspecified.
template <typename T, usize N>
inline CalculationError calculate(const Input<T, N>& in, Trajectory<T, N>& out) {
  detail::AxisPlan<T> plan[N];
  detail::Candidate<T> fastest[N];
  usize slowest = 0;
  for (usize i = 0; i < N; ++i) {
    const AxisInput<T> a = detail::axis_input(in, i);
    const AxisFault fault = detail::validate(a);
    if (fault != AxisFault::None)
      return CalculationError{Status::InvalidArgument, static_cast<u8>(i), fault};
    plan[i].input = detail::clamped(a);
    plan[i].family = detail::family_of(plan[i].input);
    if (!detail::fastest(plan[i].family, fastest[i]))
      return CalculationError{Status::Infeasible, static_cast<u8>(i), AxisFault::NoProfile};
    if (fastest[i].time > fastest[slowest].time) slowest = i;
  }
  // Each axis's time-optimal profile, built only where it is kept: all of them unless
  // synchronising, else the slowest one's, whose duration the others take.
  const bool sync = in.synchronize && N > 1;
  out.duration = 0;
  for (usize i = 0; i < N; ++i) {
    if (sync && i != slowest) continue;
    const detail::AxisPlan<T>& p = plan[i];
    detail::build(p.input.start, detail::halves(p.family, fastest[i].vp), fastest[i].cruise,
                  out.axis[i]);
    out.duration = math::max(out.duration, out.axis[i].duration);
  }
  if (!sync) return CalculationError{Status::Ok, 0, AxisFault::None};

  // Synchronise. Usually every other axis can take the slowest one's duration. An axis that
  // starts or ends moving may have that duration blocked; a blocked interval of durations can
  // only end at the duration of another profile of that axis's family (scurve.hpp). So the
  // durations of the profiles of every axis found blocked so far are tried in ascending
  // order, the axes blocked at each adding theirs. Should none fit (crossings of the distance
  // too close together to be told apart), longer durations are searched, doubling the
  // extension, then bisected back.
  const T t_opt = out.duration;
  bool blocked[N] = {};
  if (detail::fit_all(plan, t_opt, slowest, out, blocked))
    return CalculationError{Status::Ok, 0, AxisFault::None};
  T cands[detail::k_max_candidates * N];
  usize nc = 0;
  bool listed[N] = {};
  const T nudge = static_cast<T>(1) + static_cast<T>(64) * math::epsilon<T>();
  T t = t_opt;
  for (usize tries = 0; tries <= detail::k_max_candidates * N; ++tries) {
    for (usize i = 0; i < N; ++i) {
      if (!blocked[i] || listed[i]) continue;
      listed[i] = true;
      T c[detail::k_max_candidates];
      const usize k = detail::candidate_durations(detail::axis_input(in, i), c);
      for (usize j = 0; j < k; ++j)
        if (c[j] > t) cands[nc++] = c[j];
    }
    usize next = nc;  // the shortest candidate after t
    for (usize j = 0; j < nc; ++j)
      if (cands[j] > t && (next == nc || cands[j] < cands[next])) next = j;
    if (next == nc) break;
    t = cands[next];
    for (usize i = 0; i < N; ++i) blocked[i] = false;
    if (detail::fit_all(plan, t * nudge, N, out, blocked))  // N: no axis is exempt any more
      return CalculationError{Status::Ok, 0, AxisFault::None};
  }
  T lo = t_opt, hi = t_opt;
  T step = t_opt * static_cast<T>(1e-6) + static_cast<T>(1e-9f);
  bool ok = false;
  for (int k = 0; k < 60 && !ok; ++k) {
    lo = hi;
    hi = t_opt + step;
    step *= 2;
    ok = detail::fit_all(plan, hi, N, out);
  }
  if (!ok) return CalculationError{Status::Infeasible, static_cast<u8>(slowest), AxisFault::NoProfile};
  for (int k = 0; k < 50; ++k) {
    const T mid = (lo + hi) / 2;
    if (!(mid > lo && mid < hi)) break;
    if (detail::fit_all(plan, mid, N, out))
      hi = mid;
    else
      lo = mid;
  }
  detail::fit_all(plan, hi, N, out);  // met before: the same numbers meet it again
  return CalculationError{Status::Ok, 0, AxisFault::None};
}

enum class Result : u8 {
  Working = 0,   // the trajectory goes on
  Finished = 1,  // the target is reached at this cycle
  Error = 2,     // the input is invalid or infeasible: see Generator::error()
};

template <typename T, usize N>
struct Output {
  T new_position[N];
  T new_velocity[N];
  T new_acceleration[N];
  T time;               // s since the current trajectory was calculated
  bool new_calculation;  // this cycle started a new trajectory
  Trajectory<T, N> trajectory;

  // Feeds the new state back as the next cycle's current state.
  void pass_to_input(Input<T, N>& in) const {
    for (usize i = 0; i < N; ++i) {
      in.current_position[i] = new_position[i];
      in.current_velocity[i] = new_velocity[i];
      in.current_acceleration[i] = new_acceleration[i];
    }
  }
};

template <typename T, usize N>
class Generator {
 public:
  explicit Generator(T cycle_s) : cycle_s_(cycle_s), have_(false), error_{Status::Ok, 0, AxisFault::None} {}

  // One control cycle: recalculates when the input's targets or limits changed (or the state
  // was not fed back), then advances by the cycle time and samples.
  Result update(const Input<T, N>& in, Output<T, N>& out) {
    if (!have_ || changed(in, out)) {
      error_ = calculate(in, out.trajectory);
      if (error_.status != Status::Ok) {
        have_ = false;
        return Result::Error;
      }
      last_ = in;
      have_ = true;
      out.time = 0;
      out.new_calculation = true;
    } else {
      out.new_calculation = false;
    }
    out.time += cycle_s_;
    out.trajectory.at_time(out.time, out.new_position, out.new_velocity, out.new_acceleration);
    if (out.time >= out.trajectory.duration) {
      // Land exactly on the target state.
      for (usize i = 0; i < N; ++i) {
        const AxisState<T> e = out.trajectory.axis[i].at(out.trajectory.duration);
        if (last_.target_velocity[i] == 0) {
          out.new_position[i] = e.p;
          out.new_velocity[i] = 0;
          out.new_acceleration[i] = 0;
        }
      }
      return Result::Finished;
    }
    return Result::Working;
  }

  const CalculationError& error() const { return error_; }
  T cycle_s() const { return cycle_s_; }

 private:
  // True when the input is not the continuation of the running trajectory.
  bool changed(const Input<T, N>& in, const Output<T, N>& out) const {
    if (in.synchronize != last_.synchronize) return true;
    for (usize i = 0; i < N; ++i) {
      if (in.target_position[i] != last_.target_position[i] ||
          in.target_velocity[i] != last_.target_velocity[i] ||
          in.max_velocity[i] != last_.max_velocity[i] ||
          in.max_acceleration[i] != last_.max_acceleration[i] ||
          in.max_jerk[i] != last_.max_jerk[i])
        return true;
      if (in.current_position[i] != out.new_position[i] ||
          in.current_velocity[i] != out.new_velocity[i] ||
          in.current_acceleration[i] != out.new_acceleration[i])
        return true;
    }
    return false;
  }

  T cycle_s_;
  bool have_;
  Input<T, N> last_;
  CalculationError error_;
};

}  // namespace motion
}  // namespace tendril
