// Constant text and tables in program memory, and the one way to read them.
//
// On the AVR, RAM is 8 KiB and every string literal or initialised constant would be copied
// into it at start-up; the core's constant tables (command words, messages, status names,
// parameter names and units) are therefore objects placed in program memory (sections
// .progmem.data.*, which lie in the first 64 KiB of flash, where `lpm` reaches). A pointer into
// such a table is not a RAM address there: its bytes are read only through flash_char() (an
// `lpm` on the AVR, a plain load elsewhere: port/progmem.hpp) or flash_copy(). On the host the tables are
// ordinary constants and the same pointers are ordinary pointers.
//
// FlashText marks such a pointer in a signature, so that LineBuffer::put() (text.hpp) picks the
// reading path by type. Tables are structs of fixed-size char arrays (FlashChars<N> or plain
// char fields), one object per table in its own section, so that the compiler merges the copies
// of an inline function's static into one object and never copies its characters to RAM.
#pragma once

#include "tendril/port/progmem.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace protocol {

// A NUL-terminated string in program memory (see above).
struct FlashText {
  const char* p;
};

// A string of at most N - 1 characters stored in a table in program memory (texts.hpp).
template <usize N>
struct FlashChars {
  char c[N];
};

// The character at p, a pointer into program memory.
inline char flash_char(const char* p) {
  return static_cast<char>(pgm_u8(p));
}

// A copy of the object at `src` in program memory (a trivially copyable table entry).
template <typename T>
inline T flash_copy(const T& src) {
#if defined(__AVR__)
  T d;
  const char* s = reinterpret_cast<const char*>(&src);
  char* o = reinterpret_cast<char*>(&d);
  for (usize i = 0; i < sizeof(T); ++i) o[i] = flash_char(s + i);
  return d;
#else
  return src;
#endif
}

// True if the NUL-terminated string `s` in RAM equals the string `t` in program memory.
inline bool same_text(const char* s, FlashText t) {
  usize i = 0;
  for (; s[i] != '\0'; ++i) {
    if (flash_char(t.p + i) != s[i]) return false;
  }
  return flash_char(t.p + i) == '\0';
}

}  // namespace protocol
}  // namespace tendril
