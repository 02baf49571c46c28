// Gripper servo pulses on Timer1 (servo.hpp).
#include "servo.hpp"

#include <avr/io.h>

#include "io.hpp"
#include "pins.hpp"

namespace tendril {
namespace firmware {
namespace servo {

namespace {
static_assert(pins::k_servo_timer == 1 && pins::servo().port == 'B' && pins::servo().bit == PB5,
              "the servo pulse is OC1A on PB5");
constexpr u16 k_frame_counts = 40000;  // 20 ms at 0.5 us a count
constexpr u16 k_min_us = 500;
constexpr u16 k_max_us = 2500;
}  // namespace

void init() {
  output_low(pins::servo());
  ICR1 = k_frame_counts - 1;
  OCR1A = 0;
  TCNT1 = 0;
  TCCR1A = _BV(WGM11);                           // fast PWM, TOP = ICR1 (mode 14), output off
  TCCR1B = _BV(WGM13) | _BV(WGM12) | _BV(CS11);  // clock / 8
}

void write_us(u16 pulse_us) {
  if (pulse_us == 0) {
    TCCR1A = _BV(WGM11);
    set_low(pins::servo());
    return;
  }
  const u16 us = pulse_us < k_min_us ? k_min_us : pulse_us > k_max_us ? k_max_us : pulse_us;
  Atomic atomic;
  OCR1A = static_cast<u16>(2 * us - 1);
  TCCR1A = _BV(WGM11) | _BV(COM1A1);
}

}  // namespace servo
}  // namespace firmware
}  // namespace tendril
