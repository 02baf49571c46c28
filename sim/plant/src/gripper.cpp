// The RC-servo gripper: pulse width to opening, slew, and an object between the jaws.
#include "tendril/sim/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace tendril::sim {
namespace {

constexpr double k_rest_tolerance_m = 1e-6;     // jaws within this of their goal are at rest
constexpr double k_release_margin_m = 0.5e-3;   // opening this far past the object lets go

}  // namespace

GripperParams paper_gripper_params() {
  GripperParams p{};
  p.mass_kg = 0.16;
  p.closed_us = 1000;
  p.open_us = 2000;
  p.min_valid_us = 500;
  p.max_valid_us = 2500;
  p.max_opening_m = 0.055;
  p.slew_m_s = 0.12;
  p.initial_opening_m = 0.055;
  return p;
}

ServoGripper::ServoGripper(const GripperParams& p) : p_(p) { power_up(); }

void ServoGripper::power_up() {
  opening_m_ = std::clamp(p_.initial_opening_m, 0.0, p_.max_opening_m);
  target_m_ = opening_m_;
  signal_ = false;
  powered_ = true;
}

void ServoGripper::command_us(u16 pulse_us) {
  if (pulse_us == 0 || pulse_us < p_.min_valid_us || pulse_us > p_.max_valid_us) {
    signal_ = false;
    return;
  }
  signal_ = true;
  const double lo = p_.closed_us, hi = p_.open_us;
  double f = hi != lo ? (static_cast<double>(pulse_us) - lo) / (hi - lo) : 0.0;
  f = std::clamp(f, 0.0, 1.0);
  target_m_ = f * p_.max_opening_m;
}

double ServoGripper::floor_m() const { return object_ ? object_width_m_ : 0.0; }

void ServoGripper::step(double dt_s, bool powered) {
  powered_ = powered;
  if (!powered_ || !signal_ || !(dt_s > 0)) return;
  const double goal = std::max(target_m_, floor_m());
  const double max_move = p_.slew_m_s * dt_s;
  opening_m_ += std::clamp(goal - opening_m_, -max_move, max_move);
  if (object_ && opening_m_ <= object_width_m_ + k_rest_tolerance_m) gripped_ = true;
  if (object_ && gripped_ && opening_m_ > object_width_m_ + k_release_margin_m) {
    object_ = false;  // released: the object drops away
    gripped_ = false;
  }
}

bool ServoGripper::place_object(double width_m, double mass_kg) {
  if (!(width_m >= 0) || !(mass_kg >= 0) || width_m > opening_m_ + k_rest_tolerance_m) return false;
  object_ = true;
  gripped_ = false;
  object_width_m_ = width_m;
  object_mass_kg_ = mass_kg;
  return true;
}

void ServoGripper::remove_object() {
  object_ = false;
  gripped_ = false;
}

GripperState ServoGripper::state() const {
  GripperState s{};
  s.opening_m = opening_m_;
  s.target_m = target_m_;
  s.driven = signal_ && powered_;
  s.object_present = object_;
  s.object_width_m = object_ ? object_width_m_ : 0.0;
  s.object_mass_kg = object_ ? object_mass_kg_ : 0.0;
  s.holding = object_ && opening_m_ <= object_width_m_ + k_rest_tolerance_m &&
              target_m_ < object_width_m_;
  s.is_open = opening_m_ >= p_.max_opening_m - k_rest_tolerance_m;
  s.is_closed = s.holding || opening_m_ <= k_rest_tolerance_m;
  return s;
}

double ServoGripper::held_mass_kg() const {
  const GripperState s = state();
  return s.holding ? s.object_mass_kg : 0.0;
}

}  // namespace tendril::sim
