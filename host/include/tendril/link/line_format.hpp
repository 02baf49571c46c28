// The text of the controller's line protocol as the host sees it (docs/protocol.md, "The line
// protocol"): which kind a received line is, the optional checksum on requests, and the parts
// of an `error CODE NAME: MESSAGE` reply.
//
// Every line the controller sends starts with a word that says what it is, so a client sorts
// lines without knowing what it asked: `ok`/`error` end an answer, `param`/`help`/`info` are
// its data, `status`/`event` are pushed at any time.
#pragma once

#include <string>
#include <string_view>

#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril::link {

enum class LineKind {
  Ok,       // final reply: success
  Error,    // final reply: error CODE NAME: MESSAGE
  Data,     // param, help, info: part of an answer, before its final reply
  Status,   // pushed status report
  Event,    // pushed event
  Unknown,  // anything else (noise, a fragment of a line cut off by a reconnect)
};

// The kind of a received line, from its first word (the line has no terminator).
LineKind classify_line(std::string_view line);

// The first word of a line (up to the first space or tab).
std::string_view first_word(std::string_view line);
// The text after the first word and the spaces that follow it ("" if none).
std::string_view after_first_word(std::string_view line);

// True for an event that reports a problem: `event alarm ...`, or `event boot ARM VERSION`
// followed by a code (a start with a problem, e.g. 516); false for a clean `event boot ARM
// VERSION` and for any other line. (The simulators put these on the console at power-up,
// before a client can see them.)
bool is_problem_event(std::string_view line);

// XOR of the bytes of `text`, the NMEA-style checksum of a request.
u8 line_checksum(std::string_view text);
// `text*HH`: the text with its checksum as two upper-case hex digits.
std::string with_checksum(std::string_view text);

// What a received line's end says about a checksum. While the host checksums its requests
// the controller checksums its own lines too (core/include/tendril/protocol/checksum.hpp).
enum class ChecksumState {
  None,   // the line does not end in '*' and two hex digits
  Valid,  // it does, and they match the text before the '*'
  Wrong,  // it does, and they do not match
};
// Looks for `*HH` (either case) at the end of `line`; `text` gets the line without it (all of
// the line when there is none).
ChecksumState split_checksum(std::string_view line, std::string_view& text);

// An `error` reply taken apart. A line that does not follow `error CODE NAME: MESSAGE` still
// gives an error (well_formed false): with a readable CODE, that code, the code's own name and
// the rest as message; without one, code 920 link_error, name "malformed_error" and the whole
// line as message.
struct ErrorReply {
  Status status = Status::Ok;
  u16 code = 0;
  std::string name;     // e.g. "joint_limit"
  std::string message;  // e.g. "J3 -33.70 deg outside [-145.00, -35.00] deg"
  bool well_formed = false;
};

// Parses `error 201 joint_limit: J3 ...`; see ErrorReply for lines that do not parse.
ErrorReply parse_error_line(std::string_view line);
// Parses the `CODE NAME: MESSAGE` part alone, as in `event alarm 512 following_error: ...`.
ErrorReply parse_coded_message(std::string_view text);

}  // namespace tendril::link
