// The RC-servo gripper (section 3.2): a pulse width sets the jaw opening, which the servo
// reaches at a limited slew rate.
//
// closed_us maps to fully closed, open_us to max_opening_m, linearly in between (pulses
// beyond the pair are clamped). A pulse of 0, or one outside the servo's valid range, means
// no signal: the servo goes limp and the jaws stay where they are; so they do when the 24 V
// supply (which feeds the servo's 5 V buck converter) is off.
//
// An object can be placed between the jaws. Closing then stops at its width; the object is
// held while the jaws rest on it with the servo still closing, and only then does its mass
// load the arm. Once gripped, opening past its width releases it, and it is gone.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril::sim {

struct GripperParams {
  double mass_kg;           // carried at the endpoint (in the arm's mass model)
  u16 closed_us;            // pulse for fully closed
  u16 open_us;              // pulse for fully open
  u16 min_valid_us;         // shorter pulses are ignored (no signal)
  u16 max_valid_us;         // longer pulses are ignored
  double max_opening_m;     // jaw opening at open_us
  double slew_m_s;          // opening rate the servo manages
  double initial_opening_m; // at power-up
};

// The commercial aluminium RC gripper of section 3.2 (160 g); travel and speed assumed.
GripperParams paper_gripper_params();

struct GripperState {
  double opening_m;
  double target_m;       // where the last valid pulse sends the jaws
  bool driven;           // valid pulses and power present
  bool is_open;          // at the full opening
  bool is_closed;        // at rest at the closed end of travel or on an object
  bool object_present;   // an object between the jaws
  bool holding;          // gripping the object: its mass loads the arm
  double object_width_m;
  double object_mass_kg;
};

class ServoGripper {
 public:
  explicit ServoGripper(const GripperParams& p = paper_gripper_params());

  void power_up();
  void command_us(u16 pulse_us);
  void step(double dt_s, bool powered);

  // An object of this width and mass between the jaws; refused (false) when the jaws are
  // already narrower than it.
  bool place_object(double width_m, double mass_kg);
  void remove_object();

  GripperState state() const;
  double held_mass_kg() const;
  const GripperParams& params() const { return p_; }

 private:
  double floor_m() const;  // how far the jaws can close now

  GripperParams p_;
  double opening_m_ = 0;
  double target_m_ = 0;
  bool signal_ = false;
  bool powered_ = true;
  bool object_ = false;
  bool gripped_ = false;  // the jaws have reached the object since it was placed
  double object_width_m_ = 0;
  double object_mass_kg_ = 0;
};

}  // namespace tendril::sim
