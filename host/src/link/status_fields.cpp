// StatusFields: splitting key=value words and reading numbers from them.
#include "tendril/link/status_fields.hpp"

#include <charconv>
#include <cmath>

#include "tendril/link/line_format.hpp"
#include "tendril/link/link_error.hpp"

namespace tendril::link {

std::optional<double> parse_number(std::string_view text) {
  // from_chars takes no '+'; allow one, but not before another sign ("+-1").
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '-' || text.front() == '+')) return std::nullopt;
  }
  if (text.empty()) return std::nullopt;
  double v = 0.0;
  const char* const last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, v);
  if (ec != std::errc() || end != last || !std::isfinite(v)) return std::nullopt;
  return v;
}

StatusFields StatusFields::parse(std::string_view line) {
  StatusFields f;
  f.line_ = std::string(line);
  std::string_view rest = after_first_word(line);
  while (!rest.empty()) {
    const std::string_view word = first_word(rest);
    rest = after_first_word(rest);
    const std::size_t eq = word.find('=');
    const std::string_view key = word.substr(0, eq);
    const std::string_view value = eq == std::string_view::npos ? "" : word.substr(eq + 1);
    if (!key.empty()) f.fields_.insert_or_assign(std::string(key), std::string(value));
  }
  return f;
}

std::optional<std::string> StatusFields::find(std::string_view key) const {
  const auto it = fields_.find(key);
  if (it == fields_.end()) return std::nullopt;
  return it->second;
}

const std::string& StatusFields::text(std::string_view key) const {
  const auto it = fields_.find(key);
  if (it == fields_.end()) {
    throw LinkError(LinkError::Kind::Protocol,
                    "status line has no key '" + std::string(key) + "': " + line_);
  }
  return it->second;
}

void StatusFields::bad_value(std::string_view key, const std::string& value,
                             const char* expected) const {
  throw LinkError(LinkError::Kind::Protocol, "status key '" + std::string(key) + "' is '" + value +
                                                 "', not " + expected + ": " + line_);
}

double StatusFields::number(std::string_view key) const {
  const std::string& value = text(key);
  const std::optional<double> v = parse_number(value);
  if (!v) bad_value(key, value, "a finite number");
  return *v;
}

bool StatusFields::flag(std::string_view key) const {
  const std::string& value = text(key);
  if (value == "1") return true;
  if (value == "0") return false;
  bad_value(key, value, "0 or 1");
}

std::vector<double> StatusFields::numbers(std::string_view key) const {
  const std::string& value = text(key);
  std::vector<double> out;
  std::string_view rest(value);
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::optional<double> v = parse_number(rest.substr(0, comma));
    if (!v) bad_value(key, value, "a comma-separated list of finite numbers");
    out.push_back(*v);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return out;
}

std::vector<double> StatusFields::numbers(std::string_view key, std::size_t count) const {
  std::vector<double> out = numbers(key);
  if (out.size() != count) {
    bad_value(key, text(key), (std::to_string(count) + " comma-separated numbers").c_str());
  }
  return out;
}

}  // namespace tendril::link
