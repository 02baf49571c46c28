// Gain scheduling: one PID whose gains change with a scheduled variable, segment by segment.
//
// The LingXtend paper controls its two rail sliders with a "segmented PID": the rail's
// distance is split into [0, 10], [10, 500] and [500, 1212] mm, each range with its own kp,
// ki and kd, to get both fast motion over the long rail and quick docking. GainSchedule holds
// N such segments over any scheduled variable x:
//
//     edge[0]        edge[1]              edge[2]                        edge[N]
//       |  gains[0]    |      gains[1]      |   ...       gains[N-1]       |
//       +--------------+--------------------+-------------------------------+--> x
//                  <-h-|-h->
//
// A segment is kept while x stays within h (the hysteresis) beyond its edges, so that x
// dithering on an edge does not make the gains chatter; once x is further out, the segment
// containing x is taken (an x exactly on an edge belongs to the segment above it). An x
// outside [edge[0], edge[N]] takes the end segment and is reported. Every switch goes through
// Pid::set_gains(), which re-initialises the integral so the output is continuous.
#pragma once

#include "tendril/control/pid.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace control {

template <typename T, usize N>
struct GainSchedule {
  static_assert(N >= 1, "a schedule needs at least one segment");
  T edge[N + 1];         // segment i covers [edge[i], edge[i + 1]) in x's unit, increasing
  PidGains<T> gains[N];  // the gains of each segment
  T hysteresis;          // h, in x's unit: 0 <= h < the narrowest segment's width
};

// Ok, or InvalidArgument if an edge is not finite, the edges do not increase strictly, the
// hysteresis is negative, not finite or not narrower than every segment, or gains are invalid.
template <typename T, usize N>
inline Status validate(const GainSchedule<T, N>& s) {
  if (!math::isfinite(s.hysteresis) || s.hysteresis < 0) return Status::InvalidArgument;
  for (usize i = 0; i <= N; ++i) {
    if (!math::isfinite(s.edge[i])) return Status::InvalidArgument;
  }
  for (usize i = 0; i < N; ++i) {
    if (!(s.edge[i + 1] - s.edge[i] > s.hysteresis)) return Status::InvalidArgument;
    if (!valid(s.gains[i])) return Status::InvalidArgument;
  }
  return Status::Ok;
}

// Which segment a scheduled value selects.
struct SegmentSelection {
  usize segment;      // 0..N-1
  bool out_of_range;  // x was below edge[0] or above edge[N]: the end segment was taken
  Status status;      // InvalidArgument for a non-finite x (the current segment is kept)
};

// The segment containing x, ignoring hysteresis (x on an edge: the segment above it).
template <typename T, usize N>
inline usize segment_containing(const GainSchedule<T, N>& s, T x) {
  usize i = 0;
  while (i + 1 < N && !(x < s.edge[i + 1])) ++i;
  return i;
}

// The segment for x when `current` is selected now: `current` while x is within the
// hysteresis of it, otherwise the segment containing x. `current` >= N is treated as no
// segment selected yet.
template <typename T, usize N>
inline SegmentSelection select_segment(const GainSchedule<T, N>& s, T x, usize current) {
  if (!math::isfinite(x)) {
    return SegmentSelection{current < N ? current : 0, false, Status::InvalidArgument};
  }
  const bool out_of_range = x < s.edge[0] || x > s.edge[N];
  if (current < N) {
    // [edge[i] - h, edge[i + 1] + h), the end segments unbounded outwards.
    const bool above_lo = current == 0 || !(x < s.edge[current] - s.hysteresis);
    const bool below_hi = current + 1 == N || x < s.edge[current + 1] + s.hysteresis;
    if (above_lo && below_hi) return SegmentSelection{current, out_of_range, Status::Ok};
  }
  return SegmentSelection{segment_containing(s, x), out_of_range, Status::Ok};
}

// A Pid whose gains follow a GainSchedule.
template <typename T, usize N>
class ScheduledPid {
 public:
  // Starts in the segment of `x0`. An invalid schedule (validate()) or a non-finite x0 leaves
  // the controller refusing every step with InvalidArgument and an output of 0.
  ScheduledPid(const GainSchedule<T, N>& s, T x0) : schedule_(s) {
    if (validate(s) != Status::Ok || !math::isfinite(x0)) {
      ok_ = false;
      status_ = Status::InvalidArgument;
      return;
    }
    selection_ = select_segment(s, x0, N);
    pid_.set_gains(s.gains[selection_.segment]);  // before any cycle: nothing to continue
  }

  // One cycle: selects the segment for the scheduled value x (switching gains without a
  // bump), then steps the Pid (see Pid::step). A non-finite x is refused like a bad dt: the
  // last output is held, nothing changes, and last_status() is InvalidArgument. An x out of the
  // schedule's range uses the end segment; last_selection().out_of_range reports it.
  T step(T x, T setpoint, T measurement, T dt_s, T v_ff = 0) {
    if (!ok_ || !math::isfinite(x) || !step_inputs_valid(setpoint, measurement, dt_s, v_ff)) {
      status_ = Status::InvalidArgument;
      return pid_.output();
    }
    const SegmentSelection sel = select_segment(schedule_, x, selection_.segment);
    if (sel.segment != selection_.segment) pid_.set_gains(schedule_.gains[sel.segment]);
    selection_ = sel;
    const T u = pid_.step(setpoint, measurement, dt_s, v_ff);
    status_ = pid_.last_status();
    return u;
  }

  usize segment() const { return selection_.segment; }
  const SegmentSelection& last_selection() const { return selection_; }
  const GainSchedule<T, N>& schedule() const { return schedule_; }
  Status last_status() const { return status_; }

  // The underlying controller, for reset(), manual mode and its terms.
  Pid<T>& pid() { return pid_; }
  const Pid<T>& pid() const { return pid_; }

 private:
  GainSchedule<T, N> schedule_;
  Pid<T> pid_;
  SegmentSelection selection_{0, false, Status::Ok};
  Status status_ = Status::Ok;
  bool ok_ = true;
};

// The LingXtend rail's three segments in SI units: x is a slider's position along the rail
// (m, from the rail's end at the fixed frame {A}), the PID's measurement too, and the output
// is the slider's velocity command to its servo drive (m/s). The edges are the paper's:
// 0, 10, 500 and 1212 mm. The paper gives no gains, so these are placeholders, to be tuned on
// the arm: a gentle, integrating segment for docking near the rail's end, stiffer ones over
// the long run. Every segment shares the limits (the servo's 1.5 m/s, 3 m/s^2 as the rate
// limit of the velocity command) so that a switch never changes them. Hysteresis 1 mm.
template <typename T>
constexpr GainSchedule<T, 3> lingxtend_rail_schedule() {
  // kp (1/s), ki (1/s^2), kd (-), tf (s), min, max (m/s), rate (m/s^2), kt (1/s), kff (-).
  // kff = 1 + kd: the servo follows its velocity command, and the derivative term's -kd v
  // must be made up for a zero ramp error.
  return GainSchedule<T, 3>{
      {static_cast<T>(0), static_cast<T>(0.010), static_cast<T>(0.500), static_cast<T>(1.212)},
      {PidGains<T>{static_cast<T>(6), static_cast<T>(20), static_cast<T>(0.05),
                   static_cast<T>(0.01), static_cast<T>(-1.5), static_cast<T>(1.5),
                   static_cast<T>(3), static_cast<T>(5), static_cast<T>(1.05), false},
       PidGains<T>{static_cast<T>(10), static_cast<T>(30), static_cast<T>(0.1),
                   static_cast<T>(0.01), static_cast<T>(-1.5), static_cast<T>(1.5),
                   static_cast<T>(3), static_cast<T>(5), static_cast<T>(1.1), false},
       PidGains<T>{static_cast<T>(8), static_cast<T>(20), static_cast<T>(0.1), static_cast<T>(0.01),
                   static_cast<T>(-1.5), static_cast<T>(1.5), static_cast<T>(3), static_cast<T>(5),
                   static_cast<T>(1.1), false}},
      static_cast<T>(0.001)};
}

}  // namespace control
}  // namespace tendril
