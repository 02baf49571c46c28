// An independent reading of docs/protocol.md's request grammar with the standard library
// (strings, strtod), used as the oracle for the parser and the session in the random-stream
// test and the fuzzer: it says whether a received line must reach the controller, and as
// what request.
#pragma once

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tendril/protocol/messages.hpp"

namespace tendril::protocol::test {

struct ReferenceRequest {
  Verb verb;
  int selector = 0;
  int direction = 0;
  std::vector<double> args;
  std::string name;
};

// True if s is a decimal number the protocol accepts, with its value in T.
template <typename T>
bool reference_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.' &&
        c != 'e' && c != 'E') {
      return false;
    }
  }
  char* end = nullptr;
  errno = 0;
  const double v = sizeof(T) == sizeof(float) ? static_cast<double>(std::strtof(s.c_str(), &end))
                                              : std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The words of a received line (realtime bytes removed, no terminator) once its length, its
// bytes and its checksum pass; nullopt for a line that must be answered with an error. Both
// grammars frame their lines so (lingxtend_reference_parser.hpp is the other's oracle).
inline std::optional<std::vector<std::string>> reference_words(const std::string& raw) {
  if (raw.size() > k_max_line) return std::nullopt;
  for (unsigned char c : raw) {
    if ((c < 0x20 && c != '\t') || c >= 0x7f) return std::nullopt;
  }
  std::string text = raw;
  const std::size_t star = raw.rfind('*');
  if (star != std::string::npos) {
    if (raw.size() - star != 3 || !std::isxdigit(static_cast<unsigned char>(raw[star + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(raw[star + 2]))) {
      return std::nullopt;
    }
    unsigned x = 0;
    for (std::size_t i = 0; i < star; ++i) x ^= static_cast<unsigned char>(raw[i]);
    if (x != std::stoul(raw.substr(star + 1), nullptr, 16)) return std::nullopt;
    text = raw.substr(0, star);
  }
  std::vector<std::string> w;
  std::string cur;
  for (char c : text) {
    if (c == ' ' || c == '\t') {
      if (!cur.empty()) w.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) w.push_back(cur);
  if (w.empty()) return std::nullopt;
  return w;
}

// True if s is a parameter name the protocol accepts (compared in lower case).
inline bool reference_name(const std::string& s) {
  if (s.size() > k_max_name) return false;
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(std::tolower(static_cast<unsigned char>(c)));
    if (!std::islower(u) && !std::isdigit(u) && u != '_') return false;
  }
  return true;
}

// The request a received line (realtime bytes removed, no terminator) is, if it is a valid one
// at all; nullopt for every line that must be answered with an error.
template <typename T>
std::optional<ReferenceRequest> reference_parse(const std::string& raw) {
  const std::optional<std::vector<std::string>> words_or = reference_words(raw);
  if (!words_or) return std::nullopt;
  const std::vector<std::string>& w = *words_or;
  static const char* const words[] = {
      "help",   "info", "params", "get",  "set",     "status", "calibrate", "jog",   "move",
      "joints", "run",  "point",  "stop", "gripper", "clear",  "report",    "estop", "reduced"};
  const std::string verb = lower(w[0]);
  int v = -1;
  for (int i = 0; i < 18; ++i) {
    if (verb == words[i]) v = i;
  }
  if (v < 0) return std::nullopt;
  ReferenceRequest r;
  r.verb = static_cast<Verb>(v);
  const std::size_t argc = w.size() - 1;
  auto num = [&](std::size_t i) {
    double x = 0;
    if (!reference_number<T>(w[i], x)) return false;
    r.args.push_back(x);
    return true;
  };
  switch (r.verb) {
    case Verb::Help:
    case Verb::Info:
    case Verb::Params:
    case Verb::Status:
    case Verb::Calibrate:
    case Verb::Stop:
    case Verb::Clear:
    case Verb::Estop:
      if (argc != 0) return std::nullopt;
      return r;
    case Verb::Get:
    case Verb::Set: {
      if (argc != (r.verb == Verb::Set ? 2u : 1u)) return std::nullopt;
      if (!reference_name(w[1])) return std::nullopt;
      r.name = lower(w[1]);
      if (r.verb == Verb::Set && !num(2)) return std::nullopt;
      return r;
    }
    case Verb::Jog:
      if (argc < 2 || argc > 3) return std::nullopt;
      if (w[1] != "1" && w[1] != "2" && w[1] != "3") return std::nullopt;
      r.selector = w[1][0] - '0';
      if (w[2] != "+" && w[2] != "-" && w[2] != "0") return std::nullopt;
      r.direction = w[2] == "+" ? 1 : (w[2] == "-" ? -1 : 0);
      if (argc == 3 && (!num(3) || !(r.args[0] >= 0 && r.args[0] <= 100))) return std::nullopt;
      return r;
    case Verb::Move:
    case Verb::Joints:
      if (argc < 3 || argc > 4) return std::nullopt;
      for (std::size_t i = 1; i <= argc; ++i) {
        if (!num(i)) return std::nullopt;
      }
      if (argc == 4 && !(r.args[3] > 0)) return std::nullopt;
      return r;
    case Verb::Run: {
      if (argc < 1) return std::nullopt;
      const std::string shape = lower(w[1]);
      if (shape == "square" && argc == 1) {
        r.selector = 3;
        return r;
      }
      if (shape != "circle" || argc != 2) return std::nullopt;
      const std::string plane = lower(w[2]);
      r.selector = plane == "xy" ? 0 : plane == "xz" ? 1 : plane == "yz" ? 2 : -1;
      if (r.selector < 0) return std::nullopt;
      return r;
    }
    case Verb::Point: {
      if (argc != 2) return std::nullopt;
      const std::string axis = lower(w[1]);
      r.selector = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
      if (r.selector < 0 || !num(2)) return std::nullopt;
      return r;
    }
    case Verb::Gripper:
    case Verb::Reduced: {
      if (argc != 1) return std::nullopt;
      const std::string a = lower(w[1]);
      const bool g = r.verb == Verb::Gripper;
      if (a == (g ? "open" : "on")) {
        r.selector = 1;
      } else if (a == (g ? "close" : "off")) {
        r.selector = 0;
      } else {
        return std::nullopt;
      }
      return r;
    }
    case Verb::Report:
      if (argc != 1 || !num(1) || !(r.args[0] >= 0 && r.args[0] <= 100)) return std::nullopt;
      return r;
  }
  return std::nullopt;
}

// True if the parser's value equals the reference's within one unit in the last place of T
// (number.hpp rounds twice on long inputs, strtod once).
template <typename T>
bool same_number(T got, double want) {
  const T w = static_cast<T>(want);
  const T d = got > w ? got - w : w - got;
  const T mag = w < 0 ? -w : w;
  return d <= mag * std::numeric_limits<T>::epsilon() || d <= std::numeric_limits<T>::denorm_min();
}

// True for the verbs the session answers itself (the rest go to the controller's handle()).
inline bool answered_by_session(Verb v) {
  return v == Verb::Help || v == Verb::Info || v == Verb::Params || v == Verb::Get ||
         v == Verb::Status || v == Verb::Report;
}

}  // namespace tendril::protocol::test
