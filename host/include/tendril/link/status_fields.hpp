// The key=value pairs of a status line, read generically.
//
// `status state=idle cal=1 q=0.00,90.00,-90.00 p=475.00,0.00,600.00 fault=none queue=0 t=1.234`
// becomes a map from key to text, with getters that read a value as a number, a 0/1 flag or a
// comma-separated vector of numbers. The client does not fix the set of keys: the controller
// defines them (docs/protocol.md), and a newer controller may add some.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tendril::link {

class StatusFields {
 public:
  using Map = std::map<std::string, std::string, std::less<>>;

  StatusFields() = default;
  // Parses the words after the first one. A word without '=' is a key with an empty value;
  // a repeated key keeps its last value.
  static StatusFields parse(std::string_view line);

  bool has(std::string_view key) const { return fields_.find(key) != fields_.end(); }
  // The value's text, or nullopt when the key is absent.
  std::optional<std::string> find(std::string_view key) const;
  // The value's text; LinkError Protocol naming the key when it is absent.
  const std::string& text(std::string_view key) const;
  // The value as a finite number; LinkError Protocol naming the key and the text otherwise.
  double number(std::string_view key) const;
  // A 0/1 value as a flag; LinkError Protocol for anything else.
  bool flag(std::string_view key) const;
  // A comma-separated list of finite numbers ("0.00,90.00,-90.00").
  std::vector<double> numbers(std::string_view key) const;
  // As numbers(), but also checks that there are exactly `count` of them.
  std::vector<double> numbers(std::string_view key, std::size_t count) const;

  const Map& all() const { return fields_; }
  std::size_t size() const { return fields_.size(); }
  // The line the fields came from, for messages.
  const std::string& line() const { return line_; }

 private:
  [[noreturn]] void bad_value(std::string_view key, const std::string& value,
                              const char* expected) const;

  Map fields_;
  std::string line_;
};

// Parses a status line (a shorthand for StatusFields::parse).
inline StatusFields parse_status_line(std::string_view line) {
  return StatusFields::parse(line);
}

// Parses a whole string as a finite number ("1.234", "-90", "+5e-3"); nullopt otherwise.
std::optional<double> parse_number(std::string_view text);

}  // namespace tendril::link
