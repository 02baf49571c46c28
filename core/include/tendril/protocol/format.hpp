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
#include "tendril/protocol/texts.hpp"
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
  b.put(texts().ok);
}

// 'word' as sent, shortened to k_max_quoted characters.
template <usize C>
void put_quoted(LineBuffer<C>& b, const char* s, usize n) {
  b.put('\'');
  b.put(s, n > k_max_quoted ? k_max_quoted : n);
  if (n > k_max_quoted) {
    for (int i = 0; i < 3; ++i) b.put('.');
  }
  b.put('\'');
}

// `error CODE NAME: `
template <usize C>
void put_error_head(LineBuffer<C>& b, Status s) {
  b.clear();
  b.put(texts().error);
  put_code_head(b, s);
}

// error CODE NAME: MESSAGE for a controller reply (or a session-level refusal).
template <typename T, usize C, typename V>
void format_error(LineBuffer<C>& b, Status s, const Detail<T>& d, const ErrorContext<T, V>& c) {
  put_error_head(b, s);
  put_detail_message(b, s, d, c);
}

// error ... for a line that did not parse, in any grammar: `Result` is the grammar's parse
// result (status and a ParseError of the same fields as parser.hpp's), `Words` names its
// commands: static FlashText word(usize) and args(usize), indexed by the verb.
template <typename Words, typename Result, usize C>
void put_parse_error(LineBuffer<C>& b, const Result& r) {
  const Texts& x = texts();
  const auto& e = r.error;
  put_error_head(b, r.status);
  switch (e.problem) {
    case ParseProblem::NoCommand:
      b.put(x.no_command);
      return;
    case ParseProblem::UnknownVerb:
      put_quoted(b, e.token, e.token_len);
      b.put(x.is_not_a_command);
      return;
    case ParseProblem::ArgCount: {
      const usize v = static_cast<usize>(e.verb);
      const bool one = flash_char(e.expected.p) == '1' && flash_char(e.expected.p + 1) == '\0';
      b.put(Words::word(v));
      b.put(x.takes);
      b.put(e.expected);
      b.put(one ? x.argument_comma : x.arguments_comma);
      b.put_uint(e.given);
      b.put(x.given_open);
      b.put(Words::word(v));
      if (!is_empty(Words::args(v))) {
        b.put(' ');
        b.put(Words::args(v));
      }
      b.put(')');
      return;
    }
    case ParseProblem::NotANumber:
    case ParseProblem::NotInDomain:
    case ParseProblem::BadName:
      b.put(Words::word(static_cast<usize>(e.verb)));
      b.put(' ');
      b.put(e.what);
      b.put(':');
      b.put(' ');
      put_quoted(b, e.token, e.token_len);
      if (e.problem == ParseProblem::NotANumber) {
        b.put(x.is_not_a_number);
      } else if (e.problem == ParseProblem::BadName) {
        b.put(x.is_not_a_parameter);
      } else {
        b.put(x.is_not);
        b.put(e.expected);
      }
      return;
    case ParseProblem::None:
      break;
  }
  b.put(x.not_understood);
}

// The worm arm's command words (commands.hpp), for put_parse_error.
struct WormWords {
  static FlashText word(usize i) { return command_word(i); }
  static FlashText args(usize i) { return command_args(i); }
};

// error ... for a line that did not parse (parser.hpp).
template <typename T, usize C>
void format_parse_error(LineBuffer<C>& b, const ParseResult<T>& r) {
  put_parse_error<WormWords>(b, r);
}

// error ... for a line the reader discarded (line_reader.hpp).
template <usize C>
void format_reader_error(LineBuffer<C>& b, const ReaderOutput& o) {
  const Texts& x = texts();
  put_error_head(b, o.error);
  if (o.error == Status::LineTooLong) {
    b.put(x.over);
    b.put_uint(static_cast<u32>(k_max_line));
    b.put(x.characters_discarded);
  } else {
    b.put(x.byte_0x);
    b.put_hex2(o.bad_byte);
    b.put(x.in_column);
    b.put_uint(o.bad_column);
    b.put(x.not_printable);
  }
}

// error 401 ... for a line whose checksum failed (checksum.hpp).
template <usize C>
void format_checksum_error(LineBuffer<C>& b, const ChecksumCheck& c) {
  const Texts& x = texts();
  put_error_head(b, Status::BadChecksum);
  if (c.malformed) {
    b.put(x.star_malformed);
    return;
  }
  b.put(x.sent_star);
  b.put_hex2(c.given);
  b.put(x.texts_is_star);
  b.put_hex2(c.computed);
}

// " KEY="
template <usize C>
void put_key(LineBuffer<C>& b, const Tiny& key) {
  b.put(' ');
  b.put(key);
  b.put('=');
}

// " KEY=v1,v2,..." with the protocol's decimals.
template <typename T, usize C, usize N>
void put_vector(LineBuffer<C>& b, const Tiny& key, const T (&v)[N]) {
  put_key(b, key);
  for (usize i = 0; i < N; ++i) {
    if (i > 0) b.put(',');
    b.put_fixed(v[i], k_value_decimals);
  }
}

template <usize C>
void put_flag(LineBuffer<C>& b, const Tiny& key, bool on) {
  put_key(b, key);
  b.put(on ? '1' : '0');
}

// status state=... cal=... q=... p=... tq=... tp=... fault=... queue=... hold=... reduced=...
// grip=... t=...
// The part every arm's status line shares: "status state=... cal=... q=... p=... tq=...
// tp=... fault=..." (the joints as many as the arm has).
template <typename T, usize C, usize J>
void put_status_head(LineBuffer<C>& b, State state, bool calibrated, const T (&q)[J],
                     const T (&p_mm)[3], const T (&target_q)[J], const T (&target_mm)[3],
                     Status fault) {
  const Texts& x = texts();
  b.clear();
  b.put(x.status);
  put_key(b, x.key_state);
  b.put(state_word(state));
  put_flag(b, x.key_cal, calibrated);
  put_vector(b, x.key_q, q);
  put_vector(b, x.key_p, p_mm);
  put_vector(b, x.key_tq, target_q);
  put_vector(b, x.key_tp, target_mm);
  put_key(b, x.key_fault);
  if (fault == Status::Ok) {
    b.put(x.none);
  } else {
    b.put(status_text(fault));
  }
}

template <typename T, usize C>
void format_status(LineBuffer<C>& b, const StatusReport<T>& s) {
  const Texts& x = texts();
  put_status_head(b, s.state, s.calibrated, s.joints_deg, s.position_mm, s.target_joints_deg,
                  s.target_mm, s.fault);
  put_key(b, x.key_queue);
  b.put_uint(s.queued);
  put_flag(b, x.key_hold, s.feed_hold);
  put_flag(b, x.key_reduced, s.reduced_speed);
  put_key(b, x.key_grip);
  b.put(s.gripper_closed ? x.closed : x.open);
  b.put(x.key_t);
  b.put_fixed(s.time_s, k_time_decimals);
}

// event motion_complete | event alarm CODE NAME: MESSAGE | event boot ARM VERSION [...]
// `Str` (arm and version) is `const char*` for strings in RAM or FlashText for strings in
// program memory, as the device returns them.
template <typename T, usize C, typename Str>
void format_event(LineBuffer<C>& b, const Event<T>& e, Str arm, Str version) {
  const Texts& x = texts();
  b.clear();
  b.put(x.event);
  const ErrorContext<T> none{};
  switch (e.kind) {
    case EventKind::MotionComplete:
      b.put(x.motion_complete);
      return;
    case EventKind::AlarmRaised:
      b.put(x.alarm);
      put_code_head(b, e.status);
      put_detail_message(b, e.status, e.detail, none);
      return;
    case EventKind::Boot:
      b.put(x.boot);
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
  b.put(x.unknown);
}

// param NAME VALUE UNIT [MIN, MAX]
template <typename T, usize C>
void format_param(LineBuffer<C>& b, const ParamInfo<T>& p) {
  b.clear();
  b.put(texts().param);
  b.put_word(FlashText{p.name != nullptr ? p.name : texts().empty.c});
  b.put(' ');
  b.put_significant(p.value, k_param_digits);
  b.put(' ');
  b.put_word(FlashText{p.unit != nullptr ? p.unit : texts().empty.c});
  b.put(' ');
  b.put('[');
  b.put_significant(p.min, k_param_digits);
  b.put(',');
  b.put(' ');
  b.put_significant(p.max, k_param_digits);
  b.put(']');
}

// Lines `help` sends: one per command, then one per real-time byte.
constexpr usize k_help_lines = k_command_count + k_realtime_help_count;

// help WORD [ARGS]: DESCRIPTION, for line i < k_help_lines.
template <usize C>
void format_help(LineBuffer<C>& b, usize i) {
  const CommandSpec& c = i < k_command_count ? command_spec(i) : realtime_help(i - k_command_count);
  b.clear();
  b.put(texts().help);
  b.put(FlashText{c.word});
  if (!is_empty(FlashText{c.args})) {
    b.put(' ');
    b.put(FlashText{c.args});
  }
  b.put(':');
  b.put(' ');
  b.put(FlashText{c.text});
}

// Lines `info` sends.
constexpr usize k_info_lines = 6;

// info KEY VALUE for line i < k_info_lines: arm, version, protocol, loop_hz, max_line,
// report_max_hz. `Str` as for format_event.
template <typename T, usize C, typename Str>
void format_info(LineBuffer<C>& b, usize i, Str arm, Str version, T loop_hz) {
  const Texts& x = texts();
  b.clear();
  b.put(x.info);
  switch (i) {
    case 0:
      b.put(x.info_arm);
      b.put_word(arm);
      return;
    case 1:
      b.put(x.info_version);
      b.put_word(version);
      return;
    case 2:
      b.put(x.info_protocol);
      b.put_uint(k_protocol_version);
      return;
    case 3:
      b.put(x.info_loop_hz);
      b.put_significant(loop_hz, k_param_digits);
      return;
    case 4:
      b.put(x.info_max_line);
      b.put_uint(static_cast<u32>(k_max_line));
      return;
    default:
      b.put(x.info_report_max_hz);
      b.put_uint(static_cast<u32>(k_max_report_hz));
      return;
  }
}

}  // namespace protocol
}  // namespace tendril
