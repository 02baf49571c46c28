// Names of the LingXtend drives in the master's messages ("theta2 (node 4)").
#pragma once

#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/port/types.hpp"

namespace tendril::can::detail {

// The axis's name as the user knows it: "slider 1", "slider 2", "theta1" .. "theta4"; "bus"
// for an index that names no drive.
constexpr const char* axis_name(u8 axis) {
  constexpr const char* names[] = {"slider 1", "slider 2", "theta1", "theta2", "theta3", "theta4"};
  return axis < canopen::lingxtend_bus::k_drives ? names[axis] : "bus";
}

}  // namespace tendril::can::detail
