// Bus specs to buses (open_bus.hpp).
#include "tendril/can/open_bus.hpp"

#include <charconv>

#include "tendril/can/slcan_bus.hpp"
#include "tendril/can/socketcan_bus.hpp"

namespace tendril::can {
namespace {

struct Scheme {
  std::string_view prefix;
  Transport transport;
};

// Every transport a spec can name. The simulated bus adds its scheme ("sim:") here.
constexpr Scheme k_schemes[] = {
    {"slcan:", Transport::Slcan},
    {"socketcan:", Transport::SocketCan},
};

[[noreturn]] void bad(std::string_view spec, const std::string& why) {
  throw BusError("CAN bus \"" + std::string(spec) + "\": " + why + " (expected " +
                 bus_spec_forms() + ")");
}

// "1000000", "500k", "1M" in bit/s; 0 when not a positive number within 32 bits.
std::uint32_t parse_bitrate(std::string_view s) {
  std::uint64_t scale = 1;
  if (!s.empty() && (s.back() == 'k' || s.back() == 'K')) {
    scale = 1000;
    s.remove_suffix(1);
  } else if (!s.empty() && s.back() == 'M') {
    scale = 1000000;
    s.remove_suffix(1);
  }
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return 0;
  const std::uint64_t bits = v * scale;
  if (v > 0xFFFFFFFFull || bits == 0 || bits > 0xFFFFFFFFull) return 0;
  return static_cast<std::uint32_t>(bits);
}

}  // namespace

std::string bus_spec_forms() { return "slcan:PORT[@BITRATE] or socketcan:IFACE[@BITRATE]"; }

BusSpec parse_bus_spec(std::string_view spec) {
  for (const Scheme& s : k_schemes) {
    if (spec.substr(0, s.prefix.size()) != s.prefix) continue;
    std::string_view rest = spec.substr(s.prefix.size());
    BusSpec out{s.transport, "", k_default_bitrate, false};
    if (const std::size_t at = rest.rfind('@'); at != std::string_view::npos) {
      const std::string_view rate = rest.substr(at + 1);
      out.bitrate = parse_bitrate(rate);
      if (out.bitrate == 0)
        bad(spec, "bit rate \"" + std::string(rate) + "\" is not a number of bit/s");
      out.bitrate_given = true;
      rest = rest.substr(0, at);
    }
    if (rest.empty()) bad(spec, "no device after \"" + std::string(s.prefix) + "\"");
    out.device = std::string(rest);
    return out;
  }
  bad(spec, "unknown kind of bus");
}

std::unique_ptr<Bus> open_bus(std::string_view spec) {
  const BusSpec s = parse_bus_spec(spec);
  switch (s.transport) {
    case Transport::Slcan:
      return SlcanBus::open(s.device, s.bitrate);
    case Transport::SocketCan:
      return std::make_unique<SocketCanBus>(s.device, s.bitrate);
  }
  bad(spec, "unknown kind of bus");
}

}  // namespace tendril::can
