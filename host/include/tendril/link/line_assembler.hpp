// Cuts a byte stream into lines: bytes arrive in arbitrary pieces (a read may end in the
// middle of a line), lines end in LF, CR or CR LF, and no line may grow without bound.
//
// A line longer than the limit is discarded whole, up to its terminator, and counted: keeping
// its head would hand the client a line that looks valid but is not what was sent.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>

namespace tendril::link {

class LineAssembler {
 public:
  // `max_line`: the longest line kept, in bytes without its terminator.
  explicit LineAssembler(std::size_t max_line) : max_line_(max_line) {}

  // Adds received bytes; complete lines become available through next().
  void feed(const char* data, std::size_t n);
  // The oldest complete line not yet taken (without terminator), or nullopt. Empty lines
  // (such as the gap between CR and LF) are skipped.
  std::optional<std::string> next();

  // Complete lines waiting to be taken.
  std::size_t ready() const { return lines_.size(); }
  // Bytes of an unfinished line held back.
  std::size_t pending_bytes() const { return partial_.size(); }
  // Lines discarded because they passed max_line, since construction.
  std::size_t overflows() const { return overflows_; }
  std::size_t max_line() const { return max_line_; }
  // Forgets complete lines and the unfinished one (e.g. after a reconnect).
  void clear();

 private:
  std::size_t max_line_;
  std::string partial_;
  bool discarding_ = false;
  std::size_t overflows_ = 0;
  std::deque<std::string> lines_;
};

}  // namespace tendril::link
