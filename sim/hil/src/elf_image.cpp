// A minimal ELF32 little-endian reader for AVR images: section headers and the symbol table.
#include "tendril/hil/elf_image.hpp"

#include <cxxabi.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

namespace tendril::hil {

namespace {

std::uint32_t u32_at(const std::vector<char>& b, std::size_t off) {
  if (off + 4 > b.size()) throw std::out_of_range("u32");
  std::uint32_t v;
  std::memcpy(&v, b.data() + off, 4);
  return v;
}

std::uint16_t u16_at(const std::vector<char>& b, std::size_t off) {
  if (off + 2 > b.size()) throw std::out_of_range("u16");
  std::uint16_t v;
  std::memcpy(&v, b.data() + off, 2);
  return v;
}

std::string c_string_at(const std::vector<char>& b, std::size_t off) {
  if (off >= b.size()) throw std::out_of_range("string");
  const char* s = b.data() + off;
  return std::string(s, strnlen(s, b.size() - off));
}

std::string demangle(const std::string& name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(
      abi::__cxa_demangle(name.c_str(), nullptr, nullptr, &status), std::free);
  return status == 0 && d ? std::string(d.get()) : name;
}

constexpr std::uint32_t k_sht_symtab = 2;
constexpr unsigned k_stt_func = 2;
constexpr unsigned k_stt_object = 1;

}  // namespace

ElfImage::ElfImage(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open the firmware image " + path);
  const std::vector<char> b((std::istreambuf_iterator<char>(in)), {});
  try {
    if (b.size() < 52 ||
        std::memcmp(b.data(),
                    "\x7f"
                    "ELF",
                    4) != 0 ||
        b[4] != 1 || b[5] != 1) {
      throw std::runtime_error("not a 32-bit little-endian ELF file");
    }
    if (u16_at(b, 18) != 83) throw std::runtime_error("not an AVR image (e_machine != EM_AVR)");
    const std::uint32_t shoff = u32_at(b, 32);
    const std::uint16_t shentsize = u16_at(b, 46), shnum = u16_at(b, 48), shstrndx = u16_at(b, 50);
    auto sh = [&](std::size_t i, std::size_t field) {
      return u32_at(b, shoff + i * shentsize + field);
    };
    const std::uint32_t names_off = sh(shstrndx, 16);
    for (std::size_t i = 0; i < shnum; ++i) {
      ElfSection s{c_string_at(b, names_off + sh(i, 0)), sh(i, 12), sh(i, 20)};
      if (!s.name.empty()) sections_.push_back(s);
      if (s.name == ".text" && s.address == 0) {
        const std::uint32_t off = sh(i, 16);
        if (off + s.size > b.size()) throw std::out_of_range(".text");
        text_.assign(b.begin() + off, b.begin() + off + s.size);
      }
      if (sh(i, 4) != k_sht_symtab) continue;
      const std::uint32_t off = sh(i, 16), size = sh(i, 20), link = sh(i, 24), entsize = sh(i, 36);
      const std::uint32_t strings = sh(link, 16);
      for (std::uint32_t k = 0; entsize != 0 && k + entsize <= size; k += entsize) {
        const std::uint32_t name = u32_at(b, off + k), value = u32_at(b, off + k + 4);
        const std::uint32_t sz = u32_at(b, off + k + 8);
        const unsigned type = static_cast<unsigned char>(b.at(off + k + 12)) & 0xf;
        if (name == 0 || (type != k_stt_func && type != k_stt_object)) continue;
        symbols_.push_back(
            ElfSymbol{demangle(c_string_at(b, strings + name)), value, sz, type == k_stt_func});
      }
    }
  } catch (const std::out_of_range&) {
    throw std::runtime_error("the firmware image " + path + " is truncated or malformed");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("the firmware image " + path + ": " + e.what());
  }
  for (const ElfSymbol& s : symbols_) {
    if (s.function && s.size > 0) functions_.push_back(&s);
  }
  std::sort(functions_.begin(), functions_.end(),
            [](const ElfSymbol* a, const ElfSymbol* b) { return a->address < b->address; });
}

ImageSize ElfImage::size() const {
  ImageSize z{0, 0, 0, 0};
  for (const ElfSection& s : sections_) {
    if (s.name == ".text") z.text = s.size;
    if (s.name == ".data") z.data = s.size;
    if (s.name == ".bss") z.bss = s.size;
    if (s.name == ".noinit") z.noinit = s.size;
  }
  return z;
}

std::optional<ElfSymbol> ElfImage::find(const std::string& name) const {
  for (const ElfSymbol& s : symbols_) {
    if (s.name == name) return s;
  }
  for (const ElfSymbol& s : symbols_) {
    if (s.name.rfind(name, 0) == 0) return s;
  }
  return std::nullopt;
}

std::optional<ElfSymbol> ElfImage::find_containing(const std::string& text) const {
  for (const ElfSymbol& s : symbols_) {
    if (s.name.find(text) != std::string::npos) return s;
  }
  return std::nullopt;
}

const ElfSymbol* ElfImage::function_at(std::uint32_t pc) const {
  auto it = std::upper_bound(functions_.begin(), functions_.end(), pc,
                             [](std::uint32_t a, const ElfSymbol* s) { return a < s->address; });
  if (it == functions_.begin()) return nullptr;
  const ElfSymbol* s = *(it - 1);
  return pc < s->address + s->size ? s : nullptr;
}

}  // namespace tendril::hil
