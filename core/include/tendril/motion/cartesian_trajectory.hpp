// A Cartesian path with a timing: the endpoint target as a function of time.
//
// Sampled by time, never by index, so the controller can evaluate it at any rate (the paper
// read its 500-point circle out of an array at "the appropriate time-index"; here 100 Hz and
// 1 kHz see the same curve). Two timings:
//
//  - SCurve: each segment starts and ends at rest with a jerk-limited, time-optimal speed
//    profile along its arc length (rest_to_rest.hpp) under the path speed, acceleration and
//    jerk limits. A polyline stops at every vertex, so a square's corners are met exactly.
//  - ConstantSpeed: the arc length grows at the path speed from t = 0 (the paper's circle
//    study: one revolution every 2 s from the first sample). Only a line or a circle; a
//    target that starts moving at speed is what the paper's tracking test asks for.
#pragma once

#include "tendril/math/vec.hpp"
#include "tendril/motion/axis_profile.hpp"
#include "tendril/motion/path.hpp"
#include "tendril/motion/rest_to_rest.hpp"
#include "tendril/port/math.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace motion {

enum class Timing : u8 {
  SCurve = 0,
  ConstantSpeed = 1,
};

// Speed, acceleration and jerk along the path (m/s, m/s^2, m/s^3).
template <typename T>
struct PathLimits {
  T speed;
  T accel;
  T jerk;
};

template <typename T, usize Cap>
class CartesianTrajectory {
 public:
  // Plans the timing of `path`. InvalidArgument for non-positive or non-finite limits, or
  // ConstantSpeed on a polyline.
  Status plan(const Path<T, Cap>& path, Timing timing, const PathLimits<T>& limits) {
    path_ = path;
    timing_ = timing;
    limits_ = limits;
    duration_ = 0;
    cached_segment_ = k_no_segment;
    cached_length_ = -1;
    if (!(math::isfinite(limits.speed) && limits.speed > 0)) return Status::InvalidArgument;
    if (timing == Timing::ConstantSpeed) {
      if (path.kind == PathKind::Polyline) return Status::InvalidArgument;
      duration_ = path.length() / limits.speed;
      return Status::Ok;
    }
    if (!(math::isfinite(limits.accel) && limits.accel > 0 && math::isfinite(limits.jerk) &&
          limits.jerk > 0))
      return Status::InvalidArgument;
    const usize n = path.segments();
    for (usize k = 0; k < n; ++k) {
      T d;
      if (k == 0) {
        // The first segment's profile is kept: a motion's first sample, in a control cycle,
        // then needs no planning. The others only need their durations here, which skips
        // integrating their knots (a third of the cost of a profile on the Mega).
        cached_length_ = path.segment_length(0);
        rest_to_rest(static_cast<T>(0), cached_length_, axis_limits(), cached_profile_);
        cached_segment_ = 0;
        d = cached_profile_.duration;
      } else if (path.segment_length(k) == cached_length_) {
        d = cached_profile_.duration;  // a side as long as the first: the same profile
      } else {
        d = rest_to_rest_duration(path.segment_length(k), axis_limits());
      }
      segment_end_[k] = duration_ + d;
      duration_ = segment_end_[k];
    }
    return Status::Ok;
  }

  T duration() const { return duration_; }
  const Path<T, Cap>& path() const { return path_; }
  Timing timing() const { return timing_; }
  const PathLimits<T>& limits() const { return limits_; }

  // Endpoint target (m) at time t (s); before 0 the start, after the end the end.
  Vec3<T> position(T t) const {
    if (timing_ == Timing::ConstantSpeed) {
      const T s = math::clamp(t, static_cast<T>(0), duration_) * limits_.speed;
      return path_.point_on_segment(0, s);
    }
    const usize n = path_.segments();
    if (n == 0) return path_.start();
    if (!(t > 0)) return path_.point_on_segment(0, 0);
    T t0 = 0;
    for (usize k = 0; k < n; ++k) {
      if (t <= segment_end_[k] || k + 1 == n) {
        const AxisProfile<T>& p = segment_profile(k);
        const T local = math::min(t - t0, p.duration);
        return path_.point_on_segment(k, p.at(local).p);
      }
      t0 = segment_end_[k];
    }
    return path_.point_on_segment(n - 1, path_.segment_length(n - 1));
  }

 private:
  AxisLimits<T> axis_limits() const { return AxisLimits<T>{limits_.speed, limits_.accel, limits_.jerk}; }

  // The speed profile of segment k, planned once while the trajectory stays on that segment:
  // planning it is most of the cost of a sample (on the Mega some 35 000 cycles, in the cycle
  // that enters the segment), and a trajectory is sampled segment after segment. A profile
  // depends on the segment's length alone (every segment starts at arc length 0), so the next
  // segment of the same length (a square's sides) reuses it.
  const AxisProfile<T>& segment_profile(usize k) const {
    if (cached_segment_ != k) {
      const T len = path_.segment_length(k);
      if (!(len == cached_length_)) {
        rest_to_rest(static_cast<T>(0), len, axis_limits(), cached_profile_);
        cached_length_ = len;
      }
      cached_segment_ = k;
    }
    return cached_profile_;
  }

  static constexpr usize k_no_segment = Cap + 1;

  Path<T, Cap> path_{};
  Timing timing_ = Timing::SCurve;
  PathLimits<T> limits_{};
  T duration_ = 0;
  T segment_end_[Cap > 1 ? Cap : 1] = {};  // s, cumulative end time of each segment
  mutable AxisProfile<T> cached_profile_{};
  mutable usize cached_segment_ = k_no_segment;
  mutable T cached_length_ = -1;  // the length cached_profile_ is for (m); -1 = none
};

}  // namespace motion
}  // namespace tendril
