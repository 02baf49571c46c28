// The RC-servo gripper (section 3.2 of the paper): open or closed, by the servo's pulse width.
//
// The pulse widths are parameters (gripper_open_us, gripper_close_us) because they depend on
// the servo and on how the gripper is mounted on its horn. Until the first command no pulses
// are sent (the servo stays limp where it is).
#pragma once

#include "tendril/controller/params.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace controller {

class Gripper {
 public:
  // The pulse width (us) that opens (close = false) or closes the gripper, and remembers it.
  template <typename T>
  u16 command(bool close, const Params<T>& p) {
    closed_ = close;
    driven_ = true;
    const T us = close ? p[ParamId::GripperCloseUs] : p[ParamId::GripperOpenUs];
    return static_cast<u16>(us + static_cast<T>(0.5));
  }

  bool closed() const { return closed_; }
  bool driven() const { return driven_; }

 private:
  bool closed_ = false;
  bool driven_ = false;
};

}  // namespace controller
}  // namespace tendril
