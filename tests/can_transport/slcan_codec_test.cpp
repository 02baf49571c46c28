// The SLCAN codec (host/include/tendril/can/slcan_codec.hpp): lines of hand-written frames,
// every malformed reason with its sentence, the adapter commands and replies, the line splitter,
// and random lines (garbage and near-misses of real lines) that must never decode to a frame
// unless they are exactly a frame's line.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cctype>
#include <string>

#include "tendril/can/slcan_codec.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::can::slcan {
namespace {

std::string encoded(const Frame& f) {
  Line l;
  if (!encode(f, l)) return "<not encodable>";
  return std::string(l.view());
}

Frame data_frame(std::uint32_t id, std::initializer_list<int> bytes, bool ext = false) {
  Frame f{};
  f.id = id;
  f.extended = ext;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (int b : bytes) f.data[i++] = static_cast<std::uint8_t>(b);
  return f;
}

bool same(const Frame& a, const Frame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.rtr != b.rtr || a.extended != b.extended) return false;
  if (a.rtr) return true;
  for (int i = 0; i < a.dlc; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

TEST(SlcanEncode, HandWrittenLines) {
  // The SDO download 0x6060 = 8 to node 3.
  EXPECT_EQ(encoded(canopen::sdo::download_request(3, 0x6060, 0, 8, 1)),
            "t60382F60600008000000\r");
  EXPECT_EQ(encoded(data_frame(0x080, {})), "t0800\r");  // SYNC
  EXPECT_EQ(encoded(data_frame(0x7FF, {0xAB})), "t7FF1AB\r");
  EXPECT_EQ(encoded(data_frame(0x1ABCDEF0, {0x01, 0x02}, true)), "T1ABCDEF020102\r");
  EXPECT_EQ(encoded(data_frame(0x1FFFFFFF, {}, true)), "T1FFFFFFF0\r");
  Frame rtr = data_frame(0x701, {});
  rtr.rtr = true;
  rtr.dlc = 1;
  EXPECT_EQ(encoded(rtr), "r7011\r");
  rtr.extended = true;
  rtr.id = 0x12345;
  rtr.dlc = 8;
  EXPECT_EQ(encoded(rtr), "R000123458\r");
  // The longest line fits the buffer exactly.
  EXPECT_EQ(encoded(data_frame(0x1FFFFFFF, {1, 2, 3, 4, 5, 6, 7, 8}, true)).size(),
            k_max_frame_line);
}

TEST(SlcanEncode, FramesThatCannotBeSentAreRefused) {
  Line l;
  Frame f = data_frame(0x800, {});
  EXPECT_FALSE(encode(f, l));
  EXPECT_EQ(l.size, 0u);
  f = data_frame(0x20000000, {}, true);
  EXPECT_FALSE(encode(f, l));
  f = data_frame(0x123, {});
  f.dlc = 9;
  EXPECT_FALSE(encode(f, l));
  f.extended = true;
  f.dlc = 15;
  EXPECT_FALSE(encode(f, l));
}

TEST(SlcanDecode, FramesInEitherCase) {
  Decoded d = decode("t1837370608C01DFEFF");
  ASSERT_EQ(d.kind, Kind::Frame);
  EXPECT_TRUE(same(d.frame, data_frame(0x183, {0x37, 0x06, 0x08, 0xC0, 0x1D, 0xFE, 0xFF})));
  d = decode("t1837370608c01dfeff");
  ASSERT_EQ(d.kind, Kind::Frame);
  EXPECT_EQ(d.frame.data[3], 0xC0);
  d = decode("T1ABCDEF020102");
  ASSERT_EQ(d.kind, Kind::Frame);
  EXPECT_TRUE(same(d.frame, data_frame(0x1ABCDEF0, {1, 2}, true)));
  d = decode("r7011");
  ASSERT_EQ(d.kind, Kind::Frame);
  EXPECT_TRUE(d.frame.rtr);
  EXPECT_FALSE(d.frame.extended);
  EXPECT_EQ(d.frame.id, 0x701u);
  EXPECT_EQ(d.frame.dlc, 1);
  d = decode("R000123458");
  ASSERT_EQ(d.kind, Kind::Frame);
  EXPECT_TRUE(d.frame.rtr && d.frame.extended);
  EXPECT_EQ(d.frame.id, 0x12345u);
  EXPECT_EQ(d.frame.dlc, 8);
  d = decode("t0800");
  ASSERT_EQ(d.kind, Kind::Frame);
  EXPECT_EQ(d.frame.dlc, 0);
}

TEST(SlcanDecode, RepliesOfTheAdapter) {
  EXPECT_EQ(decode("").kind, Kind::Ok);
  EXPECT_EQ(decode("\a").kind, Kind::Error);
  EXPECT_EQ(decode("z").kind, Kind::TransmitAck);
  EXPECT_EQ(decode("Z").kind, Kind::TransmitAck);
  Decoded d = decode("V1013");
  ASSERT_EQ(d.kind, Kind::Version);
  EXPECT_EQ(d.text, "1013");
  d = decode("vCANable 2.0");
  ASSERT_EQ(d.kind, Kind::Version);
  EXPECT_EQ(d.text, "CANable 2.0");
  d = decode("FA2");
  ASSERT_EQ(d.kind, Kind::StatusFlags);
  EXPECT_EQ(d.flags, 0xA2);
  EXPECT_EQ(status_flags_text(d.flags), "tx FIFO full, error passive, bus error");
  EXPECT_EQ(status_flags_text(0), "none");
}

struct BadLine {
  const char* line;
  Reason reason;
  const char* text;
};

TEST(SlcanDecode, EveryMalformedLineSaysPreciselyWhy) {
  const BadLine cases[] = {
      {"x123", Reason::UnknownCommand, "unknown command \"x\""},
      {"\x01t123", Reason::UnknownCommand, "unknown command \"\\x01\""},
      {"t12G1AA", Reason::BadHex, "bad hex digit \"G\" at column 3"},
      {"t1231A ", Reason::BadHex, "bad hex digit \" \" at column 6"},
      {"t123 1AA", Reason::BadHex, "bad hex digit \" \" at column 4"},
      {"t1239AABBCCDDEEFF0011", Reason::DlcTooLarge, "length 9 above 8"},
      {"t123F", Reason::DlcTooLarge, "length 15 above 8"},
      {"T0000000090", Reason::DlcTooLarge, "length 9 above 8"},
      {"t1232AA", Reason::LengthMismatch, "7 characters, a 2-byte data frame needs 9"},
      {"t1232AABBCC", Reason::LengthMismatch, "11 characters, a 2-byte data frame needs 9"},
      {"t12", Reason::LengthMismatch, "3 characters, too short for identifier and length"},
      {"t", Reason::LengthMismatch, "1 characters, too short for identifier and length"},
      {"T1234567", Reason::LengthMismatch, "8 characters, too short for identifier and length"},
      {"r1232AABB", Reason::LengthMismatch, "9 characters, a 2-byte remote frame needs 5"},
      {"t8000", Reason::IdOutOfRange, "identifier 0x800 above 0x7FF"},
      {"tFFF0", Reason::IdOutOfRange, "identifier 0xFFF above 0x7FF"},
      {"T200000000", Reason::IdOutOfRange, "identifier 0x20000000 above 0x1FFFFFFF"},
      {"zz", Reason::LengthMismatch, "2 characters, a \"z\" reply has 1"},
      {"F1", Reason::LengthMismatch, "2 characters, a \"F\" reply has 3"},
      {"F1X", Reason::BadHex, "bad hex digit \"X\" at column 2"},
  };
  for (const BadLine& c : cases) {
    const Decoded d = decode(c.line);
    EXPECT_EQ(d.kind, Kind::Malformed) << printable(c.line);
    EXPECT_EQ(d.reason, c.reason) << printable(c.line);
    EXPECT_EQ(reason_text(c.line, d), c.text) << printable(c.line);
  }
}

TEST(SlcanCommands, BitRatesAndTheirCodes) {
  EXPECT_EQ(bitrate_command(1000000), "S8\r");
  EXPECT_EQ(bitrate_command(500000), "S6\r");
  EXPECT_EQ(bitrate_command(125000), "S4\r");
  EXPECT_EQ(bitrate_command(10000), "S0\r");
  EXPECT_EQ(bitrate_command(800000), "S7\r");
  EXPECT_EQ(bitrate_command(300000), "");
  EXPECT_EQ(bitrate_code(20000), 1);
  EXPECT_EQ(bitrate_code(0), std::nullopt);
  for (std::size_t i = 0; i < k_bitrates.size(); ++i)
    EXPECT_EQ(bitrate_code(k_bitrates[i]), static_cast<int>(i));
  EXPECT_EQ(k_open, "O\r");
  EXPECT_EQ(k_close, "C\r");
  EXPECT_EQ(k_timestamps_off, "Z0\r");
  EXPECT_EQ(k_version, "V\r");
  EXPECT_EQ(k_status_flags, "F\r");
}

TEST(SlcanPrintable, ControlBytesAreEscaped) {
  EXPECT_EQ(printable("t123\r"), "t123\\r");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("\a\n\t\"\\\x7F\xC3"), "\\a\\n\\t\\\"\\\\\\x7F\\xC3");
}

// Feeds `bytes` and returns each event with its line, as "L:text" / "T:text" / "X:text".
std::vector<std::string> split(LineSplitter& s, std::string_view bytes) {
  std::vector<std::string> out;
  for (char c : bytes) {
    const LineSplitter::Event e = s.push(c);
    if (e == LineSplitter::Event::Line) out.push_back("L:" + printable(s.line()));
    if (e == LineSplitter::Event::TooLong) out.push_back("X:" + printable(s.line()));
    if (e == LineSplitter::Event::Truncated) out.push_back("T:" + printable(s.line()));
  }
  return out;
}

TEST(SlcanSplitter, LinesBellsAndCrLf) {
  LineSplitter s;
  EXPECT_EQ(split(s, "t0800\rz\r\r\a"),
            (std::vector<std::string>{"L:t0800", "L:z", "L:", "L:\\a"}));
  // CR LF: the LF is skipped; an LF alone ends a line.
  EXPECT_EQ(split(s, "t0800\r\nV1013\n"), (std::vector<std::string>{"L:t0800", "L:V1013"}));
  // A line in pieces.
  EXPECT_TRUE(split(s, "t18").empty());
  EXPECT_EQ(s.pending(), 3u);
  EXPECT_EQ(split(s, "30\r"), (std::vector<std::string>{"L:t1830"}));
  // A BELL in the middle of a line cuts it short and is itself an error.
  EXPECT_EQ(split(s, "t12\a"), (std::vector<std::string>{"T:t12"}));
  EXPECT_TRUE(s.ended_by_bell());
  EXPECT_EQ(split(s, "\r"), (std::vector<std::string>{"L:"}));
  EXPECT_FALSE(s.ended_by_bell());
}

TEST(SlcanSplitter, OverlongLinesAreReportedOnceAndDiscarded) {
  LineSplitter s;
  const std::string longline(200, 'A');
  const std::vector<std::string> ev = split(s, longline + "\rt0800\r");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0], "X:" + std::string(k_max_line, 'A'));
  EXPECT_EQ(ev[1], "L:t0800");
  // Exactly k_max_line characters is still a line.
  EXPECT_EQ(split(s, std::string(k_max_line, 'B') + "\r"),
            (std::vector<std::string>{"L:" + std::string(k_max_line, 'B')}));
}

RC_GTEST_PROP(SlcanRoundTrip, EveryEncodableFrameDecodesToItself, ()) {
  Frame f{};
  f.extended = *rc::gen::arbitrary<bool>();
  f.rtr = *rc::gen::arbitrary<bool>();
  f.id = f.extended ? *rc::gen::inRange<std::uint32_t>(0, k_max_ext_id + 1)
                    : *rc::gen::inRange<std::uint32_t>(0, 0x800);
  f.dlc = *rc::gen::inRange<std::uint8_t>(0, 9);
  for (int i = 0; i < f.dlc; ++i) f.data[i] = *rc::gen::arbitrary<std::uint8_t>();
  Line l;
  RC_ASSERT(encode(f, l));
  RC_ASSERT(l.view().back() == '\r');
  // Through the splitter, byte by byte, as from an adapter.
  LineSplitter s;
  LineSplitter::Event last = LineSplitter::Event::None;
  for (char c : l.view()) last = s.push(c);
  RC_ASSERT(last == LineSplitter::Event::Line);
  const Decoded d = decode(s.line());
  RC_ASSERT(d.kind == Kind::Frame);
  RC_ASSERT(same(d.frame, f));
}

// Decoding any line yields a frame only when the line is exactly that frame's encoding (up to
// the case of its hex digits); everything else is a reply or malformed with a reason.
void check_line(const std::string& line) {
  const Decoded d = decode(line);
  const std::string why = reason_text(line, d);  // never crashes, whatever the reason
  RC_ASSERT(!why.empty());
  if (d.kind == Kind::Frame) {
    std::string upper = line;
    for (std::size_t i = 1; i < upper.size(); ++i)
      upper[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(upper[i])));
    RC_ASSERT(encoded(d.frame) == upper + "\r");
  }
  if (d.kind == Kind::Malformed) RC_ASSERT(d.reason != Reason::None);
}

RC_GTEST_PROP(SlcanFuzz, ArbitraryBytesNeverDecodeToAWrongFrame, (const std::string& line)) {
  check_line(line);
}

RC_GTEST_PROP(SlcanFuzz, NearMissesOfRealLinesNeverDecodeToAWrongFrame, ()) {
  // A real line with one character changed, dropped or added: the near misses a noisy serial
  // link produces.
  Frame f{};
  f.id = *rc::gen::inRange<std::uint32_t>(0, 0x800);
  f.dlc = *rc::gen::inRange<std::uint8_t>(0, 9);
  for (int i = 0; i < f.dlc; ++i) f.data[i] = *rc::gen::arbitrary<std::uint8_t>();
  std::string line = encoded(f);
  line.pop_back();  // the CR
  const std::size_t at = *rc::gen::inRange<std::size_t>(0, line.size());
  const char c = *rc::gen::elementOf(std::string("0123456789ABCDEFabcdefGtTrRzZ \x7F\x80"));
  switch (*rc::gen::inRange(0, 3)) {
    case 0: line[at] = c; break;
    case 1: line.erase(at, 1); break;
    default: line.insert(at, 1, c); break;
  }
  check_line(line);
  const Decoded d = decode(line);
  // A changed length or a stray character is never a frame.
  if (line.size() != 5 + 2u * f.dlc) RC_ASSERT(d.kind != Kind::Frame || d.frame.dlc != f.dlc);
}

RC_GTEST_PROP(SlcanFuzz, TheSplitterTakesAnyBytes, (const std::string& bytes)) {
  LineSplitter s;
  for (char c : bytes) {
    const LineSplitter::Event e = s.push(c);
    RC_ASSERT(s.pending() <= k_max_line);
    if (e == LineSplitter::Event::Line) {
      RC_ASSERT(s.line().size() <= k_max_line);
      RC_ASSERT(s.line().find('\r') == std::string_view::npos);
      check_line(std::string(s.line()));
    }
  }
}

}  // namespace
}  // namespace tendril::can::slcan
