// Sense-resistor currents through the ADC (current_sense.hpp).
#include "current_sense.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "io.hpp"
#include "pins.hpp"

namespace tendril {
namespace firmware {
namespace current_sense {

namespace {

static_assert(pins::sense_adc(0) == 0 && pins::sense_adc(1) == 1 && pins::sense_adc(2) == 2,
              "the scan converts ADC0, ADC1, ADC2 in turn");

constexpr u8 k_admux_base = _BV(REFS0);  // AVCC reference, right-adjusted
constexpr u8 k_adcsra = _BV(ADEN) | _BV(ADIE) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);

volatile u16 g_raw[3] = {0, 0, 0};
volatile u8 g_channel = 3;  // the channel being converted; 3: no scan running

}  // namespace

void init() {
  DIDR0 = 0x07;  // digital input buffers off on the sense pins
  ADMUX = k_admux_base;
  ADCSRB = 0;
  ADCSRA = k_adcsra;
}

void start_scan() {
  if (g_channel < 3) return;
  g_channel = 0;
  ADMUX = k_admux_base;
  ADCSRA = k_adcsra | _BV(ADSC);
}

void read_ma(i16 (&milliamps)[3]) {
  for (usize i = 0; i < 3; ++i) {
    u16 raw;
    {
      Atomic atomic;
      raw = g_raw[i];
    }
    // raw * 5000 mV / 1024 / 0.5 ohm = raw * 625 / 64 mA.
    milliamps[i] = static_cast<i16>((static_cast<u32>(raw) * 625u) >> 6);
  }
}

void on_conversion() {
  const u8 ch = g_channel;
  if (ch >= 3) return;
  g_raw[ch] = ADC;
  const u8 next = static_cast<u8>(ch + 1);
  g_channel = next;
  if (next < 3) {
    ADMUX = static_cast<u8>(k_admux_base | next);
    ADCSRA = k_adcsra | _BV(ADSC);
  }
}

}  // namespace current_sense
}  // namespace firmware
}  // namespace tendril

ISR(ADC_vect) {
  tendril::firmware::current_sense::on_conversion();
}
