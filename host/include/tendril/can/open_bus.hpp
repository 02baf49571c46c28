// One way to name a CAN bus on the command line and in configuration, and to open it.
//
//   slcan:/dev/ttyACM0            an SLCAN (Lawicel) CAN-USB adapter, 1 Mbit/s
//   slcan:/dev/ttyACM0@500000     ... at 500 kbit/s (one of the S0..S8 rates)
//   socketcan:can0                a Linux SocketCAN interface; its bit rate is the kernel's
//   socketcan:can0@1000000        ... taken as 1 Mbit/s when the kernel does not say (vcan)
//
// The bit rate is in bit/s; "k" and "M" suffixes are accepted (500k, 1M). Every error names the
// spec as given and what was expected.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "tendril/can/bus.hpp"

namespace tendril::can {

// The LingXtend bus rate, and the default of every spec without "@".
inline constexpr std::uint32_t k_default_bitrate = 1000000;

enum class Transport : std::uint8_t {
  Slcan,
  SocketCan,
  // The simulated LingXtend bus (sim/lingxtend) joins here, with its scheme in parse_bus_spec().
};

// A parsed bus spec.
struct BusSpec {
  Transport transport;
  std::string device;     // the serial port or the interface name
  std::uint32_t bitrate;  // bit/s
  bool bitrate_given;     // "@..." was in the spec
};

// Parses `spec`. BusError naming the spec for an unknown scheme, an empty device, or a bit rate
// that is not a positive number of bit/s.
BusSpec parse_bus_spec(std::string_view spec);

// The schemes for messages and help: "slcan:PORT[@BITRATE], socketcan:IFACE[@BITRATE]".
std::string bus_spec_forms();

// Opens the bus `spec` names. BusError from parsing or from the transport (which names the
// device and the cause).
std::unique_ptr<Bus> open_bus(std::string_view spec);

}  // namespace tendril::can
