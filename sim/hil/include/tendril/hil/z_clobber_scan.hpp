// A check of the firmware's machine code for one known miscompilation of avr-gcc 5.4.
//
// To add a 16-bit constant to a register pair outside r16..r31 the compiler needs an upper
// register as scratch (`ldi rS, lo8(K)`, `sub rN, rS`, `ldi rS, hi8(K)`, `sbc rN+1, rS`). Under
// register pressure in large functions it can pick r31, the high byte of the Z pointer, while
// Z still holds an address it goes on to use (`sbci r31, ...` or `ld`/`st` through Z): the
// address is then wrong and the load or store hits whatever lies there. The firmware showed
// it once in the controller's parameter derivation (a stray read far outside RAM at boot);
// no compiler option tried removes it for certain (docs/firmware.md), and it depends on the
// code around, so the image is scanned instead: every function's code, for r31 loaded as such
// a scratch and Z then used before r31 is loaded again.
//
// The scan is deliberately conservative (a finding is "look at this", not proof): it follows
// straight-line code only, up to a branch, call, jump or return, for a few instructions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tendril/hil/elf_image.hpp"

namespace tendril::hil {

struct ZClobber {
  std::uint32_t address;  // flash byte address of the `ldi r31, K` that starts the pattern
  std::uint32_t use;      // flash byte address of the instruction that then uses Z
  std::string function;   // the function it is in (demangled), or empty
};

// The findings in `code` (little-endian instruction words, flash from byte address `base`).
std::vector<ZClobber> scan_z_clobbers(const std::vector<std::uint8_t>& code, std::uint32_t base);

// The findings in every function of the image, named.
std::vector<ZClobber> scan_z_clobbers(const ElfImage& image);

}  // namespace tendril::hil
