// The Hall encoder on the back of each motor: two channels in quadrature, 11 pulses per motor
// turn on each, and the 4-edge count the firmware decodes from them.
//
// With the motor shaft at angle theta (rad) the sensor is at electrical phase
//   p = theta * pulses / (2 pi) + phase0   (cycles),   quarter k = floor(4 p)
// and the channels follow the Gray sequence k mod 4 = 0, 1, 2, 3 -> (A, B) = 10, 11, 01, 00:
// turning forward (theta increasing), A rises a quarter period before B ("A leads B").
//
// The count is what a decoder watching both pins sees: +1 for every forward transition of
// the observed (A, B) pair, -1 for every backward one, and an illegal transition (both pins
// changed at once) counted apart and ignored. So a fault on a pin acts on the count as on the
// hardware: a stuck channel leaves the other's edges, which alternate +1/-1 and cancel, and
// the count stops following the shaft. The count is zero at power-up and follows the motor
// angle (worm3dof_drive.hpp's counts_from_axis_angle, through the gear and belt ratios).
#pragma once

#include "tendril/port/types.hpp"

namespace tendril::sim {

enum class Channel : u8 { A = 0, B = 1 };

enum class ChannelFault : u8 {
  None = 0,
  StuckLow = 1,
  StuckHigh = 2,
  Disconnected = 3,  // lead off: the input's pull-up reads high
};

struct EncoderLevels {
  bool a;
  bool b;
};

class HallEncoder {
 public:
  HallEncoder() : HallEncoder(11, 0.125) {}
  HallEncoder(u32 pulses_per_rev, double phase0_cycles);

  // Power-up with the shaft at `motor_rad`: the count restarts at zero.
  void power_up(double motor_rad);

  // Follows the shaft to `motor_rad`, decoding every edge on the way.
  void update(double motor_rad);

  // A fault on one channel, applied at once (it may itself make an edge).
  void set_fault(Channel ch, ChannelFault f);
  ChannelFault fault(Channel ch) const { return fault_[static_cast<usize>(ch)]; }

  EncoderLevels levels() const { return observed_; }       // what the input pins read
  EncoderLevels sensor_levels() const;                     // what the sensor drives
  i32 count() const { return count_; }                     // decoded, 4 per pulse
  u32 illegal_transitions() const { return illegal_; }
  u64 edges() const { return edges_; }                     // transitions seen on the pins
  u32 pulses_per_rev() const { return pulses_; }

 private:
  i64 quarter_of(double motor_rad) const;
  EncoderLevels observe(i64 quarter) const;
  void decode(EncoderLevels next);

  u32 pulses_;
  double phase0_;
  i64 quarter_ = 0;
  EncoderLevels observed_{false, false};
  ChannelFault fault_[2] = {ChannelFault::None, ChannelFault::None};
  i32 count_ = 0;
  u32 illegal_ = 0;
  u64 edges_ = 0;
};

}  // namespace tendril::sim
