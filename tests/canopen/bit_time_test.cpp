// CAN bit times (bit_time.hpp): frame lengths against ISO 11898-1's field list, the worst-case
// stuff bits against frames actually stuffed bit by bit, and the LingXtend cycle budget.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "frames.hpp"
#include "support/sweep.hpp"
#include "tendril/canopen/bit_time.hpp"

namespace tendril::canopen::bit_time {
namespace {

// The bits of a standard data frame from SOF to the end of the CRC (the stuffed span), with
// the CRC-15 of ISO 11898-1 (polynomial 0x4599).
std::vector<int> stuffed_span(u16 id, const std::vector<u8>& data) {
  std::vector<int> bits;
  auto put = [&](u32 v, int n) {
    for (int i = n - 1; i >= 0; --i) bits.push_back((v >> i) & 1);
  };
  put(0, 1);                  // SOF
  put(id, 11);                // identifier
  put(0, 1);                  // RTR: data frame
  put(0, 1);                  // IDE: standard
  put(0, 1);                  // r0
  put(static_cast<u32>(data.size()), 4);
  for (u8 b : data) put(b, 8);
  u32 crc = 0;
  for (int b : bits) {
    const int next = b ^ ((crc >> 14) & 1);
    crc = (crc << 1) & 0x7FFF;
    if (next) crc ^= 0x4599;
  }
  put(crc, 15);
  return bits;
}

// Stuff bits a transmitter inserts into `bits`: one after every five equal bits, the stuff bit
// itself counting toward the next run.
int count_stuff_bits(const std::vector<int>& bits) {
  int stuffed = 0, run = 0, last = -1;
  for (int b : bits) {
    if (b == last) {
      ++run;
    } else {
      last = b;
      run = 1;
    }
    if (run == 5) {
      ++stuffed;
      last = !b;  // the stuff bit, of opposite value, starts a new run
      run = 1;
    }
  }
  return stuffed;
}

TEST(BitTime, FrameLengthsFromTheFieldList) {
  EXPECT_EQ(frame_bits(u8{0}), 47);  // SYNC
  EXPECT_EQ(frame_bits(u8{1}), 55);  // heartbeat
  EXPECT_EQ(frame_bits(u8{6}), 95);  // RPDO2
  EXPECT_EQ(frame_bits(u8{7}), 103);
  EXPECT_EQ(frame_bits(u8{8}), 111);  // SDO, EMCY
  EXPECT_EQ(frame_bits(u8{15}), 111);  // a dlc above 8 carries 8 bytes
  EXPECT_EQ(max_stuff_bits(0), 8);
  EXPECT_EQ(max_stuff_bits(6), 20);
  EXPECT_EQ(max_stuff_bits(7), 22);
  EXPECT_EQ(max_stuff_bits(8), 24);
  EXPECT_EQ(worst_frame_bits(8), 135);
  EXPECT_EQ(k_stuffed_overhead_bits, 1 + 11 + 1 + 1 + 1 + 4 + 15);
  EXPECT_EQ(k_frame_overhead_bits + k_interframe_bits,
            k_stuffed_overhead_bits + 1 + 2 + 7 + k_interframe_bits);
  Frame rtr = test::frame(0x183, {});
  rtr.rtr = true;
  rtr.dlc = 7;  // a remote request for a 7-byte PDO carries no data
  EXPECT_EQ(frame_bits(rtr, false), 47);
  EXPECT_EQ(frame_bits(rtr, true), 55);
  EXPECT_EQ(frame_bits(test::frame(0x183, {1, 2, 3, 4, 5, 6, 7}), true), 125);
}

TEST(BitTime, StuffingOfRealFramesNeverExceedsTheBound) {
  // An empty frame on identifier 0 is 34 zero bits (its CRC is 0): a stuff bit after each
  // five, 6 in all, against a bound of 8.
  EXPECT_EQ(count_stuff_bits(stuffed_span(0, {})), 6);
  for (u8 n = 0; n <= 8; ++n) {
    EXPECT_LE(count_stuff_bits(stuffed_span(0, std::vector<u8>(n, 0x00))), max_stuff_bits(n));
    EXPECT_LE(count_stuff_bits(stuffed_span(0x7FF, std::vector<u8>(n, 0xFF))), max_stuff_bits(n));
  }
  std::mt19937_64 rng(tendril::test::sweep_seed());
  for (long k = 0; k < tendril::test::sweep_count(20000); ++k) {
    const u8 n = static_cast<u8>(rng() % 9);
    std::vector<u8> data(n);
    // Bytes biased toward long runs of equal bits.
    for (u8& b : data) b = (rng() & 3) == 0 ? static_cast<u8>(rng()) : ((rng() & 1) ? 0xFF : 0x00);
    const u16 id = static_cast<u16>(rng() & 0x7FF);
    ASSERT_LE(count_stuff_bits(stuffed_span(id, data)), max_stuff_bits(n))
        << std::hex << id << " " << int(n);
  }
}

TEST(BitTime, MicrosecondsRoundUp) {
  EXPECT_EQ(bits_to_us(1000, 1000000), 1000u);
  EXPECT_EQ(bits_to_us(111, 1000000), 111u);
  EXPECT_EQ(bits_to_us(111, 500000), 222u);
  EXPECT_EQ(bits_to_us(125, 125000), 1000u);
  EXPECT_EQ(bits_to_us(1, 3000000), 1u);
  EXPECT_EQ(bits_to_us(3, 3000000), 1u);
  EXPECT_EQ(bits_to_us(4, 3000000), 2u);
  EXPECT_EQ(bits_to_us(100, 0), 0u);
}

TEST(BitTime, TheLingxtendCycleTakesTwoAndAHalfToThreeMillisecondsAtOneMegabit) {
  // 6 x RPDO1 (7 bytes) + 6 x RPDO2 (6) + SYNC + 6 x TPDO1 (7) + 6 x TPDO2 (7).
  EXPECT_EQ(lingxtend::cycle_bits(6, false), 6u * (103 + 95 + 103 + 103) + 47);
  EXPECT_EQ(lingxtend::cycle_bits(6, false), 2471u);
  EXPECT_EQ(lingxtend::cycle_bits(6, true), 6u * (125 + 115 + 125 + 125) + 55);
  EXPECT_EQ(lingxtend::cycle_bits(6, true), 2995u);
  EXPECT_EQ(bits_to_us(lingxtend::cycle_bits(6, false), 1000000), 2471u);
  EXPECT_EQ(bits_to_us(lingxtend::cycle_bits(6, true), 1000000), 2995u);
  // So 1 kHz cannot be: a 1 ms period would need 247 % to 300 % of the bus.
  EXPECT_GT(lingxtend::load_per_mille(6, 1000, 1000000, false), 2400u);
  EXPECT_GT(lingxtend::load_per_mille(6, 1000, 1000000, true), 2990u);
}

TEST(BitTime, HeartbeatsAndLoad) {
  // Six 1-byte heartbeats every 50 ms and the master's every 20 ms: 6 x 55 x 20 + 55 x 50 =
  // 9350 bit/s nominal, 6 x 65 x 20 + 65 x 50 = 11050 at worst.
  EXPECT_EQ(lingxtend::heartbeat_bits_per_s(6, false), 9350u);
  EXPECT_EQ(lingxtend::heartbeat_bits_per_s(6, true), 11050u);
  // At the 5 ms period: (2995 / 5 ms + 11050 bit/s) / 1 Mbit/s = 61.0 %.
  EXPECT_EQ(lingxtend::load_per_mille(6, 5000, 1000000, true), 611u);
  EXPECT_EQ(lingxtend::load_per_mille(6, 5000, 1000000, false), 504u);  // 49.42 + 0.94 %
  EXPECT_EQ(lingxtend::load_per_mille(6, 0, 1000000, true), 0xFFFFFFFFu);
}

TEST(BitTime, FastestSyncPeriodUnderSeventyPercent) {
  // 2995 / (0.7 x 1e6 - 11050) s = 4347.2 us.
  const u32 t = lingxtend::min_sync_period_us(6, 1000000, 700);
  EXPECT_EQ(t, 4348u);
  EXPECT_LE(lingxtend::load_per_mille(6, t, 1000000, true), 700u);
  EXPECT_GT(lingxtend::load_per_mille(6, t - 5, 1000000, true), 700u);
  EXPECT_GE(lingxtend::k_sync_period_us, t);
  EXPECT_LT(lingxtend::k_sync_period_us - t, 1000u);  // the next whole millisecond
  // Half the bit rate, twice the period (plus the heartbeats' larger share).
  EXPECT_EQ(lingxtend::min_sync_period_us(6, 500000, 700), 8837u);  // 2995 / (350000 - 11050)
  // One drive alone fits 1 kHz at 1 Mbit/s: 55 + 490 bits.
  EXPECT_LE(lingxtend::min_sync_period_us(1, 1000000, 700), 1000u);
  // Heartbeats alone over the limit.
  EXPECT_EQ(lingxtend::min_sync_period_us(6, 10000, 700), 0xFFFFFFFFu);
}

static_assert(lingxtend::cycle_bits(6, true) == 2995, "usable in constant expressions");

}  // namespace
}  // namespace tendril::canopen::bit_time
