// Motor currents from the L298N sense resistors on ADC0...ADC2 (pins.hpp).
//
// Once per control tick the clock starts a scan: the ADC converts the three channels in turn
// (AVCC reference, clock / 128 = 125 kHz, 104 us a conversion), each conversion's interrupt
// storing its result and starting the next. The HAL reads the latest results; the current is
// the sense voltage over the resistor: raw * 5 V / 1024 / 0.5 ohm = raw * 9.77 mA.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace current_sense {

// ADC on, no conversion running yet.
void init();

// Starts a scan of the three channels unless one is still running (called from the tick).
void start_scan();

// The latest current of each motor (mA, magnitude: the sense resistor sees no sign).
void read_ma(i16 (&milliamps)[3]);

}  // namespace current_sense
}  // namespace firmware
}  // namespace tendril
