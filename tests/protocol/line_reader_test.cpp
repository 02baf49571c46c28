// Framing of received bytes: terminators, real-time bytes anywhere, over-long lines, bytes
// that are not printable ASCII, blank lines; and the checksum split.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tendril/protocol/checksum.hpp"
#include "tendril/protocol/line_reader.hpp"

namespace tendril::protocol {
namespace {

// Everything a byte string produced, as text: "L:<line>", "R:<byte>", "E:<code>".
std::vector<std::string> run(LineReader& r, const std::string& bytes) {
  std::vector<std::string> out;
  for (char c : bytes) {
    const ReaderOutput o = r.push(static_cast<u8>(c));
    switch (o.kind) {
      case ReaderEvent::None:
        break;
      case ReaderEvent::Realtime:
        out.push_back(std::string("R:") + static_cast<char>(o.realtime));
        break;
      case ReaderEvent::Line:
        EXPECT_EQ(o.text[o.size], '\0');
        out.push_back("L:" + std::string(o.text, o.size));
        break;
      case ReaderEvent::Error:
        out.push_back("E:" + std::to_string(status_code(o.error)));
        break;
    }
  }
  return out;
}

std::vector<std::string> run(const std::string& bytes) {
  LineReader r;
  return run(r, bytes);
}

using V = std::vector<std::string>;

TEST(ProtocolLineReader, EveryTerminatorEndsALine) {
  EXPECT_EQ(run("move 1 2 3\n"), V{"L:move 1 2 3"});
  EXPECT_EQ(run("move 1 2 3\r"), V{"L:move 1 2 3"});
  EXPECT_EQ(run("move 1 2 3\r\n"), V{"L:move 1 2 3"});
  EXPECT_EQ(run("a\rb\nc\r\nd\n\re\n"), (V{"L:a", "L:b", "L:c", "L:d", "L:e"}));
  EXPECT_EQ(run("\r\n\n\r  \t \r\n"), V{}) << "empty and blank lines are dropped";
  EXPECT_EQ(run("  status\t\n"), V{"L:  status\t"}) << "blanks are kept for the parser";
  EXPECT_EQ(run("no end yet"), V{});
}

TEST(ProtocolLineReader, RealtimeBytesAreTakenOutWhereverTheyAre) {
  EXPECT_EQ(run("mo?ve 1 !2 3~\x18\n"), (V{"R:?", "R:!", "R:~", "R:\x18", "L:move 1 2 3"}));
  EXPECT_EQ(run("?\n"), V{"R:?"}) << "a line of only a real-time byte is empty";
  EXPECT_EQ(run("!!"), (V{"R:!", "R:!"}));
  LineReader r;
  run(r, "mov");
  EXPECT_EQ(r.pending(), 3u);
  EXPECT_EQ(run(r, "?"), V{"R:?"}) << "reported at once, mid-line";
  EXPECT_EQ(run(r, "e 1 2 3\n"), V{"L:move 1 2 3"});
}

TEST(ProtocolLineReader, OverLongLinesAreDiscardedWholeAndReportedOnce) {
  const std::string longest(k_max_line, 'x');
  EXPECT_EQ(run(longest + "\n"), V{"L:" + longest});
  EXPECT_EQ(run(longest + "y\n"), V{"E:402"});
  EXPECT_EQ(run(std::string(1000, 'x') + "\nstatus\n"), (V{"E:402", "L:status"}));
  EXPECT_EQ(run(std::string(200, ' ') + "\n"), V{"E:402"}) << "blanks count";
  // Real-time bytes inside still act, and do not count.
  EXPECT_EQ(run(longest + "?\n"), (V{"R:?", "L:" + longest}));
  EXPECT_EQ(run(std::string(150, 'x') + "!" + std::string(150, 'x') + "\r\n"), (V{"R:!", "E:402"}));
}

TEST(ProtocolLineReader, BytesThatAreNotPrintableAsciiSpoilTheLine) {
  LineReader r;
  for (const u8 bad : {u8{0x00}, u8{0x01}, u8{0x08}, u8{0x1b}, u8{0x7f}, u8{0x80}, u8{0xff}}) {
    std::vector<std::string> out;
    ReaderOutput last{};
    for (const u8 b : {u8{'g'}, u8{'o'}, bad, u8{'x'}, bad, u8{'\n'}}) {
      const ReaderOutput o = r.push(b);
      if (o.kind != ReaderEvent::None) last = o;
    }
    EXPECT_EQ(last.kind, ReaderEvent::Error) << int(bad);
    EXPECT_EQ(last.error, Status::InvalidArgument);
    EXPECT_EQ(last.bad_byte, bad) << "the first offending byte";
    EXPECT_EQ(last.bad_column, 3) << int(bad);
    EXPECT_EQ(run(r, "status\n"), V{"L:status"}) << "the next line is clean";
  }
  EXPECT_EQ(run("a\tb\n"), V{"L:a\tb"}) << "tab is a separator, not a fault";
}

TEST(ProtocolChecksum, SplitsAndChecksTheText) {
  const std::string text = "move 1 2 3";
  u8 x = 0;
  for (char c : text) x = static_cast<u8>(x ^ static_cast<u8>(c));
  char hh[3];
  std::snprintf(hh, sizeof(hh), "%02X", x);
  const std::string good = text + "*" + hh;
  ChecksumCheck c = check_checksum(good.data(), good.size());
  EXPECT_EQ(c.status, Status::Ok);
  EXPECT_TRUE(c.present);
  EXPECT_EQ(c.text_len, text.size());
  EXPECT_EQ(c.given, x);
  std::snprintf(hh, sizeof(hh), "%02x", x);
  const std::string lower = text + "*" + hh;
  EXPECT_EQ(check_checksum(lower.data(), lower.size()).status, Status::Ok) << "lower-case hex";

  std::snprintf(hh, sizeof(hh), "%02X", x ^ 1);
  const std::string bad = text + "*" + hh;
  c = check_checksum(bad.data(), bad.size());
  EXPECT_EQ(c.status, Status::BadChecksum);
  EXPECT_FALSE(c.malformed);
  EXPECT_EQ(c.computed, x);
  EXPECT_EQ(c.given, x ^ 1);

  for (const std::string& m : std::vector<std::string>{"status*", "status*1", "status*123",
                                                       "status*G0", "status*0 ", "status* 00"}) {
    c = check_checksum(m.data(), m.size());
    EXPECT_EQ(c.status, Status::BadChecksum) << m;
    EXPECT_TRUE(c.malformed) << m;
  }
  c = check_checksum("status", 6);
  EXPECT_EQ(c.status, Status::Ok);
  EXPECT_FALSE(c.present);
  EXPECT_EQ(c.text_len, 6u);
  c = check_checksum("*00", 3);
  EXPECT_EQ(c.status, Status::Ok) << "the XOR of nothing is 00";
  EXPECT_EQ(c.text_len, 0u);
}

}  // namespace
}  // namespace tendril::protocol
