// EEPROM access for the parameter image, written a byte at a time (param_eeprom.hpp).
#include "param_eeprom.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "io.hpp"

namespace tendril {
namespace firmware {
namespace param_eeprom {

namespace {

bool g_pending = false;
u16 g_size = 0;

inline bool idle() {
  return (EECR & _BV(EEPE)) == 0;
}

// One EEPROM byte; the EEPROM must be idle.
inline u8 read_byte(u16 address) {
  EEAR = address;
  EECR |= _BV(EERE);
  return EEDR;
}

}  // namespace

bool load(u8* dst, usize n) {
  if (n > k_eeprom_bytes) return false;
  while (!idle()) {
  }
  for (usize i = 0; i < n; ++i) dst[i] = read_byte(static_cast<u16>(i));
  return true;
}

bool store(usize n) {
  if (n > k_eeprom_bytes) return false;
  g_size = static_cast<u16>(n);
  g_pending = true;
  EECR |= _BV(EERIE);  // wakes the main loop as soon as the EEPROM can take a byte
  return true;
}

bool pending() {
  return g_pending;
}
bool ready() {
  return g_pending && idle();
}

void write_next(const u8* image, usize n) {
  if (!g_pending || !idle()) return;
  const u16 size = n < g_size ? static_cast<u16>(n) : g_size;
  for (u16 i = 0; i < size; ++i) {
    if (read_byte(i) == image[i]) continue;
    Atomic atomic;  // EEPE must follow EEMPE within four cycles
    EEAR = i;
    EEDR = image[i];
    EECR |= _BV(EEMPE);
    EECR |= _BV(EEPE);
    EECR |= _BV(EERIE);  // the ready interrupt wakes the loop for the next byte
    return;
  }
  g_pending = false;
}

}  // namespace param_eeprom
}  // namespace firmware
}  // namespace tendril

// EEPROM ready: only wakes the main loop (the ready interrupt would repeat while it is idle).
ISR(EE_READY_vect) {
  EECR &= static_cast<tendril::u8>(~_BV(EERIE));
}
