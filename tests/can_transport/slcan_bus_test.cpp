// SlcanBus over a real pseudo-terminal, a scripted adapter on the other side: the opening
// handshake and each way it fails, frames both ways, lines in pieces, garbage, the adapter's
// error replies, and the adapter going away.
#include "tendril/can/slcan_bus.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "scripted_adapter.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::can {
namespace {

using namespace std::chrono_literals;
using test::ScriptedAdapter;

SlcanOptions quick() {
  SlcanOptions o;
  o.reply_timeout = std::chrono::milliseconds(150);
  return o;
}

// Receives for up to a generous time until something other than Empty comes.
RxStatus receive_something(Bus& bus, Frame& f) {
  for (int i = 0; i < 100; ++i) {
    const RxStatus s = bus.receive(f, 50ms);
    if (s != RxStatus::Empty) return s;
  }
  return RxStatus::Empty;
}

// What a BusError thrown by `open` says ("" when none is thrown).
template <typename F>
std::string error_of(F&& open) {
  try {
    open();
  } catch (const BusError& e) {
    return e.what();
  }
  return "";
}

TEST(SlcanBus, OpeningSendsCloseBitRateTimestampsOffAndOpen) {
  ScriptedAdapter adapter;
  {
    const auto bus = SlcanBus::open(adapter.path(), 1000000, quick());
    EXPECT_EQ(bus->name(), "slcan " + adapter.path());
    EXPECT_EQ(bus->bitrate(), 1000000u);
    EXPECT_EQ(adapter.lines(), (std::vector<std::string>{"C", "S8", "Z0", "O"}));
  }
  // Closing the bus closes the channel.
  EXPECT_EQ(adapter.wait_for_lines(5).back(), "C");
}

TEST(SlcanBus, OtherBitRatesUseTheirCodes) {
  ScriptedAdapter adapter;
  const auto bus = SlcanBus::open(adapter.path(), 125000, quick());
  EXPECT_EQ(adapter.lines().at(1), "S4");
  EXPECT_EQ(bus->bitrate(), 125000u);
}

TEST(SlcanBus, ABitRateWithoutCodeIsRefusedBeforeAnythingIsSent) {
  ScriptedAdapter adapter;
  const std::string what = error_of([&] { SlcanBus::open(adapter.path(), 300000, quick()); });
  EXPECT_NE(what.find("slcan " + adapter.path()), std::string::npos) << what;
  EXPECT_NE(what.find("300000 bit/s is not an SLCAN bit rate"), std::string::npos) << what;
  EXPECT_NE(what.find("1M"), std::string::npos) << what;
  EXPECT_TRUE(adapter.lines().empty());
}

TEST(SlcanBus, AnAlreadyClosedChannelRefusingCloseIsFine) {
  ScriptedAdapter adapter([](const std::string& line) -> std::optional<std::string> {
    if (line == "C") return std::string("\a");
    return ScriptedAdapter::lawicel(line);
  });
  EXPECT_NO_THROW(SlcanBus::open(adapter.path(), 1000000, quick()));
}

TEST(SlcanBus, ARefusedBitRateNamesPortAndCommand) {
  ScriptedAdapter adapter([](const std::string& line) -> std::optional<std::string> {
    if (line[0] == 'S') return std::string("\a");
    return ScriptedAdapter::lawicel(line);
  });
  const std::string what = error_of([&] { SlcanBus::open(adapter.path(), 500000, quick()); });
  EXPECT_EQ(what, "slcan " + adapter.path() +
                      ": the adapter refused \"S6\" (set the bit rate to 500000 bit/s) with BELL");
}

TEST(SlcanBus, ARefusedOpenNamesPortAndCommand) {
  ScriptedAdapter adapter([](const std::string& line) -> std::optional<std::string> {
    if (line == "O") return std::string("\a");
    return ScriptedAdapter::lawicel(line);
  });
  const std::string what = error_of([&] { SlcanBus::open(adapter.path(), 1000000, quick()); });
  EXPECT_EQ(what, "slcan " + adapter.path() + ": the adapter refused \"O\" (open the channel) with BELL");
}

TEST(SlcanBus, SilenceIsNoAdapter) {
  ScriptedAdapter adapter([](const std::string&) -> std::optional<std::string> {
    return std::nullopt;
  });
  const std::string what = error_of([&] { SlcanBus::open(adapter.path(), 1000000, quick()); });
  EXPECT_EQ(what, "slcan " + adapter.path() +
                      ": no answer to \"C\" (close the channel) within 150 ms (is an SLCAN "
                      "adapter on this port?)");
}

TEST(SlcanBus, SomethingElseOnThePortIsNamed) {
  // A device that echoes: not an SLCAN adapter.
  ScriptedAdapter adapter([](const std::string& line) -> std::optional<std::string> {
    if (line == "C") return std::string("\r");
    return "ERROR " + line + "\n";
  });
  const std::string what = error_of([&] { SlcanBus::open(adapter.path(), 1000000, quick()); });
  EXPECT_EQ(what, "slcan " + adapter.path() +
                      ": no answer to \"S8\" (set the bit rate) within 150 ms, only \"ERROR S8\"");
}

TEST(SlcanBus, AMissingPortIsNamed) {
  const std::string what =
      error_of([&] { SlcanBus::open("/dev/tendril-no-such-adapter", 1000000, quick()); });
  EXPECT_NE(what.find("slcan /dev/tendril-no-such-adapter: cannot open serial port"),
            std::string::npos)
      << what;
}

TEST(SlcanBus, SentFramesArriveAsTheirLines) {
  ScriptedAdapter adapter;
  const auto bus = SlcanBus::open(adapter.path(), 1000000, quick());
  ASSERT_TRUE(bus->send(canopen::sdo::download_request(3, 0x6060, 0, 8, 1)));
  Frame sync{};
  sync.id = 0x080;
  ASSERT_TRUE(bus->send(sync));
  const std::vector<std::string> lines = adapter.wait_for_lines(6);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[4], "t60382F60600008000000");
  EXPECT_EQ(lines[5], "t0800");
  // A frame that cannot be encoded is refused, nothing written.
  Frame bad{};
  bad.id = 0x800;
  EXPECT_FALSE(bus->send(bad));
  // The adapter's "z" acknowledgements are consumed by receive(), not returned.
  Frame f{};
  EXPECT_EQ(bus->receive(f, 100ms), RxStatus::Empty);
  EXPECT_EQ(bus->acks(), 2u);
  EXPECT_EQ(bus->refused_after_send(), 0u);
  EXPECT_EQ(adapter.lines().size(), 6u);
}

TEST(SlcanBus, ReceivedLinesBecomeFramesEvenInPieces) {
  ScriptedAdapter adapter;
  const auto bus = SlcanBus::open(adapter.path(), 1000000, quick());
  Frame f{};
  EXPECT_EQ(bus->receive(f, 0us), RxStatus::Empty);
  adapter.inject("t1837370608C01DFEFF\rt7031");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Frame);
  EXPECT_EQ(f.id, 0x183u);
  EXPECT_EQ(f.dlc, 7);
  EXPECT_EQ(f.data[0], 0x37);
  EXPECT_EQ(f.data[6], 0xFF);
  EXPECT_FALSE(f.extended || f.rtr);
  EXPECT_EQ(bus->receive(f, 20ms), RxStatus::Empty);  // half a line is not a frame
  adapter.inject("05\r");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Frame);
  EXPECT_EQ(f.id, 0x703u);
  EXPECT_EQ(f.dlc, 1);
  EXPECT_EQ(f.data[0], 0x05);
  // Several lines in one read come out one by one.
  adapter.inject("t0800\rt0800\rT1ABCDEF020102\r");
  int frames = 0;
  while (receive_something(*bus, f) == RxStatus::Frame && ++frames < 3) {
  }
  EXPECT_EQ(frames, 3);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x1ABCDEF0u);
}

TEST(SlcanBus, GarbageIsMalformedWithTheLineAndWhyThenTheBusGoesOn) {
  ScriptedAdapter adapter;
  const auto bus = SlcanBus::open(adapter.path(), 1000000, quick());
  Frame f{};
  adapter.inject("t12G1AA\r");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Malformed);
  EXPECT_EQ(bus->malformed_text(), "\"t12G1AA\": bad hex digit \"G\" at column 3");
  adapter.inject(std::string("\x01\x02t\xFF", 4) + "\r");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Malformed);
  EXPECT_EQ(bus->malformed_text(), "\"\\x01\\x02t\\xFF\": unknown command \"\\x01\"");
  adapter.inject("t1239AABBCCDDEEFF0011\r");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Malformed);
  EXPECT_EQ(bus->malformed_text(), "\"t1239AABBCCDDEEFF0011\": length 9 above 8");
  adapter.inject(std::string(100, '7') + "\r");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Malformed);
  EXPECT_EQ(bus->malformed_text(),
            "\"" + std::string(slcan::k_max_line, '7') + "...\": longer than 64 characters");
  // The next good line is a frame again.
  adapter.inject("t0800\r");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Frame);
  EXPECT_EQ(f.id, 0x080u);
}

TEST(SlcanBus, BellsAfterSendingAreCountedAsRefusedFrames) {
  // An adapter whose transmit queue is full: every frame refused.
  ScriptedAdapter adapter([](const std::string& line) -> std::optional<std::string> {
    if (line[0] == 't') return std::string("\a");
    return ScriptedAdapter::lawicel(line);
  });
  const auto bus = SlcanBus::open(adapter.path(), 1000000, quick());
  Frame sync{};
  sync.id = 0x080;
  ASSERT_TRUE(bus->send(sync));
  ASSERT_TRUE(bus->send(sync));
  adapter.wait_for_lines(6);
  Frame f{};
  EXPECT_EQ(bus->receive(f, 100ms), RxStatus::Empty);
  EXPECT_EQ(bus->refused_after_send(), 2u);
  // A BELL in the middle of a line: the partial line is malformed, the BELL counted too.
  adapter.inject("t12\a");
  ASSERT_EQ(receive_something(*bus, f), RxStatus::Malformed);
  EXPECT_EQ(bus->malformed_text(), "\"t12\": cut short by BELL (the adapter reported an error)");
  EXPECT_EQ(bus->refused_after_send(), 3u);
}

TEST(SlcanBus, VolunteeredVersionAndStatusAreKept) {
  ScriptedAdapter adapter;
  const auto bus = SlcanBus::open(adapter.path(), 1000000, quick());
  adapter.inject("V1013\rFA0\r");
  Frame f{};
  EXPECT_EQ(bus->receive(f, 100ms), RxStatus::Empty);
  EXPECT_EQ(bus->version(), "1013");
  EXPECT_EQ(bus->last_status_flags(), 0xA0);
}

TEST(SlcanBus, TheAdapterGoingAwayIsABusErrorNamingThePort) {
  auto adapter = std::make_unique<ScriptedAdapter>();
  const std::string path = adapter->path();
  const auto bus = SlcanBus::open(path, 1000000, quick());
  adapter.reset();  // the pty master closes: the stick was unplugged
  Frame f{};
  const std::string what = error_of([&] {
    for (int i = 0; i < 100; ++i) bus->receive(f, 10ms);
  });
  EXPECT_NE(what.find("slcan " + path + ": the adapter's stream failed while reading"),
            std::string::npos)
      << what;
}

}  // namespace
}  // namespace tendril::can
