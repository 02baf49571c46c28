// Line kinds, checksums and error replies of the line protocol.
#include "tendril/link/line_format.hpp"

#include <charconv>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view first_word(std::string_view line) {
  std::size_t n = 0;
  while (n < line.size() && !is_blank(line[n])) ++n;
  return line.substr(0, n);
}

std::string_view after_first_word(std::string_view line) {
  std::string_view rest = line.substr(first_word(line).size());
  while (!rest.empty() && is_blank(rest.front())) rest.remove_prefix(1);
  return rest;
}

bool is_problem_event(std::string_view line) {
  if (first_word(line) != "event") return false;
  std::string_view rest = after_first_word(trim(line));
  const std::string_view kind = first_word(rest);
  if (kind == "alarm") return true;
  if (kind != "boot") return false;
  for (int words = 0; words < 3; ++words) rest = after_first_word(rest);  // boot ARM VERSION
  return !rest.empty();
}

LineKind classify_line(std::string_view line) {
  const std::string_view w = first_word(line);
  if (w == "ok") return LineKind::Ok;
  if (w == "error") return LineKind::Error;
  if (w == "param" || w == "help" || w == "info") return LineKind::Data;
  if (w == "status") return LineKind::Status;
  if (w == "event") return LineKind::Event;
  return LineKind::Unknown;
}

u8 line_checksum(std::string_view text) {
  u8 sum = 0;
  for (char c : text) sum = static_cast<u8>(sum ^ static_cast<u8>(c));
  return sum;
}

std::string with_checksum(std::string_view text) {
  static constexpr char k_hex[] = "0123456789ABCDEF";
  const u8 sum = line_checksum(text);
  std::string out(text);
  out += '*';
  out += k_hex[sum >> 4];
  out += k_hex[sum & 0x0F];
  return out;
}

ChecksumState split_checksum(std::string_view line, std::string_view& text) {
  text = line;
  const auto hex = [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
  };
  const std::size_t n = line.size();
  if (n < 3 || line[n - 3] != '*' || !hex(line[n - 2]) || !hex(line[n - 1])) {
    return ChecksumState::None;
  }
  text = line.substr(0, n - 3);
  unsigned given = 0;
  std::from_chars(line.data() + n - 2, line.data() + n, given, 16);
  return given == line_checksum(text) ? ChecksumState::Valid : ChecksumState::Wrong;
}

ErrorReply parse_coded_message(std::string_view text) {
  ErrorReply r;
  r.status = k_link_error;
  r.code = status_code(k_link_error);
  r.name = "malformed_error";
  r.message = std::string(trim(text));
  std::string_view rest = trim(text);
  const std::string_view code_text = first_word(rest);
  unsigned code = 0;
  const char* const last = code_text.data() + code_text.size();
  const auto [end, ec] = std::from_chars(code_text.data(), last, code);
  if (ec != std::errc() || end != last || code == 0 || code > 65535) return r;
  // The code is the part that matters most: keep it even if the rest is not as expected.
  r.code = static_cast<u16>(code);
  r.status = static_cast<Status>(r.code);
  r.name = link_status_name(r.status);
  rest = after_first_word(rest);
  r.message = std::string(rest);
  // NAME ends at the colon; the colon and the message are optional ("error 400 unknown_command").
  const std::size_t colon = rest.find(':');
  const std::string_view name = trim(rest.substr(0, colon));
  if (name.empty() || name.find_first_of(" \t") != std::string_view::npos) return r;
  r.name = std::string(name);
  r.message = colon == std::string_view::npos ? "" : std::string(trim(rest.substr(colon + 1)));
  r.well_formed = true;
  return r;
}

ErrorReply parse_error_line(std::string_view line) {
  ErrorReply r = parse_coded_message(first_word(line) == "error" ? after_first_word(line) : "");
  if (r.status == k_link_error && !r.well_formed) r.message = std::string(trim(line));
  return r;
}

}  // namespace tendril::link
