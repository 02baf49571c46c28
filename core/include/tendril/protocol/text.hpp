// Characters and one outgoing line: ASCII helpers and a fixed-capacity line buffer.
//
// Every line the controller sends is assembled in a LineBuffer: appends past its capacity are
// dropped (and the line marked truncated, its end replaced by "..."), so no formatting path
// can write outside the buffer whatever the values. finish() appends the optional "*HH"
// checksum and the CR LF terminator, for which room is always kept.
//
// Constant tables of text (commands.hpp, texts.hpp, the status and parameter names) are placed
// in program memory on the AVR, where RAM is 8 KiB and string literals would otherwise be
// copied into it; FlashText marks a pointer into such a table, and flash_char() is the one way
// to read one (flash.hpp). LineBuffer::put() and put_word() take either kind: a `const char*`
// is read as RAM, a FlashText or FlashChars through flash_char().
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/flash.hpp"
#include "tendril/protocol/number.hpp"

namespace tendril {
namespace protocol {

// Longest text of an outgoing line, without its checksum and terminator (characters).
constexpr usize k_max_out_line = 250;

inline bool is_blank(char c) {
  return c == ' ' || c == '\t';
}
inline char to_lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

// Length of a NUL-terminated string.
inline usize text_length(const char* s) {
  usize n = 0;
  while (s[n] != '\0') ++n;
  return n;
}

// True if the n characters at s equal the NUL-terminated lower-case `word`, ignoring case.
inline bool equals_word(const char* s, usize n, const char* word) {
  usize i = 0;
  for (; i < n; ++i) {
    if (word[i] == '\0' || to_lower(s[i]) != word[i]) return false;
  }
  return word[i] == '\0';
}

// The same with `word` in program memory.
inline bool equals_word(const char* s, usize n, FlashText word) {
  usize i = 0;
  for (; i < n; ++i) {
    const char w = flash_char(word.p + i);
    if (w == '\0' || to_lower(s[i]) != w) return false;
  }
  return flash_char(word.p + i) == '\0';
}

// True if the string in program memory is empty.
inline bool is_empty(FlashText t) {
  return flash_char(t.p) == '\0';
}

// Upper-case hexadecimal digit of the low four bits.
inline char hex_digit(u8 v) {
  v = static_cast<u8>(v & 0x0f);
  return static_cast<char>(v < 10 ? '0' + v : 'A' + (v - 10));
}

// XOR of the n bytes at s: the line checksum (docs/protocol.md, "Checksums").
inline u8 xor_checksum(const char* s, usize n) {
  u8 x = 0;
  for (usize i = 0; i < n; ++i) x = static_cast<u8>(x ^ static_cast<u8>(s[i]));
  return x;
}

// One outgoing line of at most `Capacity` characters of text.
template <usize Capacity = k_max_out_line>
class LineBuffer {
 public:
  // Room for the text, "*HH", CR LF and a NUL.
  static constexpr usize k_storage = Capacity + 6;

  // Starts an empty line.
  void clear() {
    size_ = 0;
    truncated_ = false;
    buf_[0] = '\0';
  }

  void put(char c) {
    if (size_ < Capacity) {
      buf_[size_++] = c;
    } else {
      truncated_ = true;
    }
  }
  void put(const char* s, usize n) {
    for (usize i = 0; i < n; ++i) put(s[i]);
  }
  // A NUL-terminated string.
  void put(const char* s) {
    for (; *s != '\0'; ++s) put(*s);
  }
  // A NUL-terminated string in program memory.
  void put(FlashText t) {
    for (const char* p = t.p;; ++p) {
      const char c = flash_char(p);
      if (c == '\0') return;
      put(c);
    }
  }
  // A string of a table in program memory.
  template <usize N>
  void put(const FlashChars<N>& t) {
    put(FlashText{t.c});
  }
  // A NUL-terminated string with every blank or control character replaced by '_', so that
  // it stays one word of the line.
  void put_word(const char* s) {
    if (*s == '\0') put('-');
    for (; *s != '\0'; ++s) put_word_char(*s);
  }
  // The same with the string in program memory.
  void put_word(FlashText t) {
    if (flash_char(t.p) == '\0') put('-');
    for (const char* p = t.p;; ++p) {
      const char c = flash_char(p);
      if (c == '\0') return;
      put_word_char(c);
    }
  }
  void put_uint(u32 v) {
    char d[20];
    put(d, write_digits(v, 1, d));
  }
  void put_int(i32 v) {
    if (v < 0) put('-');
    put_uint(v < 0 ? static_cast<u32>(-(v + 1)) + 1u : static_cast<u32>(v));
  }
  // v with a fixed number of decimals (number.hpp, format_fixed).
  template <typename T>
  void put_fixed(T v, u8 decimals) {
    char t[32];
    put(t, format_fixed(v, decimals, t, sizeof(t)));
  }
  // v with a number of significant digits (number.hpp, format_significant).
  template <typename T>
  void put_significant(T v, u8 significant) {
    char t[32];
    put(t, format_significant(v, significant, t, sizeof(t)));
  }
  void put_hex2(u8 v) {
    put(hex_digit(static_cast<u8>(v >> 4)));
    put(hex_digit(v));
  }

  // Ends the line: "..." over its last characters if text was dropped, "*HH" when asked, then
  // CR LF and a NUL (not counted). Returns the length of the line with its terminator.
  usize finish(bool with_checksum) {
    if (truncated_) {
      for (usize i = size_ >= 3 ? size_ - 3 : 0; i < size_; ++i) buf_[i] = '.';
    }
    usize n = size_;
    if (with_checksum) {
      const u8 x = xor_checksum(buf_, size_);
      buf_[n++] = '*';
      buf_[n++] = hex_digit(static_cast<u8>(x >> 4));
      buf_[n++] = hex_digit(x);
    }
    buf_[n++] = '\r';
    buf_[n++] = '\n';
    buf_[n] = '\0';
    return n;
  }

  const char* data() const { return buf_; }
  // Characters of text so far (without checksum and terminator).
  usize size() const { return size_; }
  // True once an append did not fit.
  bool truncated() const { return truncated_; }

 private:
  void put_word_char(char c) {
    const u8 u = static_cast<u8>(c);
    put(u <= ' ' || u >= 0x7f ? '_' : c);
  }

  char buf_[k_storage] = {};
  usize size_ = 0;
  bool truncated_ = false;
};

}  // namespace protocol
}  // namespace tendril
