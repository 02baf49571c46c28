// Expedited SDO (CiA 301 7.2.4): the bytes of each request and response against hand-computed
// frames, round trips of every size, and the transfers the codec does not serve refused.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "frames.hpp"
#include "tendril/canopen/objects.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::canopen {
namespace {

using test::frame;
using test::frames_equal;

TEST(SdoEncode, DownloadOfOneByteModesOfOperationToNodeThree) {
  // 0x6060 = 8 (cyclic synchronous position): 0x2F = initiate download, expedited, 1 byte.
  EXPECT_TRUE(frames_equal(sdo::download_request(3, od::k_modes_of_operation, 0, 8, 1),
                           frame(0x603, {0x2F, 0x60, 0x60, 0x00, 0x08, 0x00, 0x00, 0x00})));
}

TEST(SdoEncode, DownloadsOfTwoThreeAndFourBytes) {
  EXPECT_TRUE(frames_equal(sdo::download_request(1, od::k_heartbeat_producer, 0, 50, 2),
                           frame(0x601, {0x2B, 0x17, 0x10, 0x00, 0x32, 0x00, 0x00, 0x00})));
  EXPECT_TRUE(frames_equal(sdo::download_request(5, 0x2000, 7, 0x00ABCDEF, 3),
                           frame(0x605, {0x27, 0x00, 0x20, 0x07, 0xEF, 0xCD, 0xAB, 0x00})));
  // TPDO1 COB-ID of node 1, disabled (bit 31).
  EXPECT_TRUE(frames_equal(sdo::download_request(1, 0x1800, 1, 0x80000181u, 4),
                           frame(0x601, {0x23, 0x00, 0x18, 0x01, 0x81, 0x01, 0x00, 0x80})));
}

TEST(SdoEncode, SizeOutsideOneToFourIsTakenAsFourAndHighBytesAreCleared) {
  EXPECT_TRUE(frames_equal(sdo::download_request(2, 0x6040, 0, 0x11223344u, 0),
                           frame(0x602, {0x23, 0x40, 0x60, 0x00, 0x44, 0x33, 0x22, 0x11})));
  EXPECT_TRUE(frames_equal(sdo::download_request(2, 0x6040, 0, 0x11223344u, 9),
                           frame(0x602, {0x23, 0x40, 0x60, 0x00, 0x44, 0x33, 0x22, 0x11})));
  EXPECT_TRUE(frames_equal(sdo::download_request(2, 0x6040, 0, 0x11223344u, 1),
                           frame(0x602, {0x2F, 0x40, 0x60, 0x00, 0x44, 0x00, 0x00, 0x00})));
}

TEST(SdoEncode, UploadAndTheServersAnswers) {
  EXPECT_TRUE(frames_equal(sdo::upload_request(2, od::k_statusword, 0),
                           frame(0x602, {0x40, 0x41, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00})));
  EXPECT_TRUE(frames_equal(sdo::upload_response(2, od::k_statusword, 0, 0x0237, 2),
                           frame(0x582, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00})));
  EXPECT_TRUE(frames_equal(sdo::upload_response(6, od::k_device_type, 0, 0x00020192u, 4),
                           frame(0x586, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00})));
  EXPECT_TRUE(frames_equal(sdo::download_response(3, od::k_modes_of_operation, 0),
                           frame(0x583, {0x60, 0x60, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00})));
  EXPECT_TRUE(frames_equal(
      sdo::abort_response(4, od::k_modes_of_operation, 0,
                          static_cast<u32>(sdo::Abort::InvalidValue)),
      frame(0x584, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06})));
  EXPECT_TRUE(frames_equal(
      sdo::abort_request(4, 0x1A00, 1, static_cast<u32>(sdo::Abort::Timeout)),
      frame(0x604, {0x80, 0x00, 0x1A, 0x01, 0x00, 0x00, 0x04, 0x05})));
}

TEST(SdoDecode, RequestsAsADriveSeesThem) {
  sdo::Request r{};
  ASSERT_EQ(sdo::decode_request(frame(0x603, {0x2F, 0x60, 0x60, 0x00, 0x08, 0xAA, 0xBB, 0xCC}), r),
            Status::Ok);
  EXPECT_EQ(r.kind, sdo::RequestKind::Download);
  EXPECT_EQ(r.node, 3);
  EXPECT_EQ(r.index, 0x6060);
  EXPECT_EQ(r.subindex, 0);
  EXPECT_EQ(r.size, 1);
  EXPECT_EQ(r.value, 8u);  // bytes past the indicated size are not data
  // 0x22: expedited, size not indicated: four bytes.
  ASSERT_EQ(sdo::decode_request(frame(0x601, {0x22, 0x17, 0x10, 0x00, 0x32, 0x00, 0x00, 0x00}), r),
            Status::Ok);
  EXPECT_EQ(r.size, 4);
  EXPECT_EQ(r.value, 50u);
  ASSERT_EQ(sdo::decode_request(frame(0x602, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}), r), Status::Ok);
  EXPECT_EQ(r.kind, sdo::RequestKind::Upload);
  EXPECT_EQ(r.index, 0x6041);
  ASSERT_EQ(sdo::decode_request(frame(0x604, {0x80, 0x00, 0x1A, 0x01, 0x00, 0x00, 0x04, 0x05}), r),
            Status::Ok);
  EXPECT_EQ(r.kind, sdo::RequestKind::Abort);
  EXPECT_EQ(r.value, 0x05040000u);
}

TEST(SdoDecode, ResponsesAsTheMasterSeesThem) {
  sdo::Response r{};
  ASSERT_EQ(sdo::decode_response(frame(0x582, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0xFF, 0xFF}),
                                 r),
            Status::Ok);
  EXPECT_EQ(r.kind, sdo::ResponseKind::Uploaded);
  EXPECT_EQ(r.node, 2);
  EXPECT_EQ(r.index, 0x6041);
  EXPECT_EQ(r.size, 2);
  EXPECT_EQ(r.value, 0x0237u);
  ASSERT_EQ(sdo::decode_response(frame(0x586, {0x42, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}),
                                 r),
            Status::Ok);
  EXPECT_EQ(r.size, 4);
  EXPECT_EQ(r.value, 0x00020192u);
  ASSERT_EQ(sdo::decode_response(frame(0x583, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}), r),
            Status::Ok);
  EXPECT_EQ(r.kind, sdo::ResponseKind::Downloaded);
  EXPECT_EQ(r.index, 0x6060);
  ASSERT_EQ(sdo::decode_response(frame(0x584, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}),
                                 r),
            Status::Ok);
  EXPECT_EQ(r.kind, sdo::ResponseKind::Abort);
  EXPECT_EQ(r.value, 0x06090030u);
  EXPECT_STREQ(sdo::abort_text(r.value), "invalid value for parameter");
  EXPECT_STREQ(sdo::abort_text(0x12345678u), "unknown abort code");
}

TEST(SdoDecode, WrongLengthIdentifierOrFlagsIsMalformed) {
  sdo::Request q{};
  sdo::Response r{};
  const Frame ok_req = frame(0x603, {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0});
  const Frame ok_rsp = frame(0x583, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0});
  ASSERT_EQ(sdo::decode_request(ok_req, q), Status::Ok);
  ASSERT_EQ(sdo::decode_response(ok_rsp, r), Status::Ok);

  Frame f = ok_req;
  f.dlc = 7;
  EXPECT_EQ(sdo::decode_request(f, q), Status::MalformedFrame);
  f = ok_req;
  f.rtr = true;
  EXPECT_EQ(sdo::decode_request(f, q), Status::MalformedFrame);
  f = ok_req;
  f.extended = true;
  EXPECT_EQ(sdo::decode_request(f, q), Status::MalformedFrame);
  // A request on the response identifier, a response on the request identifier.
  EXPECT_EQ(sdo::decode_request(frame(0x583, {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}), q),
            Status::MalformedFrame);
  EXPECT_EQ(sdo::decode_response(frame(0x603, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}), r),
            Status::MalformedFrame);
  EXPECT_EQ(sdo::decode_request(frame(0x600, {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}), q),
            Status::MalformedFrame);  // node 0
  f = ok_rsp;
  f.dlc = 4;
  EXPECT_EQ(sdo::decode_response(f, r), Status::MalformedFrame);
  f = ok_rsp;
  f.rtr = true;
  EXPECT_EQ(sdo::decode_response(f, r), Status::MalformedFrame);
}

TEST(SdoDecode, SegmentedBlockAndUnknownCommandsAreMalformed) {
  sdo::Request q{};
  sdo::Response r{};
  // 0x21: segmented download initiate; 0x20: download without e; 0x30: reserved bit 4;
  // 0x00: download segment; 0xC0/0xA0: block transfers; 0x41: upload with s only.
  for (int cs : {0x21, 0x20, 0x30, 0x3F, 0x00, 0x60, 0xA0, 0xC0, 0x41, 0x43})
    EXPECT_EQ(sdo::decode_request(frame(0x601, {cs, 0, 0x10, 0, 0, 0, 0, 0}), q),
              Status::MalformedFrame)
        << std::hex << cs;
  // 0x41: segmented upload response (a long object); 0x40: upload without e; 0x50: reserved
  // bit; 0x20: upload segment; 0xC0/0xA0: block; 0x23: a download request's byte.
  for (int cs : {0x41, 0x40, 0x50, 0x5F, 0x00, 0x20, 0x23, 0xA0, 0xC0, 0x61})
    EXPECT_EQ(sdo::decode_response(frame(0x581, {cs, 0, 0x10, 0, 0, 0, 0, 0}), r),
              Status::MalformedFrame)
        << std::hex << cs;
}

TEST(SdoCommandByte, ExpeditedSpecifiersOfEachSize) {
  EXPECT_EQ(sdo::expedited_cs(sdo::k_ccs_download, 1), 0x2F);
  EXPECT_EQ(sdo::expedited_cs(sdo::k_ccs_download, 2), 0x2B);
  EXPECT_EQ(sdo::expedited_cs(sdo::k_ccs_download, 3), 0x27);
  EXPECT_EQ(sdo::expedited_cs(sdo::k_ccs_download, 4), 0x23);
  EXPECT_EQ(sdo::expedited_cs(sdo::k_scs_upload, 1), 0x4F);
  EXPECT_EQ(sdo::expedited_cs(sdo::k_scs_upload, 4), 0x43);
  for (u8 n = 1; n <= 4; ++n) EXPECT_EQ(sdo::expedited_size(sdo::expedited_cs(0x20, n)), n);
  EXPECT_EQ(sdo::expedited_size(0x22), 4);
  EXPECT_EQ(sdo::expedited_size(0x21), 0);
}

RC_GTEST_PROP(SdoRoundTrip, DownloadDecodesToWhatWasWritten, ()) {
  const u8 node = *rc::gen::inRange<u8>(1, 128);
  const u16 index = *rc::gen::arbitrary<u16>();
  const u8 sub = *rc::gen::arbitrary<u8>();
  const u32 value = *rc::gen::arbitrary<u32>();
  const u8 size = *rc::gen::inRange<u8>(1, 5);
  sdo::Request r{};
  RC_ASSERT(sdo::decode_request(sdo::download_request(node, index, sub, value, size), r) ==
            Status::Ok);
  RC_ASSERT(r.kind == sdo::RequestKind::Download);
  RC_ASSERT(r.node == node);
  RC_ASSERT(r.index == index);
  RC_ASSERT(r.subindex == sub);
  RC_ASSERT(r.size == size);
  const u32 mask = size == 4 ? 0xFFFFFFFFu : ((1u << (8 * size)) - 1u);
  RC_ASSERT(r.value == (value & mask));
}

RC_GTEST_PROP(SdoRoundTrip, UploadResponseAndAbortDecodeToWhatWasSent, ()) {
  const u8 node = *rc::gen::inRange<u8>(1, 128);
  const u16 index = *rc::gen::arbitrary<u16>();
  const u8 sub = *rc::gen::arbitrary<u8>();
  const u32 value = *rc::gen::arbitrary<u32>();
  const u8 size = *rc::gen::inRange<u8>(1, 5);
  sdo::Response r{};
  RC_ASSERT(sdo::decode_response(sdo::upload_response(node, index, sub, value, size), r) ==
            Status::Ok);
  RC_ASSERT(r.kind == sdo::ResponseKind::Uploaded);
  RC_ASSERT(r.node == node && r.index == index && r.subindex == sub && r.size == size);
  const u32 mask = size == 4 ? 0xFFFFFFFFu : ((1u << (8 * size)) - 1u);
  RC_ASSERT(r.value == (value & mask));
  RC_ASSERT(sdo::decode_response(sdo::abort_response(node, index, sub, value), r) == Status::Ok);
  RC_ASSERT(r.kind == sdo::ResponseKind::Abort && r.value == value && r.index == index);
}

// Any 8-byte frame on 0x580+n either decodes to something whose re-encoding gives the same
// meaning, or is malformed: never a value read from the wrong bytes.
RC_GTEST_PROP(SdoDecode, ArbitraryResponsesReencodeToTheSameMeaning, ()) {
  Frame f{};
  f.id = 0x580u + *rc::gen::inRange<u32>(1, 128);
  f.dlc = 8;
  for (u8& b : f.data) b = *rc::gen::arbitrary<u8>();
  sdo::Response r{};
  if (sdo::decode_response(f, r) != Status::Ok) return;
  const Frame g = r.kind == sdo::ResponseKind::Uploaded
                      ? sdo::upload_response(r.node, r.index, r.subindex, r.value, r.size)
                  : r.kind == sdo::ResponseKind::Downloaded
                      ? sdo::download_response(r.node, r.index, r.subindex)
                      : sdo::abort_response(r.node, r.index, r.subindex, r.value);
  sdo::Response again{};
  RC_ASSERT(sdo::decode_response(g, again) == Status::Ok);
  RC_ASSERT(again.kind == r.kind && again.value == r.value && again.size == r.size &&
            again.index == r.index && again.subindex == r.subindex && again.node == r.node);
  // The bytes the response carries as its data are exactly the frame's.
  for (u8 i = 0; i < r.size; ++i) RC_ASSERT(g.data[4 + i] == f.data[4 + i]);
}

}  // namespace
}  // namespace tendril::canopen
