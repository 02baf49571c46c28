// The text of every line the controller sends (docs/protocol.md is the user's reference).
//
//   ok
//   error CODE NAME: MESSAGE                        error_text.hpp writes MESSAGE
//   status KEY=VALUE ...                            vectors comma-separated, no blanks
//   event motion_complete
//   event alarm CODE NAME: MESSAGE
//   event boot ARM VERSION [CODE NAME: MESSAGE]
//   param NAME VALUE UNIT [MIN, MAX]                UNIT "-" when dimensionless
//   help WORD [ARGS]: DESCRIPTION
//   info KEY VALUE
// Each function fills a LineBuffer from empty; the session ends it (checksum, CR LF) and
// sends it. Positions and angles have 2 decimals, time 3, parameters 6 significant digits.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/checksum.hpp"
#include "tendril/protocol/commands.hpp"
#include "tendril/protocol/error_text.hpp"
#include "tendril/protocol/line_reader.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/parser.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// Version of this line format, shown by `info`; raised when a line changes incompatibly.
constexpr u16 k_protocol_version = 1;
// Significant digits of parameter values and ranges.
constexpr u8 k_param_digits = 6;
// Decimals of the controller time in status reports (s).
constexpr u8 k_time_decimals = 3;
// Characters of a word from the request that an error message quotes (more become "...").
constexpr usize k_max_quoted = 24;

template <usize C>
void format_ok(LineBuffer<C>& b) {
  b.clear();
  b.put("ok");
}

// 'word' as sent, shortened to k_max_quoted characters.
template <usize C>
void put_quoted(LineBuffer<C>& b, const char* s, usize n) {
  b.put('\'');
  if (n > k_max_quoted) {
    b.put(s, k_max_quoted);
    b.put("...");
  } else {
    b.put(s, n);
  }
  b.put('\'');
}

// error CODE NAME: MESSAGE for a controller reply (or a session-level refusal).
template <typename T, usize C>
void format_error(LineBuffer<C>& b, Status s, const Detail<T>& d, const ErrorContext<T>& c) {
  b.clear();
  b.put("error ");
  put_code_head(b, s);
  put_detail_message(b, s, d, c);
}

// error ... for a line that did not parse (parser.hpp).
template <typename T, usize C>
void format_parse_error(LineBuffer<C>& b, const ParseResult<T>& r) {
  const ParseError& e = r.error;
  b.clear();
  b.put("error ");
  put_code_head(b, r.status);
  switch (e.problem) {
    case ParseProblem::NoCommand:
      b.put("no command before the checksum");
      return;
    case ParseProblem::UnknownVerb:
      put_quoted(b, e.token, e.token_len);
      b.put(" is not a command (help lists them)");
      return;
    case ParseProblem::ArgCount: {
      const usize v = static_cast<usize>(e.verb);
      b.put(command_word(v));
      b.put(" takes ");
      b.put(e.expected);
      b.put(e.expected[0] == '1' && e.expected[1] == '\0' ? " argument, " : " arguments, ");
      b.put_uint(e.given);
      b.put(" given (");
      b.put(command_word(v));
      if (!is_empty(command_args(v))) {
        b.put(' ');
        b.put(command_args(v));
      }
      b.put(')');
      return;
    }
    case ParseProblem::NotANumber:
    case ParseProblem::NotInDomain:
    case ParseProblem::BadName:
      b.put(verb_word(e.verb));
      b.put(' ');
      b.put(e.what);
      b.put(": ");
      put_quoted(b, e.token, e.token_len);
      if (e.problem == ParseProblem::NotANumber) {
        b.put(" is not a number");
      } else if (e.problem == ParseProblem::BadName) {
        b.put(" is not a parameter (params lists them)");
      } else {
        b.put(" is not ");
        b.put(e.expected);
      }
      return;
    case ParseProblem::None:
      break;
  }
  b.put("not understood");
}

// error ... for a line the reader discarded (line_reader.hpp).
template <usize C>
void format_reader_error(LineBuffer<C>& b, const ReaderOutput& o) {
  b.clear();
  b.put("error ");
  put_code_head(b, o.error);
  if (o.error == Status::LineTooLong) {
    b.put("over ");
    b.put_uint(static_cast<u32>(k_max_line));
    b.put(" characters, discarded");
  } else {
    b.put("byte 0x");
    b.put_hex2(o.bad_byte);
    b.put(" in column ");
    b.put_uint(o.bad_column);
    b.put(" is not printable ASCII");
  }
}

// error 401 ... for a line whose checksum failed (checksum.hpp).
template <usize C>
void format_checksum_error(LineBuffer<C>& b, const ChecksumCheck& c) {
  b.clear();
  b.put("error ");
  put_code_head(b, Status::BadChecksum);
  if (c.malformed) {
    b.put("'*' must be followed by two hex digits and the end of the line");
    return;
  }
  b.put("sent *");
  b.put_hex2(c.given);
  b.put(", the text's is *");
  b.put_hex2(c.computed);
}

template <typename T, usize C>
void put_vector(LineBuffer<C>& b, const char* key, const T (&v)[3]) {
  b.put(' ');
  b.put(key);
  b.put('=');
  for (usize i = 0; i < 3; ++i) {
    if (i > 0) b.put(',');
    b.put_fixed(v[i], k_value_decimals);
  }
}

template <usize C>
void put_key(LineBuffer<C>& b, const char* key, const char* value) {
  b.put(' ');
  b.put(key);
  b.put('=');
  b.put(value);
}

template <usize C>
void put_key(LineBuffer<C>& b, const char* key, u32 value) {
  b.put(' ');
  b.put(key);
  b.put('=');
  b.put_uint(value);
}

// status state=... cal=... q=... p=... tq=... tp=... fault=... queue=... hold=... reduced=...
// grip=... t=...
template <typename T, usize C>
void format_status(LineBuffer<C>& b, const StatusReport<T>& s) {
  b.clear();
  b.put("status");
  put_key(b, "state", state_word(s.state));
  put_key(b, "cal", s.calibrated ? 1u : 0u);
  put_vector(b, "q", s.joints_deg);
  put_vector(b, "p", s.position_mm);
  put_vector(b, "tq", s.target_joints_deg);
  put_vector(b, "tp", s.target_mm);
  put_key(b, "fault", s.fault == Status::Ok ? "none" : status_name(s.fault));
  put_key(b, "queue", static_cast<u32>(s.queued));
  put_key(b, "hold", s.feed_hold ? 1u : 0u);
  put_key(b, "reduced", s.reduced_speed ? 1u : 0u);
  put_key(b, "grip", s.gripper_closed ? "closed" : "open");
  b.put(" t=");
  b.put_fixed(s.time_s, k_time_decimals);
}

// event motion_complete | event alarm CODE NAME: MESSAGE | event boot ARM VERSION [...]
template <typename T, usize C>
void format_event(LineBuffer<C>& b, const Event<T>& e, const char* arm, const char* version) {
  b.clear();
  b.put("event ");
  const ErrorContext<T> none{};
  switch (e.kind) {
    case EventKind::MotionComplete:
      b.put("motion_complete");
      return;
    case EventKind::AlarmRaised:
      b.put("alarm ");
      put_code_head(b, e.status);
      put_detail_message(b, e.status, e.detail, none);
      return;
    case EventKind::Boot:
      b.put("boot ");
      b.put_word(arm);
      b.put(' ');
      b.put_word(version);
      if (e.status != Status::Ok) {
        b.put(' ');
        put_code_head(b, e.status);
        put_detail_message(b, e.status, e.detail, none);
      }
      return;
  }
  b.put("unknown");
}

// param NAME VALUE UNIT [MIN, MAX]
template <typename T, usize C>
void format_param(LineBuffer<C>& b, const ParamInfo<T>& p) {
  b.clear();
  b.put("param ");
  b.put_word(p.name != nullptr ? p.name : "");
  b.put(' ');
  b.put_significant(p.value, k_param_digits);
  b.put(' ');
  b.put_word(p.unit != nullptr ? p.unit : "");
  b.put(" [");
  b.put_significant(p.min, k_param_digits);
  b.put(", ");
  b.put_significant(p.max, k_param_digits);
  b.put(']');
}

// Lines `help` sends: one per command, then one per real-time byte.
constexpr usize k_help_lines = k_command_count + k_realtime_help_count;

// help WORD [ARGS]: DESCRIPTION, for line i < k_help_lines.
template <usize C>
void format_help(LineBuffer<C>& b, usize i) {
  const CommandSpec& c =
      i < k_command_count ? command_spec(i) : realtime_help(i - k_command_count);
  b.clear();
  b.put("help ");
  b.put(FlashText{c.word});
  if (!is_empty(FlashText{c.args})) {
    b.put(' ');
    b.put(FlashText{c.args});
  }
  b.put(": ");
  b.put(FlashText{c.text});
}

// Lines `info` sends.
constexpr usize k_info_lines = 6;

// info KEY VALUE for line i < k_info_lines: arm, version, protocol, loop_hz, max_line,
// report_max_hz.
template <typename T, usize C>
void format_info(LineBuffer<C>& b, usize i, const char* arm, const char* version, T loop_hz) {
  b.clear();
  b.put("info ");
  switch (i) {
    case 0:
      b.put("arm ");
      b.put_word(arm);
      return;
    case 1:
      b.put("version ");
      b.put_word(version);
      return;
    case 2:
      b.put("protocol ");
      b.put_uint(k_protocol_version);
      return;
    case 3:
      b.put("loop_hz ");
      b.put_significant(loop_hz, k_param_digits);
      return;
    case 4:
      b.put("max_line ");
      b.put_uint(static_cast<u32>(k_max_line));
      return;
    default:
      b.put("report_max_hz ");
      b.put_uint(static_cast<u32>(k_max_report_hz));
      return;
  }
}

}  // namespace protocol
}  // namespace tendril
