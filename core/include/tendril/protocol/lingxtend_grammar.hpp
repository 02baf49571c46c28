// The LingXtend arm's grammar for the protocol session: Session<T, Device, Sink,
// lx::Grammar<T>> speaks it (session.hpp lists what a Grammar provides). The verbs and the
// request are in lingxtend_commands.hpp, the parser in lingxtend_parser.hpp, the lines in
// lingxtend_format.hpp; docs/protocol.md ("The LingXtend grammar") is the user's reference.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/lingxtend_commands.hpp"
#include "tendril/protocol/lingxtend_format.hpp"
#include "tendril/protocol/lingxtend_parser.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"

namespace tendril {
namespace protocol {
namespace lx {

template <typename T>
struct Grammar {
  using Request = lx::Request<T>;
  using Parsed = ParseResult<T>;
  using Report = StatusReport<T>;
  static constexpr Verb help = Verb::Help;
  static constexpr Verb info = Verb::Info;
  static constexpr Verb params = Verb::Params;
  static constexpr Verb get = Verb::Get;
  static constexpr Verb set = Verb::Set;
  static constexpr Verb status = Verb::Status;
  static constexpr Verb report = Verb::Report;
  static constexpr Verb estop = Verb::Estop;
  static constexpr usize help_lines = k_help_lines;
  // `clear` answers once the drives are enabled again: lines that arrive meanwhile wait.
  static constexpr usize held_lines = 4;

  static Parsed parse(const char* text, usize n) { return parse_request<T>(text, n); }
  template <usize C>
  static void format_parse_error(LineBuffer<C>& b, const Parsed& r) {
    lx::format_parse_error(b, r);
  }
  template <usize C>
  static void format_help(LineBuffer<C>& b, usize i) {
    lx::format_help(b, i);
  }
  template <usize C, typename Str>
  static void format_event(LineBuffer<C>& b, const Event<T>& e, Str arm, Str version) {
    lx::format_event(b, e, arm, version);
  }
  template <usize C>
  static void format_error(LineBuffer<C>& b, Status s, const Detail<T>& d,
                           const ErrorContext<T, Verb>& c) {
    lx::format_error(b, s, d, c);
  }
  template <usize C>
  static void format_status(LineBuffer<C>& b, const Report& s) {
    lx::format_status(b, s);
  }
};

}  // namespace lx
}  // namespace protocol
}  // namespace tendril
