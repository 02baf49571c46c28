// The speed scale of a running motion: the fraction of its nominal speed the motion's time
// advances at (1 nominal, 0 stopped), changed along smooth ramps. A feed hold or a controlled
// stop ramps it to 0, resume back to 1: the motion slows along its own path rather than leave
// it. Shared by the worm-arm and LingXtend controllers.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace controller {

// The speed scale s: quintic ramps (zero slope and curvature at both ends) between values.
template <typename T>
class FeedScale {
 public:
  void set(T s) {
    s_ = s;
    from_ = s;
    to_ = s;
    t_ = 0;
    dur_ = 0;
  }

  // Ramps from the present value to `target` over `duration_s`.
  void ramp_to(T target, T duration_s) {
    from_ = s_;
    to_ = target;
    t_ = 0;
    dur_ = duration_s;
    if (!(duration_s > 0)) set(target);
  }

  // Advances by dt_s; returns s.
  T update(T dt_s) {
    if (t_ < dur_) {
      t_ += dt_s;
      const T u = math::min(t_ / dur_, static_cast<T>(1));
      const T w =
          u * u * u * (static_cast<T>(10) + u * (static_cast<T>(-15) + u * static_cast<T>(6)));
      s_ = from_ + (to_ - from_) * w;
      if (!(t_ < dur_)) s_ = to_;
    }
    return s_;
  }

  T value() const { return s_; }
  T target() const { return to_; }
  bool ramping() const { return t_ < dur_; }

 private:
  T s_ = 1;
  T from_ = 1;
  T to_ = 1;
  T t_ = 0;
  T dur_ = 0;
};

}  // namespace controller
}  // namespace tendril
