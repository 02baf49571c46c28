// One line of text to a Request, or the reason it is not one.
//
// Words are separated by spaces or tabs and compared without regard to case; the first is the
// command (commands.hpp). The parser checks what can be checked without the arm: the count of
// arguments, that numbers are finite decimals (number.hpp), and each argument's domain (motor
// 1..3, a positive speed, a known plane or axis, a report rate in [0, 100] Hz, a duty in
// [0, 100] %). Whether a target is reachable or a joint within its range is the controller's
// business. On failure the result names the problem, the argument and the word as sent, so
// that format.hpp can write a message such as
//   error 100 invalid_argument: move SPEED_mm_s: '-5' is not > 0
// The request's numbers are in protocol units (mm, deg, mm/s, deg/s, %, Hz), see messages.hpp.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/commands.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/number.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/protocol/texts.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// Highest status report rate `report` accepts (Hz).
constexpr int k_max_report_hz = 100;

// Why a line is not a request.
enum class ParseProblem : u8 {
  None = 0,
  NoCommand = 1,    // nothing before the checksum (400)
  UnknownVerb = 2,  // the first word is not a command (400)
  ArgCount = 3,     // too few or too many arguments (100)
  NotANumber = 4,   // an argument that must be a finite decimal number is not one (100)
  NotInDomain = 5,  // a word or number outside what the argument allows (100)
  BadName = 6,      // get/set: a name that cannot be a parameter's (406)
};

struct ParseError {
  ParseProblem problem;
  Verb verb;           // the command, unless NoCommand/UnknownVerb
  FlashText what;      // the argument's name ("MOTOR", "SPEED_mm_s"), "" for the command
  FlashText expected;  // ArgCount: the counts allowed ("3 or 4"); NotInDomain: what is
                       // allowed ("1, 2 or 3", "> 0"); otherwise ""
                       // (both in program memory: texts.hpp)
  const char* token;   // the offending word as sent (not NUL-terminated)
  u8 token_len;
  u8 given;  // ArgCount: the number of arguments given
};

template <typename T>
struct ParseResult {
  Status status;  // Ok, UnknownCommand, InvalidArgument or UnknownParameter
  Request<T> request;
  ParseError error;
};

// A word of the line.
struct Token {
  const char* s;
  u8 n;
};

namespace parse_detail {

// Most words a request has: the command and five arguments (jog's three are the most).
constexpr usize k_max_words = 6;

template <typename T, usize N, usize M>
ParseResult<T> failure(ParseResult<T> r, Status s, ParseProblem p, const FlashChars<N>& what,
                       const FlashChars<M>& expected, const Token& t) {
  r.status = s;
  r.error.problem = p;
  r.error.what = FlashText{what.c};
  r.error.expected = FlashText{expected.c};
  r.error.token = t.s;
  r.error.token_len = t.n;
  return r;
}

template <typename T, usize N>
ParseResult<T> count_error(ParseResult<T> r, const FlashChars<N>& expected, usize given) {
  r.status = Status::InvalidArgument;
  r.error.problem = ParseProblem::ArgCount;
  r.error.expected = FlashText{expected.c};
  r.error.given = static_cast<u8>(given > 255 ? 255 : given);
  return r;
}

// Index of the word among the n `words` (program memory), or -1.
template <usize N, usize K>
int match_word(const Token& t, const FlashChars<N> (&words)[K]) {
  for (usize i = 0; i < K; ++i) {
    if (equals_word(t.s, t.n, FlashText{words[i].c})) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace parse_detail

// Parses the n characters at text (one line, without terminator or checksum).
template <typename T>
ParseResult<T> parse_request(const char* text, usize n) {
  using parse_detail::count_error;
  using parse_detail::failure;
  ParseResult<T> r{};
  r.status = Status::Ok;
  const Texts& x = texts();
  r.error = ParseError{
      ParseProblem::None, Verb::Help, FlashText{x.empty.c}, FlashText{x.empty.c}, text, 0, 0};
  Request<T>& q = r.request;
  q.verb = Verb::Help;
  // Split into words.
  Token w[parse_detail::k_max_words] = {};
  usize words = 0;
  for (usize i = 0; i < n;) {
    while (i < n && is_blank(text[i])) ++i;
    if (i >= n) break;
    const usize start = i;
    while (i < n && !is_blank(text[i])) ++i;
    if (words < parse_detail::k_max_words) {
      const usize len = i - start;
      w[words] = Token{text + start, static_cast<u8>(len > 255 ? 255 : len)};
    }
    ++words;
  }
  if (words == 0) {
    r.status = Status::UnknownCommand;
    r.error.problem = ParseProblem::NoCommand;
    return r;
  }
  // The command.
  usize v = 0;
  while (v < k_command_count && !equals_word(w[0].s, w[0].n, command_word(v))) ++v;
  if (v == k_command_count) {
    return failure(r, Status::UnknownCommand, ParseProblem::UnknownVerb, x.empty, x.empty, w[0]);
  }
  q.verb = static_cast<Verb>(v);
  r.error.verb = q.verb;
  const usize argc = words - 1;
  const Token* a = w + 1;

  // A finite number into out, or r becomes the failure naming the argument.
  auto number = [&r, &x](const Token& t, const Word& what, T& out) {
    if (parse_number(t.s, t.n, out)) return true;
    r = failure(r, Status::InvalidArgument, ParseProblem::NotANumber, what, x.empty, t);
    return false;
  };
  switch (q.verb) {
    case Verb::Help:
    case Verb::Info:
    case Verb::Params:
    case Verb::Status:
    case Verb::Calibrate:
    case Verb::Stop:
    case Verb::Clear:
    case Verb::Estop:
      if (argc != 0) return count_error(r, x.count_none, argc);
      return r;

    case Verb::Get:
    case Verb::Set: {
      const bool set = q.verb == Verb::Set;
      if (argc != (set ? 2u : 1u)) return count_error(r, set ? x.count_2 : x.count_1, argc);
      const Token& name = a[0];
      bool ok = name.n <= k_max_name;
      for (usize i = 0; ok && i < name.n; ++i) {
        const char c = to_lower(name.s[i]);
        ok = (c >= 'a' && c <= 'z') || is_digit(c) || c == '_';
      }
      if (!ok) {
        return failure(r, Status::UnknownParameter, ParseProblem::BadName, x.arg_name, x.empty,
                       name);
      }
      for (usize i = 0; i < name.n; ++i) q.name[i] = to_lower(name.s[i]);
      q.name[name.n] = '\0';
      if (set) {
        if (!number(a[1], x.arg_value, q.arg[0])) return r;
        q.argc = 1;
      }
      return r;
    }

    case Verb::Jog: {
      if (argc < 2 || argc > 3) return count_error(r, x.count_2_3, argc);
      if (a[0].n != 1 || a[0].s[0] < '1' || a[0].s[0] > '3') {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_motor,
                       x.allow_motor, a[0]);
      }
      q.selector = static_cast<u8>(a[0].s[0] - '0');
      const char d = a[1].n == 1 ? a[1].s[0] : '\0';
      if (d != '+' && d != '-' && d != '0') {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_direction,
                       x.allow_direction, a[1]);
      }
      q.direction = static_cast<i8>(d == '+' ? 1 : (d == '-' ? -1 : 0));
      if (argc == 3) {
        if (!number(a[2], x.arg_duty, q.arg[0])) return r;
        if (!(q.arg[0] >= 0 && q.arg[0] <= 100)) {
          return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_duty,
                         x.allow_percent, a[2]);
        }
        q.argc = 1;
      }
      return r;
    }

    case Verb::Move:
    case Verb::Joints: {
      if (argc < 3 || argc > 4) return count_error(r, x.count_3_4, argc);
      const Word(&names)[4] = q.verb == Verb::Move ? x.arg_xyz : x.arg_joint;
      for (usize i = 0; i < argc; ++i) {
        if (!number(a[i], names[i], q.arg[i])) return r;
      }
      if (argc == 4 && !(q.arg[3] > 0)) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, names[3],
                       x.allow_positive, a[3]);
      }
      q.argc = static_cast<u8>(argc);
      return r;
    }

    case Verb::Run: {
      if (argc < 1 || argc > 2) return count_error(r, x.count_1_2, argc);
      const int shape = parse_detail::match_word(a[0], x.shapes);
      if (shape < 0) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_shape,
                       x.allow_shape, a[0]);
      }
      if (shape == 1) {
        if (argc != 1) return count_error(r, x.count_square, argc);
        q.selector = static_cast<u8>(RunShape::Square);
        return r;
      }
      if (argc != 2) return count_error(r, x.count_circle, argc);
      const int plane = parse_detail::match_word(a[1], x.planes);
      if (plane < 0) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_plane,
                       x.allow_plane, a[1]);
      }
      q.selector = static_cast<u8>(plane);  // RunShape::CircleXy, CircleXz, CircleYz
      return r;
    }

    case Verb::Point: {
      if (argc != 2) return count_error(r, x.count_2, argc);
      const int axis = parse_detail::match_word(a[0], x.axes);
      if (axis < 0) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_axis,
                       x.allow_axis, a[0]);
      }
      q.selector = static_cast<u8>(axis);
      if (!number(a[1], x.arg_step, q.arg[0])) return r;
      q.argc = 1;
      return r;
    }

    case Verb::Gripper:
    case Verb::Reduced: {
      const bool gripper = q.verb == Verb::Gripper;
      if (argc != 1) return count_error(r, x.count_1, argc);
      const int which = parse_detail::match_word(a[0], gripper ? x.grip : x.onoff);
      if (which < 0) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain,
                       gripper ? x.arg_state : x.arg_mode, gripper ? x.allow_grip : x.allow_onoff,
                       a[0]);
      }
      q.selector = static_cast<u8>(which);  // 1 open/on, 0 close/off
      return r;
    }

    case Verb::Report: {
      if (argc != 1) return count_error(r, x.count_1, argc);
      if (!number(a[0], x.arg_rate, q.arg[0])) return r;
      if (!(q.arg[0] >= 0 && q.arg[0] <= k_max_report_hz)) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_rate,
                       x.allow_percent, a[0]);
      }
      q.argc = 1;
      return r;
    }
  }
  return r;
}

// Parses a NUL-terminated line (see above).
template <typename T>
ParseResult<T> parse_request(const char* text) {
  return parse_request<T>(text, text_length(text));
}

}  // namespace protocol
}  // namespace tendril
