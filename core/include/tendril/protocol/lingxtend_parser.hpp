// One line of the LingXtend grammar to a Request, or the reason it is not one.
//
// The same rules as the worm arm's parser (parser.hpp): words separated by blanks, compared
// without regard to case; the first is the command (lingxtend_commands.hpp); the count of
// arguments and that numbers are finite decimals are checked here, reachability and ranges
// are the controller's. `move` takes an optional mode word after its numbers:
//   move X Y Z [PITCH ROLL] [scurve|linear10]
// On failure the result names the problem, the argument and the word as sent, e.g.
//   error 100 invalid_argument: move MODE: 'fast' is not scurve or linear10
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/lingxtend_commands.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/number.hpp"
#include "tendril/protocol/parser.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/protocol/texts.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {
namespace lx {

struct ParseError {
  ParseProblem problem;  // the worm parser's problems (parser.hpp)
  Verb verb;
  FlashText what;      // the argument's name, "" for the command
  FlashText expected;  // ArgCount: the counts allowed; NotInDomain: what is allowed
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

namespace parse_detail {

// The command and seven arguments: more words than any command takes are counted, not kept.
constexpr usize k_max_words = 8;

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

}  // namespace parse_detail

// Parses the n characters at text (one line, without terminator or checksum).
template <typename T>
ParseResult<T> parse_request(const char* text, usize n) {
  using parse_detail::count_error;
  using parse_detail::failure;
  ParseResult<T> r{};
  r.status = Status::Ok;
  const Texts& x = texts();
  const LxTexts& lx = lx_texts();
  r.error = ParseError{
      ParseProblem::None, Verb::Help, FlashText{x.empty.c}, FlashText{x.empty.c}, text, 0, 0};
  Request<T>& q = r.request;
  q.verb = Verb::Help;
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
  usize v = 0;
  while (v < k_command_count && !equals_word(w[0].s, w[0].n, command_word(v))) ++v;
  if (v == k_command_count) {
    return failure(r, Status::UnknownCommand, ParseProblem::UnknownVerb, x.empty, x.empty, w[0]);
  }
  q.verb = static_cast<Verb>(v);
  r.error.verb = q.verb;
  const usize argc = words - 1;
  const Token* a = w + 1;

  // The first k arguments as finite numbers named by `names`, or r becomes the failure.
  auto numbers = [&r, &x, a](usize k, const Word* names) {
    for (usize i = 0; i < k; ++i) {
      if (!parse_number(a[i].s, a[i].n, r.request.arg[i])) {
        r = failure(r, Status::InvalidArgument, ParseProblem::NotANumber, names[i], x.empty, a[i]);
        return false;
      }
    }
    r.request.argc = static_cast<u8>(k);
    return true;
  };
  switch (q.verb) {
    case Verb::Help:
    case Verb::Info:
    case Verb::Params:
    case Verb::Status:
    case Verb::Hold:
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
        if (!parse_number(a[1].s, a[1].n, q.arg[0])) {
          return failure(r, Status::InvalidArgument, ParseProblem::NotANumber, x.arg_value, x.empty,
                         a[1]);
        }
        q.argc = 1;
      }
      return r;
    }

    case Verb::Report:
      if (argc != 1) return count_error(r, x.count_1, argc);
      if (!parse_number(a[0].s, a[0].n, q.arg[0])) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotANumber, x.arg_rate, x.empty,
                       a[0]);
      }
      if (!(q.arg[0] >= 0 && q.arg[0] <= k_max_report_hz)) {
        return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, x.arg_rate,
                       x.allow_percent, a[0]);
      }
      q.argc = 1;
      return r;

    case Verb::Calibrate:
      if (argc != 0 && argc != 6) return count_error(r, lx.count_0_6, argc);
      numbers(argc, lx.arg_joint);
      return r;

    case Verb::Joints:
      if (argc != 6) return count_error(r, lx.count_6, argc);
      numbers(6, lx.arg_joint);
      return r;

    case Verb::Duck:
      if (argc != 6) return count_error(r, lx.count_6, argc);
      numbers(6, lx.arg_duck);
      return r;

    case Verb::Base:
      if (argc != 3) return count_error(r, lx.count_3, argc);
      numbers(3, lx.arg_base);
      return r;

    case Verb::Rotate:
      if (argc < 1 || argc > 2) return count_error(r, lx.count_1_2, argc);
      numbers(argc, lx.arg_rotate);
      return r;

    case Verb::Move: {
      // The numbers, then optionally the mode: 3, 4 (mode), 5 or 6 (mode) words.
      usize k = argc;
      if (argc == 4 || argc == 6) {
        const Token& m = a[argc - 1];
        int mode = -1;
        for (usize i = 0; i < 2 && mode < 0; ++i) {
          if (equals_word(m.s, m.n, FlashText{lx.modes[i].c})) mode = static_cast<int>(i);
        }
        if (mode < 0) {
          T ignored;
          if (parse_number(m.s, m.n, ignored)) return count_error(r, lx.count_3_6, argc);
          return failure(r, Status::InvalidArgument, ParseProblem::NotInDomain, lx.arg_mode,
                         lx.allow_mode, m);
        }
        q.selector = static_cast<u8>(mode);
        k = argc - 1;
      }
      if (k != 3 && k != 5) return count_error(r, lx.count_3_6, argc);
      // A mode word where a number belongs: the numbers are too few, say so.
      for (usize i = 0; i < 2 && k == argc; ++i) {
        if (equals_word(a[k - 1].s, a[k - 1].n, FlashText{lx.modes[i].c})) {
          return count_error(r, lx.count_3_6, argc);
        }
      }
      numbers(k, lx.arg_xyz);
      return r;
    }
  }
  return r;
}

template <typename T>
ParseResult<T> parse_request(const char* text) {
  return parse_request<T>(text, text_length(text));
}

}  // namespace lx
}  // namespace protocol
}  // namespace tendril
