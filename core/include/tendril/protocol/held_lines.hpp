// Whole lines received while a reply is still outstanding, kept in arrival order until the
// session can execute them (session.hpp). N lines of at most k_max_line characters each;
// HeldLines<0> keeps none and costs no memory (a grammar whose replies are never deferred).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/messages.hpp"

namespace tendril {
namespace protocol {

template <usize N>
class HeldLines {
 public:
  static constexpr usize capacity = N;

  // Keeps a copy of the line; false (nothing kept) when full or the line is too long.
  bool push(const char* text, usize n) {
    if (count_ == N || n > k_max_line) return false;
    const usize slot = (head_ + count_) % N;
    for (usize i = 0; i < n; ++i) text_[slot][i] = text[i];
    text_[slot][n] = '\0';
    size_[slot] = static_cast<u8>(n);
    ++count_;
    return true;
  }
  // The oldest line into `out` (NUL-terminated) and its length; false when none is held.
  bool pop(char (&out)[k_max_line + 1], usize& n) {
    if (count_ == 0) return false;
    n = size_[head_];
    for (usize i = 0; i <= n; ++i) out[i] = text_[head_][i];
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }
  bool empty() const { return count_ == 0; }
  usize size() const { return count_; }

 private:
  char text_[N][k_max_line + 1];
  u8 size_[N];
  usize head_ = 0;
  usize count_ = 0;
};

template <>
class HeldLines<0> {
 public:
  static constexpr usize capacity = 0;
  bool push(const char*, usize) { return false; }
  bool pop(char (&)[k_max_line + 1], usize&) { return false; }
  bool empty() const { return true; }
  usize size() const { return 0; }
};

}  // namespace protocol
}  // namespace tendril
