// The gripper's RC-servo pulse on Timer1's compare output A (pins.hpp): 50 Hz frames of a
// 500...2500 us pulse, made by the timer alone so that no interrupt can jitter it.
//
// Timer1 in fast PWM with TOP = ICR1 = 39999 at clock / 8 (0.5 us a count) gives 20 ms
// frames; the pulse is OCR1A + 1 counts long. A width of 0 disconnects the output: no pulses,
// the servo goes limp where it is.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace servo {

// Timer1 running, output low, no pulses.
void init();

// Pulse width (us), 0 for none; widths are clamped to 500...2500 us.
void write_us(u16 pulse_us);

}  // namespace servo
}  // namespace firmware
}  // namespace tendril
