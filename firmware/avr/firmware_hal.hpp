// The worm-arm controller's HAL (core/include/tendril/controller/hal.hpp) on the Mega's
// peripherals: each member forwards to the module that owns the hardware.
#pragma once

#include "bridges.hpp"
#include "current_sense.hpp"
#include "encoders.hpp"
#include "param_eeprom.hpp"
#include "servo.hpp"
#include "tendril/control/hbridge.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {

struct FirmwareHal {
  void read_encoders(i32 (&counts)[3]) { encoders::read(counts); }
  void read_currents(i16 (&milliamps)[3]) { current_sense::read_ma(milliamps); }
  void write_bridges(const control::HBridgeCommand (&cmd)[3]) { bridges::write(cmd); }
  void outputs_off() { bridges::off(); }
  void write_gripper_us(u16 pulse_us) { servo::write_us(pulse_us); }
  bool load_params(u8* dst, usize n) { return param_eeprom::load(dst, n); }
  // Only notes the store: the main loop writes the controller's parameters in the background
  // (param_eeprom.hpp), so the bytes are not kept here.
  bool store_params(const u8*, usize n) { return param_eeprom::store(n); }
  // The control cycles due while a command runs (main.cpp).
  void run_due_cycles();
};

}  // namespace firmware
}  // namespace tendril
