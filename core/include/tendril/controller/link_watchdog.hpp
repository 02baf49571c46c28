// LinkTimeout 515: the time since the host last sent anything, for the controllers' deadman
// (a host that crashes or loses its cable must not leave a motion unsupervised).
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace controller {

class LinkWatchdog {
 public:
  void feed(u32 now_us) { last_us_ = now_us; }
  u32 silence_us(u32 now_us) const { return now_us - last_us_; }  // wraps like the clock

 private:
  u32 last_us_ = 0;
};

}  // namespace controller
}  // namespace tendril
