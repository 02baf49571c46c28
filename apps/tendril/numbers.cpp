#include "numbers.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "error.hpp"

namespace tendril::cli {

namespace {

struct Parsed {
  bool whole;  // strtod consumed every character
  double value;
  bool overflow;
};

Parsed read_double(std::string_view s) {
  const std::string text(s);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const bool whole = !text.empty() && end == text.c_str() + text.size();
  // ERANGE also reports underflow (1e-400 reads as 0 or a subnormal, which is fine).
  const bool overflow = errno == ERANGE && std::fabs(v) == HUGE_VAL;
  return Parsed{whole, v, overflow};
}

}  // namespace

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

double parse_number(std::string_view token, std::string_view what) {
  const std::string_view t = trim(token);
  const std::string shown(t);
  if (t.empty()) throw CliError::input(std::string(what) + ": an empty value is not a number");
  const Parsed p = read_double(t);
  if (!p.whole) throw CliError::input(std::string(what) + ": '" + shown + "' is not a number");
  if (p.overflow)
    throw CliError::input(std::string(what) + ": '" + shown +
                          "' is too large (not a finite double-precision number)");
  if (!std::isfinite(p.value))
    throw CliError::input(std::string(what) + ": '" + shown + "' is not a finite number");
  return p.value;
}

std::vector<double> parse_numbers(const std::vector<std::string>& tokens,
                                  const std::vector<std::string>& names) {
  std::vector<double> out;
  out.reserve(tokens.size());
  for (std::size_t i = 0; i < tokens.size(); ++i)
    out.push_back(parse_number(tokens[i], i < names.size() ? names[i] : "value"));
  return out;
}

bool is_negative_number(std::string_view token) {
  if (token.size() < 2 || token[0] != '-') return false;
  return read_double(token).whole;
}

std::string unguard(std::string token) {
  if (token.size() > 1 && token[0] == ' ' && is_negative_number(std::string_view(token).substr(1)))
    token.erase(token.begin());
  return token;
}

std::vector<std::string> guard_negative_numbers(int argc, const char* const* argv) {
  std::vector<std::string> args;
  args.reserve(static_cast<std::size_t>(argc));
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i] != nullptr ? argv[i] : "";
    if (i > 0 && is_negative_number(a)) a.insert(a.begin(), ' ');
    args.push_back(std::move(a));
  }
  return args;
}

}  // namespace tendril::cli
