// Point mode: teleoperation by incremental steps of a stationary target (section 8.4 of the
// worm-drive paper: keys move the target in x, y or z; the arm follows).
//
// The commanded point chases the target along the straight line to it with its speed capped,
// its acceleration limited, and its speed low enough to stop on the target
// (v <= sqrt(2 a d), in its discrete form), so a key held down glides and a released key stops without overshoot.
// A new step while moving bends the motion smoothly: the velocity vector turns within the
// acceleration limit. Whether a target is acceptable (inside the workspace) is the arm's
// business: the caller asks before calling set_target().
#pragma once

#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace motion {

template <typename T>
class PointMode {
 public:
  // At rest at p (m).
  void reset(const Vec3<T>& p) {
    point_ = p;
    target_ = p;
    velocity_ = Vec3<T>::zero();
  }

  // The target after a step of `step_m` along axis 0, 1 or 2 (x, y, z); not applied.
  Vec3<T> stepped(usize axis, T step_m) const {
    Vec3<T> t = target_;
    if (axis < 3) t[axis] += step_m;
    return t;
  }

  void set_target(const Vec3<T>& p) { target_ = p; }

  // Holds the current point: the target becomes where the arm is braking to. Stops as fast as
  // the acceleration allows.
  void stop(T accel_m_s2) {
    const T speed = norm(velocity_);
    if (!(speed > 0)) {
      target_ = point_;
      return;
    }
    const T d = speed * speed / (2 * accel_m_s2);
    target_ = point_ + (d / speed) * velocity_;
  }

  // Advances by dt (s) with the speed cap (m/s) and acceleration (m/s^2); returns the new
  // commanded point.
  const Vec3<T>& update(T dt, T speed_cap, T accel) {
    if (!(dt > 0)) return point_;
    const Vec3<T> d = target_ - point_;
    const T dist = norm(d);
    const T dv_max = accel * dt;
    // Settle onto the target once within one cycle's worth of braking of it (a dt^2: 2 um at
    // 1 kHz and 2 m/s^2) and slow enough to stop in one cycle, so the approach ends instead of
    // dithering by rounding.
    if (dist <= accel * dt * dt && norm(velocity_) <= dv_max) {
      point_ = target_;
      velocity_ = Vec3<T>::zero();
      return point_;
    }
    // Desired velocity: towards the target, no faster than the cap, than stopping allows,
    // or than reaching it within this cycle.
    // (The stopping speed of the discrete braking sequence v, v - a dt, ... that covers at
    // most `dist`: v^2 / (2a) + v dt / 2 <= dist.)
    const T half = accel * dt / 2;
    T want = math::min(speed_cap, math::sqrt(2 * accel * dist + half * half) - half);
    want = math::min(want, dist / dt);
    const Vec3<T> desired = dist > 0 ? (want / dist) * d : Vec3<T>::zero();
    Vec3<T> dv = desired - velocity_;
    const T dv_norm = norm(dv);
    if (dv_norm > dv_max) dv = (dv_max / dv_norm) * dv;
    velocity_ = velocity_ + dv;
    point_ = point_ + dt * velocity_;
    return point_;
  }

  const Vec3<T>& point() const { return point_; }
  const Vec3<T>& target() const { return target_; }
  const Vec3<T>& velocity() const { return velocity_; }
  bool at_target() const { return point_[0] == target_[0] && point_[1] == target_[1] && point_[2] == target_[2]; }

 private:
  Vec3<T> point_{};
  Vec3<T> target_{};
  Vec3<T> velocity_{};
};

}  // namespace motion
}  // namespace tendril
