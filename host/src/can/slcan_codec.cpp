// SLCAN lines to and from frames (slcan_codec.hpp).
#include "tendril/can/slcan_codec.hpp"

#include <cstdio>

namespace tendril::can::slcan {
namespace {

constexpr char k_hex[] = "0123456789ABCDEF";

// The value of hex digit `c`, or -1.
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

Decoded malformed(Reason r, std::size_t column = 0) {
  Decoded d;
  d.kind = Kind::Malformed;
  d.reason = r;
  d.column = column;
  return d;
}

// Reads `n` hex digits of `line` from `at` into `v`; the index of the first bad one, or npos.
std::size_t read_hex(std::string_view line, std::size_t at, std::size_t n, std::uint32_t& v) {
  v = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    const int h = hex_value(line[i]);
    if (h < 0) return i;
    v = (v << 4) | static_cast<std::uint32_t>(h);
  }
  return std::string_view::npos;
}

// The first non-hex character of `line` from `at` on, or npos.
std::size_t first_non_hex(std::string_view line, std::size_t at) {
  for (std::size_t i = at; i < line.size(); ++i)
    if (hex_value(line[i]) < 0) return i;
  return std::string_view::npos;
}

Decoded decode_frame(std::string_view line) {
  const char type = line[0];
  const bool extended = type == 'T' || type == 'R';
  const bool remote = type == 'r' || type == 'R';
  const std::size_t id_digits = extended ? 8 : 3;
  // A bad character anywhere is the most precise report, wherever the length is wrong.
  if (const std::size_t bad = first_non_hex(line, 1); bad != std::string_view::npos)
    return malformed(Reason::BadHex, bad);
  if (line.size() < 1 + id_digits + 1) return malformed(Reason::LengthMismatch);
  std::uint32_t id = 0, dlc = 0;
  read_hex(line, 1, id_digits, id);
  read_hex(line, 1 + id_digits, 1, dlc);
  if (id > (extended ? k_max_ext_id : canopen::k_max_std_id)) return malformed(Reason::IdOutOfRange);
  if (dlc > canopen::k_max_dlc) return malformed(Reason::DlcTooLarge);
  const std::size_t want = 1 + id_digits + 1 + (remote ? 0 : 2 * dlc);
  if (line.size() != want) return malformed(Reason::LengthMismatch);
  Decoded d;
  d.kind = Kind::Frame;
  d.frame = Frame{};
  d.frame.id = id;
  d.frame.dlc = static_cast<std::uint8_t>(dlc);
  d.frame.extended = extended;
  d.frame.rtr = remote;
  if (!remote) {
    for (std::uint32_t i = 0; i < dlc; ++i) {
      std::uint32_t b = 0;
      read_hex(line, 1 + id_digits + 1 + 2 * i, 2, b);
      d.frame.data[i] = static_cast<std::uint8_t>(b);
    }
  }
  return d;
}

}  // namespace

std::optional<int> bitrate_code(std::uint32_t bitrate) {
  for (std::size_t i = 0; i < k_bitrates.size(); ++i)
    if (k_bitrates[i] == bitrate) return static_cast<int>(i);
  return std::nullopt;
}

std::string bitrate_command(std::uint32_t bitrate) {
  const std::optional<int> code = bitrate_code(bitrate);
  if (!code) return {};
  return std::string{'S', static_cast<char>('0' + *code), k_cr};
}

std::string bitrate_list() { return "10k, 20k, 50k, 100k, 125k, 250k, 500k, 800k, 1M"; }

std::string status_flags_text(std::uint8_t flags) {
  static constexpr const char* k_names[8] = {"rx FIFO full", "tx FIFO full", "error warning",
                                             "data overrun", "bit 4",        "error passive",
                                             "arbitration lost", "bus error"};
  std::string s;
  for (int i = 0; i < 8; ++i) {
    if ((flags >> i) & 1u) {
      if (!s.empty()) s += ", ";
      s += k_names[i];
    }
  }
  return s.empty() ? "none" : s;
}

bool encode(const Frame& f, Line& out) {
  out.size = 0;
  if (f.dlc > canopen::k_max_dlc) return false;
  if (f.id > (f.extended ? k_max_ext_id : canopen::k_max_std_id)) return false;
  char* p = out.text.data();
  *p++ = f.extended ? (f.rtr ? 'R' : 'T') : (f.rtr ? 'r' : 't');
  for (int shift = f.extended ? 28 : 8; shift >= 0; shift -= 4) *p++ = k_hex[(f.id >> shift) & 0xF];
  *p++ = k_hex[f.dlc];
  if (!f.rtr) {
    for (std::uint8_t i = 0; i < f.dlc; ++i) {
      *p++ = k_hex[f.data[i] >> 4];
      *p++ = k_hex[f.data[i] & 0xF];
    }
  }
  *p++ = k_cr;
  out.size = static_cast<std::size_t>(p - out.text.data());
  return true;
}

Decoded decode(std::string_view line) {
  if (line.empty()) {
    Decoded d;
    d.kind = Kind::Ok;
    return d;
  }
  switch (line[0]) {
    case 't':
    case 'T':
    case 'r':
    case 'R':
      return decode_frame(line);
    case '\a':
      if (line.size() != 1) return malformed(Reason::LengthMismatch);
      {
        Decoded d;
        d.kind = Kind::Error;
        return d;
      }
    case 'z':
    case 'Z':
      if (line.size() != 1) return malformed(Reason::LengthMismatch);
      {
        Decoded d;
        d.kind = Kind::TransmitAck;
        return d;
      }
    case 'V':
    case 'v': {
      Decoded d;
      d.kind = Kind::Version;
      d.text = line.substr(1);
      return d;
    }
    case 'F': {
      if (const std::size_t bad = first_non_hex(line, 1); bad != std::string_view::npos)
        return malformed(Reason::BadHex, bad);
      if (line.size() != 3) return malformed(Reason::LengthMismatch);
      std::uint32_t v = 0;
      read_hex(line, 1, 2, v);
      Decoded d;
      d.kind = Kind::StatusFlags;
      d.flags = static_cast<std::uint8_t>(v);
      return d;
    }
    default:
      return malformed(Reason::UnknownCommand);
  }
}

std::string reason_text(std::string_view line, const Decoded& d) {
  char buf[120];
  switch (d.reason) {
    case Reason::None:
      return "not malformed";
    case Reason::UnknownCommand:
      return "unknown command \"" + printable(line.substr(0, 1)) + "\"";
    case Reason::BadHex: {
      const std::string c = d.column < line.size() ? printable(line.substr(d.column, 1)) : "";
      std::snprintf(buf, sizeof buf, "bad hex digit \"%s\" at column %zu", c.c_str(), d.column);
      return buf;
    }
    case Reason::DlcTooLarge: {
      const std::size_t at = (line[0] == 'T' || line[0] == 'R') ? 9 : 4;
      std::snprintf(buf, sizeof buf, "length %d above 8", at < line.size() ? hex_value(line[at]) : -1);
      return buf;
    }
    case Reason::LengthMismatch: {
      const char t = line.empty() ? '?' : line[0];
      const bool frame = t == 't' || t == 'T' || t == 'r' || t == 'R';
      if (!frame) {
        std::snprintf(buf, sizeof buf, "%zu characters, a \"%s\" reply has %d", line.size(),
                      printable(line.substr(0, 1)).c_str(), t == 'F' ? 3 : 1);
        return buf;
      }
      const std::size_t id_digits = (t == 'T' || t == 'R') ? 8 : 3;
      if (line.size() < id_digits + 2) {
        std::snprintf(buf, sizeof buf, "%zu characters, too short for identifier and length",
                      line.size());
        return buf;
      }
      const int dlc = hex_value(line[1 + id_digits]);
      const bool remote = t == 'r' || t == 'R';
      std::snprintf(buf, sizeof buf, "%zu characters, a %d-byte %s frame needs %zu", line.size(),
                    dlc, remote ? "remote" : "data",
                    1 + id_digits + 1 + (remote ? 0 : 2 * static_cast<std::size_t>(dlc)));
      return buf;
    }
    case Reason::IdOutOfRange: {
      const bool ext = line[0] == 'T' || line[0] == 'R';
      std::snprintf(buf, sizeof buf, "identifier 0x%.*s above %s", ext ? 8 : 3, line.data() + 1,
                    ext ? "0x1FFFFFFF" : "0x7FF");
      return buf;
    }
    case Reason::TooLong:
      std::snprintf(buf, sizeof buf, "longer than %zu characters", k_max_line);
      return buf;
    case Reason::Truncated:
      return "cut short by BELL (the adapter reported an error)";
  }
  return "malformed";
}

std::string printable(std::string_view line) {
  std::string s;
  s.reserve(line.size());
  for (const char ch : line) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\r': s += "\\r"; break;
      case '\n': s += "\\n"; break;
      case '\a': s += "\\a"; break;
      case '\t': s += "\\t"; break;
      case '\\': s += "\\\\"; break;
      case '"': s += "\\\""; break;
      default:
        if (c >= 0x20 && c <= 0x7E) {
          s += static_cast<char>(c);
        } else {
          s += "\\x";
          s += k_hex[c >> 4];
          s += k_hex[c & 0xF];
        }
    }
  }
  return s;
}

LineSplitter::Event LineSplitter::push(char c) {
  const bool skip_lf = c == '\n' && after_cr_;
  after_cr_ = c == k_cr;
  if (skip_lf) return Event::None;
  if (c == k_cr || c == '\n' || c == k_bell) {
    const bool had_partial = size_ > 0;
    const bool overflowed = overflow_;
    ended_by_bell_ = c == k_bell;
    for (std::size_t i = 0; i < size_; ++i) out_[i] = buf_[i];
    out_size_ = size_;
    size_ = 0;
    overflow_ = false;
    if (overflowed) return Event::TooLong;
    if (c == k_bell) {
      if (had_partial) return Event::Truncated;
      out_[0] = k_bell;
      out_size_ = 1;
    }
    return Event::Line;
  }
  if (size_ < k_max_line) {
    buf_[size_++] = c;
  } else {
    overflow_ = true;
  }
  return Event::None;
}

void LineSplitter::clear() {
  size_ = 0;
  ended_by_bell_ = false;
  overflow_ = false;
  after_cr_ = false;
}

}  // namespace tendril::can::slcan
