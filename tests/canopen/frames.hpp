// Helpers of the CANopen codec tests: frames from hand-written bytes, and frames printed the way
// a bus analyser shows them ("0x603 [2F 60 60 00 08 00 00 00]") so a failure shows the layout.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>
#include <ostream>
#include <string>

#include "tendril/canopen/frame.hpp"

namespace tendril::canopen::test {

// A standard data frame on `id` with exactly `bytes` (dlc = their count, at most 8).
inline Frame frame(u32 id, std::initializer_list<int> bytes) {
  Frame f{};
  f.id = id;
  f.dlc = static_cast<u8>(bytes.size());
  u8 i = 0;
  for (int b : bytes) f.data[i++] = static_cast<u8>(b);
  return f;
}

// "0x603 [2F 60 60 00 08 00 00 00]", with " rtr" / " ext" when set. Only the dlc's bytes.
inline std::string show(const Frame& f) {
  char buf[80];
  int n = std::snprintf(buf, sizeof buf, "0x%03X [", static_cast<unsigned>(f.id));
  for (u8 i = 0; i < f.dlc && i < k_max_dlc; ++i)
    n += std::snprintf(buf + n, sizeof buf - n, i ? " %02X" : "%02X", f.data[i]);
  n += std::snprintf(buf + n, sizeof buf - n, "]%s%s", f.rtr ? " rtr" : "",
                     f.extended ? " ext" : "");
  return std::string(buf, n);
}

// Frames are equal when their identifier, flags, length and first dlc bytes are.
inline bool same(const Frame& a, const Frame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.rtr != b.rtr || a.extended != b.extended) return false;
  for (u8 i = 0; i < a.dlc && i < k_max_dlc; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

// For EXPECT_TRUE(frames_equal(actual, expected)): both printed when they differ.
inline ::testing::AssertionResult frames_equal(const Frame& actual, const Frame& expected) {
  if (same(actual, expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\n  actual:   " << show(actual)
                                       << "\n  expected: " << show(expected);
}

}  // namespace tendril::canopen::test

namespace tendril::canopen {
// Lets GoogleTest print frames in failure messages.
inline void PrintTo(const Frame& f, std::ostream* os) { *os << test::show(f); }
}  // namespace tendril::canopen
