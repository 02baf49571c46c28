// The three L298N channels: ENABLE as 20 kHz PWM on Timer4's compare outputs, IN1/IN2 as
// direction pins (pins.hpp).
//
// Timer4 runs in fast PWM with TOP = ICR4 = 799 and no prescaler: 16 MHz / 800 = 20 kHz,
// above hearing and within the L298N's switching speed. A compare output connected in
// non-inverting mode is high for OCR4x + 1 of every 800 timer clocks, so a command's duty d
// (0..799 for 0..100 %, hbridge.hpp) is written as OCR4x = d - 1 (d / 800, within 0.13 % of
// d / 799) and d = 799 as OCR4x = TOP, which the timer holds constantly high. Duty 0
// disconnects the compare output and the pin's PORT bit (low) holds ENABLE low: no pulses at
// all, the motor coasts. OCR4x is double-buffered by the timer (taken at BOTTOM), so a new duty
// never makes a runt pulse.
#pragma once

#include "tendril/control/hbridge.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace bridges {

// Timer4 in fast PWM, ENABLE and direction pins outputs, everything low.
void init();

// The three channels' duty and direction, applied together with interrupts off.
void write(const control::HBridgeCommand (&cmd)[3]);

// Every ENABLE low at once and the direction pins low. Safe from interrupts and idempotent.
void off();

}  // namespace bridges
}  // namespace firmware
}  // namespace tendril
