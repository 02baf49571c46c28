// Received bytes to lines: the receive side of the line protocol's framing.
//
// Bytes are pushed one at a time as they arrive (from a UART interrupt's ring, a pty, a test).
// Each push reports at most one thing:
//   - a real-time byte ('?', '!', '~', 0x18; messages.hpp), the moment it arrives, wherever it
//     is (between lines or in the middle of one). It is not part of the line: the line goes on
//     as if the byte had not been sent.
//   - a complete line, when CR or LF arrives (CR LF is CR followed by an empty line, and empty
//     lines are dropped). The text excludes the terminator and is valid until the next push.
//   - an error for a line that cannot be used, when its terminator arrives:
//       LineTooLong     more than k_max_line characters (blanks count); the line is discarded
//                       whole, reported once, and the next line starts clean.
//       InvalidArgument a control character other than tab, or a byte >= 0x7f (the first one
//                       and its column are reported).
// A line of nothing but spaces and tabs is dropped like an empty one: it gets no reply.
// The buffer is fixed (k_max_line + 1 characters); nothing is allocated.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// True for the bytes that are acted on at once and never become part of a line.
inline bool is_realtime(u8 b) {
  return b == static_cast<u8>(Realtime::StatusQuery) || b == static_cast<u8>(Realtime::FeedHold) ||
         b == static_cast<u8>(Realtime::Resume) || b == static_cast<u8>(Realtime::EmergencyStop);
}

// True for the real-time bytes that need no reply (all but the status query): a link may pass
// them ahead of bytes it holds back, since they are taken out of the stream wherever they are.
inline bool is_silent_realtime(u8 b) {
  return is_realtime(b) && b != static_cast<u8>(Realtime::StatusQuery);
}

// What one pushed byte produced.
enum class ReaderEvent : u8 {
  None = 0,      // nothing yet (a character stored, or an empty or blank line dropped)
  Realtime = 1,  // `realtime` arrived
  Line = 2,      // `text`/`size` is a complete line
  Error = 3,     // a line ended that cannot be used: `error` says why
};

struct ReaderOutput {
  ReaderEvent kind;
  Realtime realtime;  // kind Realtime
  Status error;       // kind Error: LineTooLong or InvalidArgument
  u8 bad_byte;        // InvalidArgument: the first byte that is not printable ASCII
  u8 bad_column;      // its column in the line, from 1
  const char* text;   // kind Line: the line without terminator, NUL-terminated
  usize size;         // its length (1..k_max_line)
};

static_assert(k_max_line < 255, "a column must fit in ReaderOutput::bad_column");

class LineReader {
 public:
  LineReader() { start_line(); }

  // Takes the next received byte.
  ReaderOutput push(u8 b) {
    ReaderOutput out{ReaderEvent::None, Realtime::StatusQuery, Status::Ok, 0, 0, buf_, 0};
    if (is_realtime(b)) {
      out.kind = ReaderEvent::Realtime;
      out.realtime = static_cast<Realtime>(b);
      return out;
    }
    if (b == '\r' || b == '\n') {
      if (overflow_) {
        out.kind = ReaderEvent::Error;
        out.error = Status::LineTooLong;
      } else if (invalid_) {
        out.kind = ReaderEvent::Error;
        out.error = Status::InvalidArgument;
        out.bad_byte = bad_byte_;
        out.bad_column = bad_column_;
      } else if (nonblank_) {
        out.kind = ReaderEvent::Line;
        buf_[size_] = '\0';
        out.size = size_;
      }
      start_line();
      return out;
    }
    if (overflow_) return out;
    if (size_ >= k_max_line) {
      overflow_ = true;
      return out;
    }
    if (!invalid_ && (b < 0x20 ? b != '\t' : b >= 0x7f)) {
      invalid_ = true;
      bad_byte_ = b;
      bad_column_ = static_cast<u8>(size_ + 1);
    }
    if (!is_blank(static_cast<char>(b))) nonblank_ = true;
    buf_[size_++] = static_cast<char>(b);
    return out;
  }

  // Drops a partly received line (e.g. when the link is reopened).
  void reset() { start_line(); }

  // Characters of the line received so far.
  usize pending() const { return size_; }

 private:
  void start_line() {
    size_ = 0;
    overflow_ = false;
    invalid_ = false;
    nonblank_ = false;
    bad_byte_ = 0;
    bad_column_ = 0;
  }

  char buf_[k_max_line + 1] = {};
  usize size_ = 0;
  bool overflow_ = false;
  bool invalid_ = false;
  bool nonblank_ = false;
  u8 bad_byte_ = 0;
  u8 bad_column_ = 0;
};

}  // namespace protocol
}  // namespace tendril
