// Encoder interrupts and quadrature decoding (encoders.hpp).
#include "encoders.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>

#include "io.hpp"
#include "pins.hpp"

namespace tendril {
namespace firmware {
namespace encoders {

namespace {

static_assert(pins::encoder_a(0).port == 'E' && pins::encoder_a(0).bit == 4 &&
                  pins::encoder_b(0).port == 'E' && pins::encoder_b(0).bit == 5,
              "encoder 1 on INT4/INT5 (PE4/PE5)");
static_assert(pins::encoder_a(1).port == 'D' && pins::encoder_a(1).bit == 3 &&
                  pins::encoder_b(1).port == 'D' && pins::encoder_b(1).bit == 2,
              "encoder 2 on INT3/INT2 (PD3/PD2)");
static_assert(pins::encoder_a(2).port == 'D' && pins::encoder_a(2).bit == 1 &&
                  pins::encoder_b(2).port == 'D' && pins::encoder_b(2).bit == 0,
              "encoder 3 on INT1/INT0 (PD1/PD0)");

// Count change for (previous AB) * 4 + (new AB), AB = A * 2 + B.
const i8 k_step[16] PROGMEM = {
    0,  -1, +1, 0,   // from 00: to 01 backward, to 10 forward
    +1, 0,  0,  -1,  // from 01: to 00 forward, to 11 backward
    -1, 0,  0,  +1,  // from 10: to 00 backward, to 11 forward
    0,  +1, -1, 0,   // from 11: to 01 forward, to 10 backward
};

struct Decoder {
  i32 count;
  u8 last;  // previous AB
};

volatile Decoder g_dec[3];
volatile u16 g_illegal = 0;

// The (A, B) pair of encoder i now.
template <usize I>
inline u8 levels() {
  const u8 in = pin_of(pins::encoder_a(I));
  const u8 a = (in & pins::mask(pins::encoder_a(I))) != 0 ? 2 : 0;
  const u8 b = (in & pins::mask(pins::encoder_b(I))) != 0 ? 1 : 0;
  return static_cast<u8>(a | b);
}

template <usize I>
inline void decode() {
  const u8 now = levels<I>();
  volatile Decoder& d = g_dec[I];
  const u8 index = static_cast<u8>((d.last << 2) | now);
  const i8 step = static_cast<i8>(pgm_read_byte(&k_step[index]));
  if (step != 0) {
    d.count = d.count + step;
  } else if (now != d.last) {
    g_illegal = static_cast<u16>(g_illegal + 1);
  }
  d.last = now;
}

}  // namespace

void init() {
  for (usize i = 0; i < pins::k_motors; ++i) {
    input_pullup(pins::encoder_a(i));
    input_pullup(pins::encoder_b(i));
  }
  g_dec[0].last = levels<0>();
  g_dec[1].last = levels<1>();
  g_dec[2].last = levels<2>();
  for (usize i = 0; i < 3; ++i) g_dec[i].count = 0;
  // Any logical change interrupts (ISCn = 01) on INT0...INT5.
  EICRA = _BV(ISC00) | _BV(ISC10) | _BV(ISC20) | _BV(ISC30);
  EICRB = _BV(ISC40) | _BV(ISC50);
  EIFR = 0x3F;  // writing ones clears the flags
  EIMSK = 0x3F;
}

void read(i32 (&counts)[3]) {
  Atomic atomic;
  counts[0] = g_dec[0].count;
  counts[1] = g_dec[1].count;
  counts[2] = g_dec[2].count;
}

u16 illegal_transitions() {
  Atomic atomic;
  return g_illegal;
}

}  // namespace encoders
}  // namespace firmware
}  // namespace tendril

using tendril::firmware::encoders::decode;

ISR(INT4_vect) {
  decode<0>();
}
ISR(INT5_vect, ISR_ALIASOF(INT4_vect));
ISR(INT3_vect) {
  decode<1>();
}
ISR(INT2_vect, ISR_ALIASOF(INT3_vect));
ISR(INT1_vect) {
  decode<2>();
}
ISR(INT0_vect, ISR_ALIASOF(INT1_vect));
