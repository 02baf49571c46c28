#include "output.hpp"

#include "units.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace tendril::cli {

namespace {

// "-0.000" and "-0" are zero; so is "-0.0e+00" (never produced here).
std::string drop_negative_zero(std::string s) {
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("0.", 1) == std::string::npos)
    s.erase(s.begin());
  return s;
}

std::string pad_right(std::string_view s, std::size_t width) {
  std::string out(s);
  if (out.size() < width) out.append(width - out.size(), ' ');
  return out;
}

std::string pad_left(std::string_view s, std::size_t width) {
  std::string out;
  if (s.size() < width) out.append(width - s.size(), ' ');
  out.append(s);
  return out;
}

}  // namespace

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return drop_negative_zero(buf);
}

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return drop_negative_zero(buf);
}

double json_number(double v) {
  if (!std::isfinite(v)) return v;
  // 12 significant digits: the unit conversions' last-bit noise (175.00000000000003 mm)
  // goes, every digit a measurement or a tolerance can mean stays.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;
}

void Text::heading(std::string_view title) {
  out_.append(title);
  out_.push_back('\n');
}

void Text::field(std::string_view label, std::string_view value) {
  std::string line = pad_right(label, k_label_width - 1) + " " + std::string(value);
  out_.append(line);
  out_.push_back('\n');
}

void Text::cells(std::string_view label, const std::vector<std::string>& cells,
                 std::string_view unit) {
  std::string line = pad_right(label, k_label_width - 1) + " ";
  for (std::size_t i = 0; i < cells.size(); ++i) line += pad_left(cells[i], k_cell_width);
  if (!unit.empty()) line += "  " + std::string(unit);
  while (!line.empty() && line.back() == ' ') line.pop_back();
  out_.append(line);
  out_.push_back('\n');
}

void Text::numbers(std::string_view label, const std::vector<double>& v, int decimals,
                   std::string_view unit) {
  std::vector<std::string> c;
  c.reserve(v.size());
  for (double x : v) c.push_back(fixed(x, decimals));
  cells(label, c, unit);
}

void Text::blank() {
  out_.push_back('\n');
}

namespace {

std::string scalar(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool all_scalars(const Json& a) {
  for (const Json& e : a)
    if (e.is_structured()) return false;
  return true;
}

// Objects one key per line; arrays of numbers on one line, so that a vector reads as one and a
// matrix as one row per line.
void write(std::string& out, const Json& j, std::size_t indent) {
  const std::string pad(indent + 2, ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    std::size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
      out += pad + scalar(Json(it.key())) + ": ";
      write(out, it.value(), indent + 2);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + "}";
  } else if (j.is_array() && !j.empty() && !all_scalars(j)) {
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad;
      write(out, j[i], indent + 2);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(indent, ' ') + "]";
  } else if (j.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + scalar(j[i]);
    out += "]";
  } else {
    out += scalar(j);
  }
}

}  // namespace

std::string dump(const Json& j) {
  std::string out;
  write(out, j, 0);
  return out;
}

std::string error_line(const CliError& e) {
  return "tendril: error " + std::to_string(e.code()) + " " + e.name() + ": " + e.message();
}

Json error_json(const CliError& e) {
  Json err = Json::object();
  err["code"] = e.code();
  err["name"] = e.name();
  err["message"] = e.message();
  if (!e.details().is_null()) err["details"] = e.details();
  Json j = Json::object();
  j["schema"] = "tendril.error/1";
  j["error"] = err;
  return j;
}

void report_error(const CliError& e, bool json) {
  if (json) std::cout << dump(error_json(e)) << '\n' << std::flush;
  std::cerr << error_line(e) << '\n' << std::flush;
}

void report_warning(std::string_view message) {
  std::cerr << "tendril: warning: " << message << '\n' << std::flush;
}

Json pose_json(const Mat4<double>& h) {
  Json rows = Json::array();
  for (usize r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (usize c = 0; c < 4; ++c)
      row.push_back(json_number(c == 3 && r < 3 ? h.m[r][c] * k_mm_per_m : h.m[r][c]));
    rows.push_back(row);
  }
  return rows;
}

void pose_text(Text& t, const Mat4<double>& h) {
  for (usize r = 0; r < 4; ++r) {
    std::vector<std::string> cells;
    for (usize c = 0; c < 3; ++c) cells.push_back(fixed(h.m[r][c], 6));
    cells.push_back(fixed(r < 3 ? h.m[r][3] * k_mm_per_m : h.m[r][3], 3));
    t.cells("", cells);
  }
}

}  // namespace tendril::cli
