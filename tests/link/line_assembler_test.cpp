// Cutting received bytes into lines: pieces, terminators, over-long lines.
#include "tendril/link/line_assembler.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "support/sweep.hpp"

namespace tendril::link {
namespace {

std::vector<std::string> take_all(LineAssembler& a) {
  std::vector<std::string> out;
  while (auto line = a.next()) out.push_back(*line);
  return out;
}

void feed(LineAssembler& a, std::string_view s) {
  a.feed(s.data(), s.size());
}

TEST(LineAssembler, EveryTerminatorEndsALineAndEmptyLinesAreSkipped) {
  LineAssembler a(64);
  feed(a, "one\ntwo\r\nthree\rfour\n\r\n\nfive\n\rsix");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"one", "two", "three", "four", "five"}));
  EXPECT_EQ(a.pending_bytes(), 3u);
  feed(a, "\r");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"six"}));
  EXPECT_EQ(a.next(), std::nullopt);
}

TEST(LineAssembler, PiecesJoin) {
  LineAssembler a(64);
  feed(a, "sta");
  EXPECT_EQ(a.ready(), 0u);
  feed(a, "tus q=1");
  feed(a, ",2\r");
  feed(a, "\nok");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"status q=1,2"}));
  feed(a, "\n");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"ok"}));
}

TEST(LineAssembler, BytesPassUnchanged) {
  LineAssembler a(64);
  const std::string odd("a\x01\x18\x7F\xFF\t b", 8);
  feed(a, odd + "\n");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{odd}));
}

TEST(LineAssembler, OverLongLinesAreDiscardedWhole) {
  LineAssembler a(8);
  feed(a, "12345678\n");  // exactly the limit: kept
  feed(a, "123456789");   // one over: dropped up to its terminator, even across pieces
  feed(a, "more more more");
  feed(a, "\nok\n");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"12345678", "ok"}));
  EXPECT_EQ(a.overflows(), 1u);
  feed(a, std::string(100, 'x') + "\r\n" + std::string(9, 'y') + "\nlast\n");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"last"}));
  EXPECT_EQ(a.overflows(), 3u);
}

TEST(LineAssembler, ClearForgetsEverything) {
  LineAssembler a(4);
  feed(a, "ab\ncdefgh");  // a complete line and an over-long one in progress
  a.clear();
  feed(a, "xy\n");
  EXPECT_EQ(take_all(a), (std::vector<std::string>{"xy"}));
}

// Random cuts of one stream give the same lines as feeding it whole.
TEST(LineAssembler, RandomPiecesSweep) {
  std::mt19937 rng(test::sweep_seed());
  const long count = test::sweep_count(300);
  const char* const terminators[] = {"\n", "\r", "\r\n"};
  for (long i = 0; i < count; ++i) {
    std::string stream;
    std::vector<std::string> expected;
    const int lines = 1 + static_cast<int>(rng() % 20);
    for (int k = 0; k < lines; ++k) {
      const std::size_t len = 1 + rng() % 40;  // some over the limit of 32
      std::string line;
      for (std::size_t j = 0; j < len; ++j) line += static_cast<char>('a' + rng() % 26);
      if (len <= 32) expected.push_back(line);
      stream += line + terminators[rng() % 3];
    }
    LineAssembler a(32);
    std::size_t at = 0;
    while (at < stream.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 7, stream.size() - at);
      a.feed(stream.data() + at, n);
      at += n;
    }
    ASSERT_EQ(take_all(a), expected) << "sweep " << i;
    ASSERT_EQ(a.pending_bytes(), 0u);
  }
}

}  // namespace
}  // namespace tendril::link
