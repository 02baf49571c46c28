// What the session receives while a reply is still outstanding, kept in arrival order until it
// can answer it (session.hpp): whole lines to execute, and the errors the line reader gave
// lines that could not be used (answered in their turn, not ahead of the outstanding reply).
// N entries of at most k_max_line characters; HeldLines<0> keeps none and costs no memory (a
// grammar whose replies are never deferred).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/line_reader.hpp"
#include "tendril/protocol/messages.hpp"

namespace tendril {
namespace protocol {

// One held entry: a line (error Ok), or a reader error with its detail.
struct HeldEntry {
  Status error;
  u8 bad_byte;
  u8 bad_column;
  u8 size;
  char text[k_max_line + 1];
};

template <usize N>
class HeldLines {
 public:
  // Keeps a copy; false (nothing kept) when full or the line is too long.
  bool push_line(const char* text, usize n) {
    if (count_ == N || n > k_max_line) return false;
    HeldEntry& e = slot();
    e.error = Status::Ok;
    for (usize i = 0; i < n; ++i) e.text[i] = text[i];
    e.text[n] = '\0';
    e.size = static_cast<u8>(n);
    ++count_;
    return true;
  }
  bool push_error(const ReaderOutput& o) {
    if (count_ == N) return false;
    HeldEntry& e = slot();
    e.error = o.error;
    e.bad_byte = o.bad_byte;
    e.bad_column = o.bad_column;
    e.size = 0;
    e.text[0] = '\0';
    ++count_;
    return true;
  }
  // The oldest entry; false when none is held.
  bool pop(HeldEntry& out) {
    if (count_ == 0) return false;
    out = entries_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }
  bool empty() const { return count_ == 0; }
  usize size() const { return count_; }

 private:
  HeldEntry& slot() { return entries_[(head_ + count_) % N]; }

  HeldEntry entries_[N];
  usize head_ = 0;
  usize count_ = 0;
};

template <>
class HeldLines<0> {
 public:
  bool push_line(const char*, usize) { return false; }
  bool push_error(const ReaderOutput&) { return false; }
  bool pop(HeldEntry&) { return false; }
  bool empty() const { return true; }
  usize size() const { return 0; }
};

}  // namespace protocol
}  // namespace tendril
