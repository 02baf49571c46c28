// The one way to read constant tables the core keeps in program memory.
//
// On the AVR, initialised constants would otherwise be copied into the 8 KiB of RAM at
// start-up, so the core's tables (the trigonometry's, texts, names: math/fast_math.hpp,
// protocol/flash.hpp) live in sections .progmem.data.*, in the first 64 KiB of flash, and are
// read with `lpm`. Elsewhere they are ordinary constants and these are plain loads. A pointer
// into such a table is not a RAM address on the AVR: read it only through these.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {

// One byte.
inline u8 pgm_u8(const void* p) {
#if defined(__AVR__)
  u8 v;
  __asm__("lpm %0, Z" : "=r"(v) : "z"(p));
  return v;
#else
  return *static_cast<const u8*>(p);
#endif
}

// Little-endian (the AVR's own order), as stored by the compiler.
inline u32 pgm_u32(const void* p) {
  u32 v;
#if defined(__AVR__)
  __asm__("lpm %A0, Z+\n\tlpm %B0, Z+\n\tlpm %C0, Z+\n\tlpm %D0, Z" : "=r"(v), "+z"(p));
#else
  __builtin_memcpy(&v, p, sizeof v);
#endif
  return v;
}
inline u16 pgm_u16(const void* p) {
  u16 v;
#if defined(__AVR__)
  __asm__("lpm %A0, Z+\n\tlpm %B0, Z" : "=r"(v), "+z"(p));
#else
  __builtin_memcpy(&v, p, sizeof v);
#endif
  return v;
}
inline i16 pgm_i16(const void* p) {
  return static_cast<i16>(pgm_u16(p));
}
// Three bytes, the first the most significant.
inline u32 pgm_u24_be(const void* p) {
  u32 v;
#if defined(__AVR__)
  __asm__("lpm %C0, Z+\n\tlpm %B0, Z+\n\tlpm %A0, Z\n\tclr %D0" : "=r"(v), "+z"(p));
#else
  const u8* b = static_cast<const u8*>(p);
  v = static_cast<u32>(b[0]) << 16 | static_cast<u32>(b[1]) << 8 | b[2];
#endif
  return v;
}
// Four bytes, the first the most significant.
inline u32 pgm_u32_be(const void* p) {
  u32 v;
#if defined(__AVR__)
  __asm__("lpm %D0, Z+\n\tlpm %C0, Z+\n\tlpm %B0, Z+\n\tlpm %A0, Z" : "=r"(v), "+z"(p));
#else
  const u8* b = static_cast<const u8*>(p);
  v = static_cast<u32>(b[0]) << 24 | static_cast<u32>(b[1]) << 16 | static_cast<u32>(b[2]) << 8 |
      b[3];
#endif
  return v;
}

}  // namespace tendril
