// The hardware watchdog: resets the board when the main loop stops cycling.
//
// The control tick feeds it while the main loop keeps starting cycles (clock.hpp). A hang
// with interrupts off or in an interrupt routine stops the tick, and the watchdog resets the
// MCU k_timeout_ms later; a main loop stuck with interrupts on has its outputs turned off by
// the tick's deadman within 40 ms, and is reset once it has been stuck longer than any
// command may take. At the reset every pin becomes an input (the ENABLE pull-downs of the
// wiring hold the bridges off), the reset code turns the outputs off explicitly
// (early_init.cpp) and the firmware starts again from power-up.
#pragma once

#include <avr/wdt.h>

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace watchdog {

constexpr u16 k_timeout_ms = 120;
constexpr u8 k_timeout_code = WDTO_120MS;

inline void start() {
  wdt_enable(k_timeout_code);
}
inline void feed() {
  wdt_reset();
}

// MCUSR as it was at the last reset (bit 3 WDRF: the watchdog, bit 0 PORF: power-on).
u8 reset_flags();

}  // namespace watchdog
}  // namespace firmware
}  // namespace tendril
