// Emergency messages (CiA 301 7.2.7): bytes against a hand-computed frame, round trips, the
// error-code texts, and malformed frames refused.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "frames.hpp"
#include "tendril/canopen/emcy.hpp"

namespace tendril::canopen {
namespace {

using test::frame;
using test::frames_equal;

TEST(Emcy, FollowingErrorOfNodeFive) {
  const u8 manufacturer[5] = {0x01, 0x02, 0x03, 0x04, 0x05};
  // 0x8611 following error, error register: generic + profile (0x21).
  EXPECT_TRUE(frames_equal(emcy::encode(5, emcy::k_following_error, 0x21, manufacturer),
                           frame(0x085, {0x11, 0x86, 0x21, 0x01, 0x02, 0x03, 0x04, 0x05})));
  EXPECT_TRUE(frames_equal(emcy::encode(1, emcy::k_no_error, 0),
                           frame(0x081, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00})));
}

TEST(Emcy, DecodesAndRecognisesTheReset) {
  emcy::Message m{};
  ASSERT_EQ(emcy::decode(frame(0x083, {0x10, 0x23, 0x03, 0xAA, 0, 0, 0, 0xBB}), m), Status::Ok);
  EXPECT_EQ(m.node, 3);
  EXPECT_EQ(m.error_code, 0x2310);
  EXPECT_EQ(m.error_register, emcy::k_er_generic | emcy::k_er_current);
  EXPECT_EQ(m.manufacturer[0], 0xAA);
  EXPECT_EQ(m.manufacturer[4], 0xBB);
  EXPECT_FALSE(emcy::is_reset(m));
  EXPECT_STREQ(emcy::code_text(m.error_code), "continuous over-current");
  ASSERT_EQ(emcy::decode(frame(0x083, {0, 0, 0, 0, 0, 0, 0, 0}), m), Status::Ok);
  EXPECT_TRUE(emcy::is_reset(m));
}

TEST(Emcy, MalformedFramesAreRefused) {
  emcy::Message m{};
  m.node = 99;
  EXPECT_EQ(emcy::decode(frame(0x083, {0x10, 0x23, 0x03}), m), Status::MalformedFrame);
  EXPECT_EQ(emcy::decode(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}), m), Status::MalformedFrame);
  EXPECT_EQ(emcy::decode(frame(0x183, {0, 0, 0, 0, 0, 0, 0, 0}), m), Status::MalformedFrame);
  Frame rtr = frame(0x083, {0, 0, 0, 0, 0, 0, 0, 0});
  rtr.rtr = true;
  EXPECT_EQ(emcy::decode(rtr, m), Status::MalformedFrame);
  EXPECT_EQ(m.node, 99);  // untouched
}

TEST(Emcy, CodeTextsNameTheCodeOrItsClass) {
  EXPECT_STREQ(emcy::code_text(0x8611), "following error");
  EXPECT_STREQ(emcy::code_text(0x3210), "DC link over-voltage");
  EXPECT_STREQ(emcy::code_text(0x4210), "device over-temperature");
  EXPECT_STREQ(emcy::code_text(0x2399), "current error");
  EXPECT_STREQ(emcy::code_text(0x5530), "device hardware error");
  EXPECT_STREQ(emcy::code_text(0xF001), "additional functions error");
  EXPECT_STREQ(emcy::code_text(0xFF42), "device specific error");
  EXPECT_STREQ(emcy::code_text(0xA000), "unknown error code");
  EXPECT_STREQ(emcy::code_text(0x0001), "unknown error code");
}

RC_GTEST_PROP(EmcyRoundTrip, DecodesToWhatWasEncoded, ()) {
  const u8 node = *rc::gen::inRange<u8>(1, 128);
  const u16 code = *rc::gen::arbitrary<u16>();
  const u8 reg = *rc::gen::arbitrary<u8>();
  u8 man[5];
  for (u8& b : man) b = *rc::gen::arbitrary<u8>();
  emcy::Message m{};
  RC_ASSERT(emcy::decode(emcy::encode(node, code, reg, man), m) == Status::Ok);
  RC_ASSERT(m.node == node && m.error_code == code && m.error_register == reg);
  for (int i = 0; i < 5; ++i) RC_ASSERT(m.manufacturer[i] == man[i]);
}

}  // namespace
}  // namespace tendril::canopen
