// An independent reading of docs/protocol.md's LingXtend grammar with the standard library,
// the fuzzers' oracle for lx::parse_request (lingxtend_parser.hpp): whether a received line
// must reach the controller, and as what request. Framing, numbers and names are the worm
// grammar's (reference_parser.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reference_parser.hpp"
#include "tendril/protocol/lingxtend_commands.hpp"

namespace tendril::protocol::lx::test {

struct ReferenceRequest {
  Verb verb;
  int selector = 0;  // move: 0 scurve, 1 linear10
  std::vector<double> args;
  std::string name;
};

// The request a received line (realtime bytes removed, no terminator) is, if it is a valid one.
template <typename T>
std::optional<ReferenceRequest> reference_parse(const std::string& raw) {
  using protocol::test::lower;
  const std::optional<std::vector<std::string>> words_or = protocol::test::reference_words(raw);
  if (!words_or) return std::nullopt;
  const std::vector<std::string>& w = *words_or;
  static const char* const words[] = {"help",   "info",      "params", "get",    "set",
                                      "status", "report",    "calibrate", "joints", "move",
                                      "rotate", "duck",      "hold",   "base",   "stop",
                                      "clear",  "estop"};
  const std::string verb = lower(w[0]);
  int v = -1;
  for (int i = 0; i < 17; ++i) {
    if (verb == words[i]) v = i;
  }
  if (v < 0) return std::nullopt;
  ReferenceRequest r;
  r.verb = static_cast<Verb>(v);
  std::size_t argc = w.size() - 1;
  const auto numbers = [&](std::size_t n) {
    for (std::size_t i = 1; i <= n; ++i) {
      double x = 0;
      if (!protocol::test::reference_number<T>(w[i], x)) return false;
      r.args.push_back(x);
    }
    return true;
  };
  switch (r.verb) {
    case Verb::Help:
    case Verb::Info:
    case Verb::Params:
    case Verb::Status:
    case Verb::Hold:
    case Verb::Stop:
    case Verb::Clear:
    case Verb::Estop:
      if (argc != 0) return std::nullopt;
      return r;
    case Verb::Get:
    case Verb::Set: {
      if (argc != (r.verb == Verb::Set ? 2u : 1u)) return std::nullopt;
      if (!protocol::test::reference_name(w[1])) return std::nullopt;
      r.name = lower(w[1]);
      if (r.verb == Verb::Set) {
        double x = 0;
        if (!protocol::test::reference_number<T>(w[2], x)) return std::nullopt;
        r.args.push_back(x);
      }
      return r;
    }
    case Verb::Report:
      if (argc != 1 || !numbers(1) || !(r.args[0] >= 0 && r.args[0] <= 100)) return std::nullopt;
      return r;
    case Verb::Calibrate:
      if ((argc != 0 && argc != 6) || !numbers(argc)) return std::nullopt;
      return r;
    case Verb::Joints:
    case Verb::Duck:
      if (argc != 6 || !numbers(6)) return std::nullopt;
      return r;
    case Verb::Base:
      if (argc != 3 || !numbers(3)) return std::nullopt;
      return r;
    case Verb::Rotate:
      if (argc < 1 || argc > 2 || !numbers(argc)) return std::nullopt;
      return r;
    case Verb::Move: {
      // X Y Z [PITCH ROLL] [scurve|linear10]
      if (argc == 4 || argc == 6) {
        const std::string mode = lower(w[argc]);
        if (mode == "scurve") {
          r.selector = 0;
        } else if (mode == "linear10") {
          r.selector = 1;
        } else {
          return std::nullopt;
        }
        --argc;
      }
      if ((argc != 3 && argc != 5) || !numbers(argc)) return std::nullopt;
      return r;
    }
  }
  return std::nullopt;
}

// True for the verbs the session answers itself (the rest go to the controller's handle()).
inline bool answered_by_session(Verb v) {
  return v == Verb::Help || v == Verb::Info || v == Verb::Params || v == Verb::Get ||
         v == Verb::Status || v == Verb::Report;
}

}  // namespace tendril::protocol::lx::test
