// The optional per-line checksum, NMEA style: `<text>*HH`.
//
// HH is the XOR of every byte of <text> (everything before the last '*', blanks included, the
// real-time bytes that were taken out of the stream excluded) as two hexadecimal digits, upper
// or lower case. A line without '*' carries no checksum and is taken as it is. A line whose
// '*' is not followed by exactly two hexadecimal digits and the end of the line, or whose
// digits do not match, is answered with error 401 and not executed.
//
// Replies: while the host checksums its lines, the controller checksums its own: the answer
// to a checksummed line (data lines and the final ok/error) and every status/event line sent
// after it carry `*HH` too, computed the same way over the text before it; after a line
// without a checksum they go back to plain text (session.hpp keeps that switch).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// What check_checksum() found on a line.
struct ChecksumCheck {
  Status status;   // Ok, or BadChecksum
  bool present;    // the line had a '*'
  bool malformed;  // '*' not followed by exactly two hexadecimal digits
  usize text_len;  // characters of the line before the '*' (all of it when none)
  u8 given;        // HH as sent (when well formed)
  u8 computed;     // XOR of the text
};

// Value of a hexadecimal digit, or 16 if c is not one.
inline u8 hex_value(char c) {
  if (c >= '0' && c <= '9') return static_cast<u8>(c - '0');
  if (c >= 'a' && c <= 'f') return static_cast<u8>(c - 'a' + 10);
  if (c >= 'A' && c <= 'F') return static_cast<u8>(c - 'A' + 10);
  return 16;
}

// Splits the n characters of a received line into text and checksum and checks them.
inline ChecksumCheck check_checksum(const char* line, usize n) {
  ChecksumCheck r{Status::Ok, false, false, n, 0, 0};
  usize star = n;
  for (usize i = n; i > 0; --i) {
    if (line[i - 1] == '*') {
      star = i - 1;
      break;
    }
  }
  if (star == n) return r;
  r.present = true;
  r.text_len = star;
  r.computed = xor_checksum(line, star);
  const u8 hi = star + 1 < n ? hex_value(line[star + 1]) : 16;
  const u8 lo = star + 2 < n ? hex_value(line[star + 2]) : 16;
  if (n - star != 3 || hi > 15 || lo > 15) {
    r.malformed = true;
    r.status = Status::BadChecksum;
    return r;
  }
  r.given = static_cast<u8>(hi * 16 + lo);
  if (r.given != r.computed) r.status = Status::BadChecksum;
  return r;
}

}  // namespace protocol
}  // namespace tendril
