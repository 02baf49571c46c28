// L298N outputs on Timer4 (bridges.hpp).
#include "bridges.hpp"

#include <avr/io.h>

#include "io.hpp"
#include "pins.hpp"

namespace tendril {
namespace firmware {
namespace bridges {

namespace {

static_assert(pins::k_pwm_timer == 4, "the ENABLE PWM is written on Timer4's registers");
static_assert(pins::k_pwm_top == control::k_pwm_top_20khz, "the controller's duty scale");
static_assert(pins::enable(0).port == 'H' && pins::enable(0).bit == PH3, "OC4A is PH3");
static_assert(pins::enable(1).port == 'H' && pins::enable(1).bit == PH4, "OC4B is PH4");
static_assert(pins::enable(2).port == 'H' && pins::enable(2).bit == PH5, "OC4C is PH5");
static_assert(pins::k_direction_port == 'A', "direction pins are written as one PORTA byte");

// Fast PWM, TOP = ICR4 (mode 14): WGM41 in TCCR4A, WGM43 and WGM42 in TCCR4B.
constexpr u8 k_tccr4a_mode = _BV(WGM41);
constexpr u8 k_com_bits[3] = {_BV(COM4A1), _BV(COM4B1), _BV(COM4C1)};

// The compare value for a duty (0 < duty <= top).
inline u16 compare_value(u16 duty) {
  return duty >= pins::k_pwm_top ? pins::k_pwm_top : static_cast<u16>(duty - 1);
}

}  // namespace

void init() {
  off();
  for (usize i = 0; i < pins::k_motors; ++i) {
    output_low(pins::enable(i));
    output_low(pins::in1(i));
    output_low(pins::in2(i));
  }
  ICR4 = pins::k_pwm_top;
  OCR4A = 0;
  OCR4B = 0;
  OCR4C = 0;
  TCNT4 = 0;
  TCCR4A = k_tccr4a_mode;
  TCCR4B = _BV(WGM43) | _BV(WGM42) | _BV(CS40);  // clock / 1
}

void write(const control::HBridgeCommand (&cmd)[3]) {
  u8 com = 0;
  u8 dir = 0;
  u16 ocr[3] = {0, 0, 0};
  for (usize i = 0; i < pins::k_motors; ++i) {
    const control::HBridgeCommand& c = cmd[i];
    if (c.duty != 0) {
      com |= k_com_bits[i];
      ocr[i] = compare_value(c.duty);
    }
    if (!c.brake) dir |= c.forward ? pins::mask(pins::in1(i)) : pins::mask(pins::in2(i));
  }
  Atomic atomic;
  OCR4A = ocr[0];
  OCR4B = ocr[1];
  OCR4C = ocr[2];
  PORTA = static_cast<u8>((PORTA & ~pins::k_direction_mask) | dir);
  TCCR4A = static_cast<u8>(k_tccr4a_mode | com);
}

void off() {
  Atomic atomic;
  TCCR4A = k_tccr4a_mode;  // compare outputs disconnected: the pins follow PORTH (low)
  PORTH = static_cast<u8>(PORTH & ~(pins::mask(pins::enable(0)) | pins::mask(pins::enable(1)) |
                                    pins::mask(pins::enable(2))));
  PORTA = static_cast<u8>(PORTA & ~pins::k_direction_mask);
}

}  // namespace bridges
}  // namespace firmware
}  // namespace tendril
