// The four LingXtend PDOs (lingxtend_bus.hpp): bytes against hand-computed frames, round trips,
// malformed frames refused, and the bring-up writes (lingxtend_setup.hpp) replayed on a small
// object dictionary that enforces CiA 301's order for changing a PDO mapping.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <map>
#include <utility>

#include "frames.hpp"
#include "tendril/canopen/lingxtend_setup.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::canopen {
namespace {

using test::frame;
using test::frames_equal;

TEST(PdoEncode, Rpdo1IsControlwordModeAndTargetPositionLittleEndian) {
  EXPECT_TRUE(frames_equal(pdo::encode(1, pdo::Rpdo1{0x000F, 8, 0x12345678}),
                           frame(0x201, {0x0F, 0x00, 0x08, 0x78, 0x56, 0x34, 0x12})));
  EXPECT_TRUE(frames_equal(pdo::encode(4, pdo::Rpdo1{0x0080, -1, -1}),
                           frame(0x204, {0x80, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF})));
}

TEST(PdoEncode, Rpdo2IsTargetVelocityAndTorque) {
  // -1000 counts/s = 0xFFFFFC18, -500 per mille = 0xFE0C.
  EXPECT_TRUE(frames_equal(pdo::encode(6, pdo::Rpdo2{-1000, -500}),
                           frame(0x306, {0x18, 0xFC, 0xFF, 0xFF, 0x0C, 0xFE})));
}

TEST(PdoEncode, Tpdo1AndTpdo2AsADriveSendsThem) {
  // -123456 counts = 0xFFFE1DC0.
  EXPECT_TRUE(frames_equal(pdo::encode(3, pdo::Tpdo1{0x0637, 8, -123456}),
                           frame(0x183, {0x37, 0x06, 0x08, 0xC0, 0x1D, 0xFE, 0xFF})));
  // 100000 counts/s = 0x000186A0, 250 per mille = 0x00FA, error register 0x81.
  EXPECT_TRUE(frames_equal(pdo::encode(2, pdo::Tpdo2{100000, 250, 0x81}),
                           frame(0x282, {0xA0, 0x86, 0x01, 0x00, 0xFA, 0x00, 0x81})));
}

TEST(PdoDecode, HandWrittenTpdosDecode) {
  pdo::Tpdo1 t1{};
  ASSERT_EQ(pdo::decode(frame(0x185, {0x50, 0x02, 0x00, 0x00, 0x00, 0x00, 0x80}), t1), Status::Ok);
  EXPECT_EQ(t1.statusword, 0x0250);
  EXPECT_EQ(t1.mode_display, 0);
  EXPECT_EQ(t1.position_actual, static_cast<i32>(0x80000000u));  // i32 minimum
  pdo::Tpdo2 t2{};
  ASSERT_EQ(pdo::decode(frame(0x281, {0xFF, 0xFF, 0xFF, 0x7F, 0x00, 0x80, 0x01}), t2), Status::Ok);
  EXPECT_EQ(t2.velocity_actual, 2147483647);
  EXPECT_EQ(t2.current_actual, -32768);
  EXPECT_EQ(t2.error_register, 0x01);
}

TEST(PdoDecode, WrongLengthFunctionNodeOrFlagsIsMalformedAndLeavesTheOutputAlone) {
  const pdo::Tpdo1 sentinel{0xBEEF, 42, 4242};
  const Frame good = pdo::encode(3, pdo::Tpdo1{0x0637, 8, 1000});
  pdo::Tpdo1 t = sentinel;
  ASSERT_EQ(pdo::decode(good, t), Status::Ok);

  Frame bad[7] = {good, good, good, good, good, good, good};
  bad[0].dlc = 6;               // too short
  bad[1].dlc = 8;               // longer than mapped
  bad[2].rtr = true;            // a remote request
  bad[3].extended = true;       // a 29-bit frame
  bad[4].id = 0x283;            // TPDO2's identifier
  bad[5].id = 0x180;            // node 0
  bad[6].id = 0x983;            // not an 11-bit identifier
  for (const Frame& f : bad) {
    t = sentinel;
    EXPECT_EQ(pdo::decode(f, t), Status::MalformedFrame) << test::show(f);
    EXPECT_EQ(t.statusword, sentinel.statusword);
    EXPECT_EQ(t.position_actual, sentinel.position_actual);
  }
  pdo::Rpdo1 r1{};
  pdo::Rpdo2 r2{};
  pdo::Tpdo2 t2{};
  EXPECT_EQ(pdo::decode(good, r1), Status::MalformedFrame);
  EXPECT_EQ(pdo::decode(good, r2), Status::MalformedFrame);
  EXPECT_EQ(pdo::decode(good, t2), Status::MalformedFrame);
  EXPECT_EQ(pdo::decode(frame(0x303, {0, 0, 0, 0, 0, 0, 0}), r2), Status::MalformedFrame);
  EXPECT_EQ(pdo::decode(frame(0x283, {0, 0, 0, 0, 0, 0}), t2), Status::MalformedFrame);
}

RC_GTEST_PROP(PdoRoundTrip, EveryPdoDecodesToWhatWasEncoded, ()) {
  const u8 node = *rc::gen::inRange<u8>(1, 128);
  const pdo::Rpdo1 a{*rc::gen::arbitrary<u16>(), *rc::gen::arbitrary<i8>(),
                     *rc::gen::arbitrary<i32>()};
  const pdo::Rpdo2 b{*rc::gen::arbitrary<i32>(), *rc::gen::arbitrary<i16>()};
  const pdo::Tpdo1 c{*rc::gen::arbitrary<u16>(), *rc::gen::arbitrary<i8>(),
                     *rc::gen::arbitrary<i32>()};
  const pdo::Tpdo2 d{*rc::gen::arbitrary<i32>(), *rc::gen::arbitrary<i16>(),
                     *rc::gen::arbitrary<u8>()};
  pdo::Rpdo1 a2{};
  pdo::Rpdo2 b2{};
  pdo::Tpdo1 c2{};
  pdo::Tpdo2 d2{};
  const Frame fa = pdo::encode(node, a), fb = pdo::encode(node, b), fc = pdo::encode(node, c),
              fd = pdo::encode(node, d);
  RC_ASSERT(pdo::decode(fa, a2) == Status::Ok);
  RC_ASSERT(pdo::decode(fb, b2) == Status::Ok);
  RC_ASSERT(pdo::decode(fc, c2) == Status::Ok);
  RC_ASSERT(pdo::decode(fd, d2) == Status::Ok);
  RC_ASSERT(node_of(fa.id) == node && node_of(fd.id) == node);
  RC_ASSERT(a2.controlword == a.controlword && a2.mode == a.mode &&
            a2.target_position == a.target_position);
  RC_ASSERT(b2.target_velocity == b.target_velocity && b2.target_torque == b.target_torque);
  RC_ASSERT(c2.statusword == c.statusword && c2.mode_display == c.mode_display &&
            c2.position_actual == c.position_actual);
  RC_ASSERT(d2.velocity_actual == d.velocity_actual && d2.current_actual == d.current_actual &&
            d2.error_register == d.error_register);
}

TEST(PdoConfig, MappingsAddUpToTheFrameLengths) {
  const pdo::Which all[] = {pdo::Which::Rpdo1, pdo::Which::Rpdo2, pdo::Which::Tpdo1,
                            pdo::Which::Tpdo2};
  const u8 dlc[] = {7, 6, 7, 7};
  for (int i = 0; i < 4; ++i) {
    const pdo::Config c = pdo::config(all[i]);
    EXPECT_EQ(pdo::mapped_bytes(c), c.dlc);
    EXPECT_EQ(c.dlc, dlc[i]);
    EXPECT_EQ(c.transmission, 1);
  }
  EXPECT_EQ(pdo::config(pdo::Which::Rpdo1).map[2], 0x607A0020u);
  EXPECT_EQ(pdo::config(pdo::Which::Tpdo2).map[2], 0x10010008u);
  EXPECT_EQ(pdo::mapping_entry(0x6041, 0, 16), 0x60410010u);
}

TEST(LingxtendSetup, TheWritesOfNodeThreeInOrder) {
  using lingxtend_bus::setup_write;
  struct W {
    u16 index;
    u8 sub;
    u32 value;
    u8 size;
  };
  const W expected[] = {
      {0x1400, 1, 0x80000203u, 4}, {0x1400, 2, 1, 1}, {0x1600, 0, 0, 1},
      {0x1600, 1, 0x60400010u, 4}, {0x1600, 2, 0x60600008u, 4}, {0x1600, 3, 0x607A0020u, 4},
      {0x1600, 0, 3, 1},           {0x1400, 1, 0x203, 4},
      {0x1401, 1, 0x80000303u, 4}, {0x1401, 2, 1, 1}, {0x1601, 0, 0, 1},
      {0x1601, 1, 0x60FF0020u, 4}, {0x1601, 2, 0x60710010u, 4}, {0x1601, 0, 2, 1},
      {0x1401, 1, 0x303, 4},
      {0x1800, 1, 0x80000183u, 4}, {0x1800, 2, 1, 1}, {0x1A00, 0, 0, 1},
      {0x1A00, 1, 0x60410010u, 4}, {0x1A00, 2, 0x60610008u, 4}, {0x1A00, 3, 0x60640020u, 4},
      {0x1A00, 0, 3, 1},           {0x1800, 1, 0x183, 4},
      {0x1801, 1, 0x80000283u, 4}, {0x1801, 2, 1, 1}, {0x1A01, 0, 0, 1},
      {0x1A01, 1, 0x606C0020u, 4}, {0x1A01, 2, 0x60780010u, 4}, {0x1A01, 3, 0x10010008u, 4},
      {0x1A01, 0, 3, 1},           {0x1801, 1, 0x283, 4},
      {0x1017, 0, 50, 2},          {0x1016, 1, 0x007F0064u, 4}, {0x6007, 0, 1, 2},
      {0x605A, 0, 2, 2},           {0x6060, 0, 8, 1}};
  ASSERT_EQ(sizeof expected / sizeof expected[0], lingxtend_bus::k_setup_writes);
  for (u8 i = 0; i < lingxtend_bus::k_setup_writes; ++i) {
    const lingxtend_bus::SdoWrite w = setup_write(3, i);
    EXPECT_EQ(w.index, expected[i].index) << "step " << int(i);
    EXPECT_EQ(w.subindex, expected[i].sub) << "step " << int(i);
    EXPECT_EQ(w.value, expected[i].value) << "step " << int(i);
    EXPECT_EQ(w.size, expected[i].size) << "step " << int(i);
  }
  // Past the end: the last write again.
  EXPECT_EQ(setup_write(3, 200).index, 0x6060);
  // The last write as an SDO frame: 0x6060 = 8 to node 3.
  const lingxtend_bus::SdoWrite last = setup_write(3, lingxtend_bus::k_setup_writes - 1);
  EXPECT_TRUE(frames_equal(sdo::download_request(3, last.index, last.subindex, last.value, last.size),
                           frame(0x603, {0x2F, 0x60, 0x60, 0x00, 0x08, 0x00, 0x00, 0x00})));
}

// A drive's object dictionary that refuses mapping writes CiA 301 forbids: an entry or a count
// while the PDO is enabled, an entry while the count is not 0, a count above the entries
// written or past 64 bits.
class MappingDictionary {
 public:
  // Ok, or the abort code a drive would answer.
  u32 write(u16 index, u8 sub, u32 value) {
    const bool is_map = (index >= 0x1600 && index <= 0x1603) || (index >= 0x1A00 && index <= 0x1A03);
    if (is_map) {
      const u16 comm = static_cast<u16>(index - 0x200);
      if (!(get(comm, 1) & pdo::k_pdo_disabled)) return 0x06010000;  // PDO enabled
      if (sub == 0) {
        u32 bits = 0;
        for (u8 s = 1; s <= value; ++s) bits += get(index, s) & 0xFF;
        if (value > 8 || bits > 64) return 0x06040042;
      } else if (get(index, 0) != 0) {
        return 0x06010000;
      }
    }
    od_[{index, sub}] = value;
    return 0;
  }
  u32 get(u16 index, u8 sub) const {
    const auto it = od_.find({index, sub});
    return it == od_.end() ? 0u : it->second;
  }

 private:
  std::map<std::pair<u16, u8>, u32> od_;
};

TEST(LingxtendSetup, ReplayedOnADriveTheWritesLeaveEveryPdoConfiguredAndEnabled) {
  for (u8 node = 1; node <= lingxtend_bus::k_drives; ++node) {
    MappingDictionary od;
    // A drive out of the box: its default PDOs enabled with some other mapping.
    for (u16 comm : {0x1400, 0x1401, 0x1800, 0x1801}) od.write(comm, 1, 0x180u + node);
    for (u8 i = 0; i < lingxtend_bus::k_setup_writes; ++i) {
      const lingxtend_bus::SdoWrite w = lingxtend_bus::setup_write(node, i);
      // Through the SDO codec, as the drive would receive it.
      sdo::Request r{};
      ASSERT_EQ(sdo::decode_request(
                    sdo::download_request(node, w.index, w.subindex, w.value, w.size), r),
                Status::Ok);
      ASSERT_EQ(od.write(r.index, r.subindex, r.value), 0u)
          << "node " << int(node) << " step " << int(i) << " " << std::hex << r.index << ":"
          << int(r.subindex);
    }
    for (u8 w = 0; w < pdo::k_pdo_count; ++w) {
      const pdo::Config c = pdo::config(static_cast<pdo::Which>(w));
      EXPECT_EQ(od.get(c.comm_index, 1), static_cast<u32>(c.cob_base + node));  // enabled
      EXPECT_EQ(od.get(c.comm_index, 2), 1u);
      ASSERT_EQ(od.get(c.map_index, 0), c.entries);
      for (u8 e = 0; e < c.entries; ++e) EXPECT_EQ(od.get(c.map_index, e + 1), c.map[e]);
    }
    EXPECT_EQ(od.get(0x1017, 0), lingxtend_bus::k_heartbeat_ms);
    EXPECT_EQ(od.get(0x605A, 0), 2u);
    EXPECT_EQ(od.get(0x6060, 0), 8u);
  }
}

}  // namespace
}  // namespace tendril::canopen
