// The quadrature Hall encoder and its 4-edge decoder.
#include "tendril/sim/hall_encoder.hpp"

#include <cmath>
#include <numbers>

namespace tendril::sim {
namespace {

// Sensor levels of quarter k: the Gray sequence 10, 11, 01, 00 (A leads B going forward).
EncoderLevels gray(i64 k) {
  const i64 r = ((k % 4) + 4) % 4;
  return EncoderLevels{r == 0 || r == 1, r == 1 || r == 2};
}

// Position of (A, B) in that sequence.
int gray_index(EncoderLevels l) {
  if (l.a) return l.b ? 1 : 0;
  return l.b ? 2 : 3;
}

bool apply(bool level, ChannelFault f) {
  switch (f) {
    case ChannelFault::StuckLow:
      return false;
    case ChannelFault::StuckHigh:
    case ChannelFault::Disconnected:
      return true;
    case ChannelFault::None:
      break;
  }
  return level;
}

}  // namespace

HallEncoder::HallEncoder(u32 pulses_per_rev, double phase0_cycles)
    : pulses_(pulses_per_rev > 0 ? pulses_per_rev : 1), phase0_(phase0_cycles) {}

i64 HallEncoder::quarter_of(double motor_rad) const {
  const double p = motor_rad * static_cast<double>(pulses_) / (2.0 * std::numbers::pi) + phase0_;
  return static_cast<i64>(std::floor(4.0 * p));
}

EncoderLevels HallEncoder::observe(i64 quarter) const {
  const EncoderLevels s = gray(quarter);
  return EncoderLevels{apply(s.a, fault_[0]), apply(s.b, fault_[1])};
}

EncoderLevels HallEncoder::sensor_levels() const { return gray(quarter_); }

void HallEncoder::power_up(double motor_rad) {
  quarter_ = quarter_of(motor_rad);
  observed_ = observe(quarter_);
  count_ = 0;
  illegal_ = 0;
  edges_ = 0;
}

void HallEncoder::decode(EncoderLevels next) {
  if (next.a == observed_.a && next.b == observed_.b) return;
  ++edges_;
  const int step = (gray_index(next) - gray_index(observed_) + 4) % 4;
  if (step == 1) {
    ++count_;
  } else if (step == 3) {
    --count_;
  } else {
    ++illegal_;
  }
  observed_ = next;
}

void HallEncoder::update(double motor_rad) {
  const i64 target = quarter_of(motor_rad);
  while (quarter_ != target) {
    quarter_ += target > quarter_ ? 1 : -1;
    decode(observe(quarter_));
  }
}

void HallEncoder::set_fault(Channel ch, ChannelFault f) {
  fault_[static_cast<usize>(ch)] = f;
  decode(observe(quarter_));
}

}  // namespace tendril::sim
