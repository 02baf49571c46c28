// What `tendril` prints: aligned text for people, one JSON object for programs, and the
// one-line error and warning reporters (formats in docs/cli.md).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "error.hpp"
#include "tendril/math/vec.hpp"

namespace tendril::cli {

// Key order is kept as written, so that the output is stable and reads top to bottom.
using Json = nlohmann::ordered_json;

// Fixed-point text of v with `decimals` digits; never "-0.000".
std::string fixed(double v, int decimals);

// Compact text of v for sentences ("145", "-0.5", "1.5e-07"); never "-0".
std::string num(double v);

// v for JSON, rounded to 12 significant digits; -0 becomes 0 (a non-finite value is written as
// null by the library).
double json_number(double v);

// The elements of v, each times `scale`, as a JSON array.
template <usize N>
Json json_array(const Vec<double, N>& v, double scale = 1.0) {
  Json a = Json::array();
  for (usize i = 0; i < N; ++i) a.push_back(json_number(v[i] * scale));
  return a;
}

// The elements of v, each times `scale`.
template <usize N>
std::vector<double> values(const Vec<double, N>& v, double scale = 1.0) {
  std::vector<double> out;
  for (usize i = 0; i < N; ++i) out.push_back(v[i] * scale);
  return out;
}

// Text output: a label column, then right-aligned cells, then the unit.
class Text {
 public:
  static constexpr std::size_t k_label_width = 28;
  static constexpr std::size_t k_cell_width = 11;

  // A line of its own, e.g. a section title.
  void heading(std::string_view title);
  // A label followed by free text.
  void field(std::string_view label, std::string_view value);
  // A label, cells right-aligned in columns, and a unit.
  void cells(std::string_view label, const std::vector<std::string>& cells,
             std::string_view unit = {});
  // A label, numbers with `decimals` digits, and a unit.
  void numbers(std::string_view label, const std::vector<double>& v, int decimals,
               std::string_view unit);
  void blank();

  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

// A homogeneous transform as four JSON rows, the translation in mm.
Json pose_json(const Mat4<double>& h);

// The same as four aligned text rows (rotation to 6 decimals, translation in mm to 3).
void pose_text(Text& t, const Mat4<double>& h);

// The JSON text printed on stdout: objects indented by 2 with keys in insertion order, arrays
// of numbers on one line; bytes that are not UTF-8 (a file name, say) are replaced rather than
// failing.
std::string dump(const Json& j);

// "tendril: error <code> <name>: <message>", without the newline.
std::string error_line(const CliError& e);

// {"schema": "tendril.error/1", "error": {"code", "name", "message"[, "details"]}}.
Json error_json(const CliError& e);

// Prints the error line on stderr and, when `json`, the error object on stdout.
void report_error(const CliError& e, bool json);

// Prints "tendril: warning: <message>" on stderr.
void report_warning(std::string_view message);

}  // namespace tendril::cli
