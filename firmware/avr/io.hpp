// Register access for the firmware: a pin of pins.hpp to its PORT, DDR and PIN registers.
//
// The addresses are compile-time constants, so `reg8(a) |= m` on a pin in the low I/O space
// compiles to a single sbi/cbi, as the avr-libc register macros do; the pin map stays the one
// source of which register a signal lives on.
#pragma once

#include "pins.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {

// The 8-bit register at data-space address `a`.
inline volatile u8& reg8(u16 a) {
  return *reinterpret_cast<volatile u8*>(a);
}

inline volatile u8& port_of(const pins::Pin& p) {
  return reg8(pins::port_address(p.port));
}
inline volatile u8& ddr_of(const pins::Pin& p) {
  return reg8(pins::ddr_address(p.port));
}
inline volatile u8& pin_of(const pins::Pin& p) {
  return reg8(pins::pin_address(p.port));
}

// Makes `p` an output driving low.
inline void output_low(const pins::Pin& p) {
  port_of(p) &= static_cast<u8>(~pins::mask(p));
  ddr_of(p) |= pins::mask(p);
}

inline void set_high(const pins::Pin& p) {
  port_of(p) |= pins::mask(p);
}
inline void set_low(const pins::Pin& p) {
  port_of(p) &= static_cast<u8>(~pins::mask(p));
}

// Makes `p` an input with its pull-up on.
inline void input_pullup(const pins::Pin& p) {
  ddr_of(p) &= static_cast<u8>(~pins::mask(p));
  port_of(p) |= pins::mask(p);
}

// Saves the interrupt flag and disables interrupts for the object's lifetime.
class Atomic {
 public:
  Atomic() : sreg_(reg8(0x5F)) { __asm__ __volatile__("cli" ::: "memory"); }
  ~Atomic() {
    reg8(0x5F) = sreg_;
    __asm__ __volatile__("" ::: "memory");
  }
  Atomic(const Atomic&) = delete;
  Atomic& operator=(const Atomic&) = delete;

 private:
  u8 sreg_;
};

}  // namespace firmware
}  // namespace tendril
