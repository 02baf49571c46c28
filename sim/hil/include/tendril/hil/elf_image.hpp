// What the simulated board needs to know about a firmware image besides its bytes: the
// sections' sizes (the flash and RAM report) and the symbols (where each function and
// variable is), read straight from the ELF file avr-gcc wrote.
//
// Flash holds .text and the initial values of .data; static RAM is .data + .bss + .noinit,
// the rest of the 8 KiB is stack. avr-gcc links the RAM sections at 0x800000 + their SRAM
// address; data_address() gives the SRAM address the MCU uses.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tendril::hil {

struct ElfSection {
  std::string name;
  std::uint32_t address;  // as linked (RAM sections at 0x800000 + SRAM address)
  std::uint32_t size;     // bytes
};

struct ElfSymbol {
  std::string name;       // demangled
  std::uint32_t address;  // as linked: flash byte address, or 0x800000 + SRAM address
  std::uint32_t size;     // bytes
  bool function;
};

struct ImageSize {
  std::uint32_t text;    // code and constant tables in flash
  std::uint32_t data;    // initialised RAM (its initial values are in flash too)
  std::uint32_t bss;     // zeroed RAM
  std::uint32_t noinit;  // RAM kept across resets
  std::uint32_t flash() const { return text + data; }
  std::uint32_t static_ram() const { return data + bss + noinit; }
};

class ElfImage {
 public:
  // Reads `path`; std::runtime_error naming the file and what is wrong.
  explicit ElfImage(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<ElfSection>& sections() const { return sections_; }
  const std::vector<ElfSymbol>& symbols() const { return symbols_; }
  // The bytes of .text as linked (flash from address 0), for scanning the code.
  const std::vector<std::uint8_t>& text() const { return text_; }
  ImageSize size() const;

  // The symbol whose demangled name is exactly `name`, or the first one starting with it.
  std::optional<ElfSymbol> find(const std::string& name) const;
  // The first symbol whose demangled name contains `text`.
  std::optional<ElfSymbol> find_containing(const std::string& text) const;
  // The function containing flash byte address `pc` (nullptr: none).
  const ElfSymbol* function_at(std::uint32_t pc) const;

  // SRAM address of a RAM symbol.
  static std::uint16_t data_address(const ElfSymbol& s) {
    return static_cast<std::uint16_t>(s.address & 0xffffu);
  }

 private:
  std::string path_;
  std::vector<ElfSection> sections_;
  std::vector<ElfSymbol> symbols_;
  std::vector<std::uint8_t> text_;
  std::vector<const ElfSymbol*> functions_;  // sorted by address
};

}  // namespace tendril::hil
