// The bus factory: specs parsed (schemes, bit rates with k / M, defaults), every bad spec named
// in the error, and each transport opened through it.
#include "tendril/can/open_bus.hpp"

#include <gtest/gtest.h>

#include <string>

#include "scripted_adapter.hpp"

namespace tendril::can {
namespace {

std::string error_of(const std::string& spec) {
  try {
    open_bus(spec);
  } catch (const BusError& e) {
    return e.what();
  }
  return "";
}

TEST(BusSpec, SchemesDevicesAndBitRates) {
  BusSpec s = parse_bus_spec("slcan:/dev/ttyACM0@1000000");
  EXPECT_EQ(s.transport, Transport::Slcan);
  EXPECT_EQ(s.device, "/dev/ttyACM0");
  EXPECT_EQ(s.bitrate, 1000000u);
  EXPECT_TRUE(s.bitrate_given);
  // The last '@' starts the bit rate.
  s = parse_bus_spec("slcan:/dev/serial/by-id/usb-a@b-if00@250k");
  EXPECT_EQ(s.device, "/dev/serial/by-id/usb-a@b-if00");
  EXPECT_EQ(s.bitrate, 250000u);
  s = parse_bus_spec("slcan:/dev/ttyUSB1");
  EXPECT_EQ(s.bitrate, k_default_bitrate);
  EXPECT_FALSE(s.bitrate_given);
  s = parse_bus_spec("socketcan:can0");
  EXPECT_EQ(s.transport, Transport::SocketCan);
  EXPECT_EQ(s.device, "can0");
  EXPECT_EQ(s.bitrate, 1000000u);
  EXPECT_EQ(parse_bus_spec("socketcan:can1@500k").bitrate, 500000u);
  EXPECT_EQ(parse_bus_spec("socketcan:can1@1M").bitrate, 1000000u);
  EXPECT_EQ(parse_bus_spec("slcan:COM3@125K").bitrate, 125000u);
}

TEST(BusSpec, BadSpecsAreNamed) {
  const std::string forms = "(expected slcan:PORT[@BITRATE] or socketcan:IFACE[@BITRATE])";
  EXPECT_EQ(error_of("usb:/dev/ttyACM0"),
            "CAN bus \"usb:/dev/ttyACM0\": unknown kind of bus " + forms);
  EXPECT_EQ(error_of("/dev/ttyACM0"), "CAN bus \"/dev/ttyACM0\": unknown kind of bus " + forms);
  EXPECT_EQ(error_of(""), "CAN bus \"\": unknown kind of bus " + forms);
  EXPECT_EQ(error_of("slcan:"), "CAN bus \"slcan:\": no device after \"slcan:\" " + forms);
  EXPECT_EQ(error_of("socketcan:@500k"),
            "CAN bus \"socketcan:@500k\": no device after \"socketcan:\" " + forms);
  EXPECT_EQ(error_of("slcan:/dev/ttyACM0@fast"),
            "CAN bus \"slcan:/dev/ttyACM0@fast\": bit rate \"fast\" is not a number of bit/s " +
                forms);
  EXPECT_EQ(error_of("socketcan:can0@0"),
            "CAN bus \"socketcan:can0@0\": bit rate \"0\" is not a number of bit/s " + forms);
  EXPECT_EQ(error_of("socketcan:can0@"),
            "CAN bus \"socketcan:can0@\": bit rate \"\" is not a number of bit/s " + forms);
  EXPECT_EQ(error_of("socketcan:can0@5000M"),
            "CAN bus \"socketcan:can0@5000M\": bit rate \"5000M\" is not a number of bit/s " +
                forms);
  EXPECT_EQ(error_of("socketcan:can0@-1"),
            "CAN bus \"socketcan:can0@-1\": bit rate \"-1\" is not a number of bit/s " + forms);
}

TEST(OpenBus, OpensEachTransport) {
  // SocketCAN: this machine has none, so the transport's own refusal comes through.
  EXPECT_EQ(error_of("socketcan:can0"),
            "socketcan can0: no such CAN interface (is the can module loaded and the link up? "
            "`ip link set can0 up type can bitrate 1000000`)");
  // SLCAN: a rate SLCAN lacks is refused before the port is opened.
  EXPECT_EQ(error_of("slcan:/dev/ttyACM9@300k"),
            "slcan /dev/ttyACM9: 300000 bit/s is not an SLCAN bit rate (S0..S8: 10k, 20k, 50k, "
            "100k, 125k, 250k, 500k, 800k, 1M)");
  test::ScriptedAdapter adapter;
  const std::unique_ptr<Bus> bus = open_bus("slcan:" + adapter.path() + "@500k");
  EXPECT_EQ(bus->name(), "slcan " + adapter.path());
  EXPECT_EQ(bus->bitrate(), 500000u);
  EXPECT_EQ(adapter.lines().at(1), "S6");
}

}  // namespace
}  // namespace tendril::can
