// The scan of z_clobber_scan.hpp: a decoder for the few AVR instruction forms it needs.
#include "tendril/hil/z_clobber_scan.hpp"

#include <cstddef>

namespace tendril::hil {

namespace {

constexpr unsigned k_r31 = 31;
constexpr int k_window = 12;  // instructions followed after the scratch use

std::uint16_t word_at(const std::vector<std::uint8_t>& code, std::size_t i) {
  return static_cast<std::uint16_t>(code[i] | (code[i + 1] << 8));
}

// CALL, JMP, LDS and STS take a second word.
bool two_words(std::uint16_t w) {
  return (w & 0xFE0C) == 0x940C || (w & 0xFE0F) == 0x9000 || (w & 0xFE0F) == 0x9200;
}

bool is_ldi_r31(std::uint16_t w) {
  return (w & 0xF000) == 0xE000 && 16u + ((w >> 4) & 0xF) == k_r31;
}

// Two-register arithmetic and logic (CPC SBC ADD CP SUB ADC AND EOR OR).
bool is_alu_rr(std::uint16_t w) {
  const std::uint16_t op = w & 0xFC00;
  return op == 0x0400 || op == 0x0800 || op == 0x0C00 || op == 0x1400 || op == 0x1800 ||
         op == 0x1C00 || op == 0x2000 || op == 0x2400 || op == 0x2800;
}
unsigned rr_source(std::uint16_t w) { return (w & 0xF) | ((w >> 5) & 0x10); }
unsigned rd5(std::uint16_t w) { return (w >> 4) & 0x1F; }

// r31 used as the scratch operand of an arithmetic instruction on another register.
bool scratch_use(std::uint16_t w) {
  return is_alu_rr(w) && rr_source(w) == k_r31 && rd5(w) != k_r31;
}

// The instruction gives r31 a new value without reading the old one.
bool reloads_r31(std::uint16_t w) {
  if ((w & 0xFF00) == 0x0100 && ((w >> 4) & 0xF) * 2u == 30u) return true;  // movw r30
  if ((w & 0xFC00) == 0x2C00 && rd5(w) == k_r31) return true;                 // mov r31
  if ((w & 0xF800) == 0xB000 && rd5(w) == k_r31) return true;                 // in r31
  if ((w & 0xD200) == 0x8000 && rd5(w) == k_r31) return true;                 // ldd r31, Y/Z+q
  if ((w & 0xFE00) == 0x9000 && rd5(w) == k_r31) return true;                 // ld/lds/lpm/pop
  return false;
}

// The instruction uses Z as an address, or computes with its high byte.
bool uses_z(std::uint16_t w) {
  const std::uint16_t m = w & 0xFE0F;
  if ((w & 0xD208) == 0x8000 || (w & 0xD208) == 0x8200) return true;  // ld/ldd/st/std Z(+q)
  if (m == 0x9001 || m == 0x9002 || m == 0x9201 || m == 0x9202) return true;  // Z+, -Z
  if (m == 0x9004 || m == 0x9005 || m == 0x9006 || m == 0x9007) return true;  // lpm/elpm Z
  if (w == 0x95C8 || w == 0x95D8 || w == 0x9409 || w == 0x9509 || w == 0x9419 || w == 0x9519)
    return true;  // lpm, elpm, ijmp, icall, eijmp, eicall
  if ((w & 0xFE30) == 0x9630) return true;  // adiw/sbiw r30
  if ((w & 0xC000) == 0x4000 && 16u + ((w >> 4) & 0xF) == k_r31) return true;  // sbci/subi/ori/andi r31
  if (is_alu_rr(w) && rd5(w) == k_r31) return true;  // adc/sbc/... r31, rX
  return false;
}

// Branches, skips, jumps, calls and returns end the straight-line window.
bool ends_window(std::uint16_t w) {
  if ((w & 0xE000) == 0xC000) return true;                            // rjmp, rcall
  if ((w & 0xF800) == 0xF000) return true;                            // brbs/brbc
  if ((w & 0xFC00) == 0x1000 || (w & 0xFC00) == 0xFC00) return true;  // cpse, sbrc/sbrs
  if ((w & 0xFD00) == 0x9900) return true;                            // sbic/sbis
  if ((w & 0xFE0C) == 0x940C) return true;                            // jmp, call
  return w == 0x9508 || w == 0x9518;                                  // ret, reti
}

}  // namespace

std::vector<ZClobber> scan_z_clobbers(const std::vector<std::uint8_t>& code, std::uint32_t base) {
  std::vector<ZClobber> out;
  const std::size_t n = code.size() & ~static_cast<std::size_t>(1);
  for (std::size_t i = 0; i + 4 <= n; i += two_words(word_at(code, i)) ? 4 : 2) {
    if (!is_ldi_r31(word_at(code, i)) || !scratch_use(word_at(code, i + 2))) continue;
    // One finding per pattern: its second scratch load is not reported again.
    if (!out.empty() && out.back().use > base + i) continue;
    std::size_t j = i + 4;
    for (int k = 0; k < k_window && j + 2 <= n; ++k) {
      const std::uint16_t w = word_at(code, j);
      if (is_ldi_r31(w)) {
        // Another scratch load (the pattern's high byte) continues it; any other ldi r31 is
        // a fresh value.
        if (j + 4 <= n && scratch_use(word_at(code, j + 2))) {
          j += 4;
          continue;
        }
        break;
      }
      if (uses_z(w)) {
        out.push_back(ZClobber{base + static_cast<std::uint32_t>(i),
                               base + static_cast<std::uint32_t>(j), std::string()});
        break;
      }
      if (reloads_r31(w) || ends_window(w)) break;
      j += two_words(w) ? 4 : 2;
    }
  }
  return out;
}

std::vector<ZClobber> scan_z_clobbers(const ElfImage& image) {
  std::vector<ZClobber> out;
  const std::vector<std::uint8_t>& text = image.text();
  for (const ElfSymbol& s : image.symbols()) {
    if (!s.function || s.size == 0 || s.address + s.size > text.size()) continue;
    const std::vector<std::uint8_t> code(text.begin() + s.address,
                                         text.begin() + s.address + s.size);
    for (ZClobber z : scan_z_clobbers(code, s.address)) {
      z.function = s.name;
      out.push_back(z);
    }
  }
  return out;
}

}  // namespace tendril::hil
