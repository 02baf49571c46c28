// How long CAN frames occupy the bus, and what that allows for the LingXtend cycle.
//
// A classic CAN 2.0A data frame with n data bytes (ISO 11898-1) is
//   SOF 1 + identifier 11 + RTR 1 + IDE 1 + r0 1 + DLC 4 + data 8n + CRC 15 + CRC delimiter 1
//   + ACK slot and delimiter 2 + end of frame 7 = 44 + 8n bits,
// followed by 3 bits of interframe space: 47 + 8n bit times per frame, nominal. The transmitter
// inserts a stuff bit after five equal bits in the 34 + 8n bits from SOF to the end of the CRC;
// at worst (Tindell, Burns & Wellings 1995, corrected by Davis et al. 2007) that adds
// floor((34 + 8n - 1) / 4) bits. A remote frame carries no data whatever its DLC says.
//
// One LingXtend cycle (lingxtend_bus.hpp) is six RPDO1 (7 bytes), six RPDO2 (6), one SYNC (0),
// six TPDO1 (7) and six TPDO2 (7): 2471 bits nominal, 2995 at worst, i.e. 2.47 .. 3.00 ms at
// 1 Mbit/s. Six drives cannot be exchanged at 1 kHz on one 1 Mbit/s bus; the fastest sync
// period that keeps the worst case, heartbeats included, under 70 % load is 4.35 ms, so the
// bus runs at a 5 ms sync period (200 Hz) while the controller may loop faster
// (docs/servo_bus.md).
//
// The master checks its sync period against these figures, the simulated bus uses them to
// time frames; both share this header so they cannot disagree. Pure functions, integers only.
#pragma once

#include "tendril/canopen/frame.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {
namespace bit_time {

// Interframe space (intermission) after every frame (bits), included in the counts below.
constexpr u16 k_interframe_bits = 3;
// Bits of a standard frame besides its data and the interframe space.
constexpr u16 k_frame_overhead_bits = 44;
// Bits from SOF to the end of the CRC besides the data: the span bit stuffing applies to.
constexpr u16 k_stuffed_overhead_bits = 34;

// Bit times of a standard data frame with `dlc` data bytes (dlc above 8 is taken as 8),
// without stuff bits, interframe space included: 47 + 8 dlc.
constexpr u16 frame_bits(u8 dlc) {
  return static_cast<u16>(k_frame_overhead_bits + 8u * (dlc > k_max_dlc ? k_max_dlc : dlc) +
                          k_interframe_bits);
}

// The most stuff bits a standard frame with `dlc` data bytes can need: floor((33 + 8 dlc) / 4).
constexpr u16 max_stuff_bits(u8 dlc) {
  return static_cast<u16>((k_stuffed_overhead_bits + 8u * (dlc > k_max_dlc ? k_max_dlc : dlc) -
                           1u) / 4u);
}

// Bit times of a standard data frame with `dlc` data bytes at worst (every stuff bit).
constexpr u16 worst_frame_bits(u8 dlc) {
  return static_cast<u16>(frame_bits(dlc) + max_stuff_bits(dlc));
}

// Bit times `f` occupies: nominal, or at worst with `worst`. A remote frame carries no data.
constexpr u16 frame_bits(const Frame& f, bool worst) {
  return worst ? worst_frame_bits(f.rtr ? 0 : f.dlc) : frame_bits(f.rtr ? 0 : f.dlc);
}

// Microseconds that `bits` bit times take at `bitrate` bit/s, rounded up; 0 for a zero bitrate.
constexpr u32 bits_to_us(u32 bits, u32 bitrate) {
  return bitrate == 0 ? 0
                      : static_cast<u32>((static_cast<u64>(bits) * 1000000u + bitrate - 1u) /
                                         bitrate);
}

namespace lingxtend {

// Bit times of one sync cycle of `drives` drives: an RPDO1 and an RPDO2 to each, one SYNC,
// then a TPDO1 and a TPDO2 from each. Nominal, or at worst with `worst`.
constexpr u32 cycle_bits(u8 drives, bool worst) {
  return static_cast<u32>(drives) *
             (worst ? worst_frame_bits(pdo::k_rpdo1_dlc) + worst_frame_bits(pdo::k_rpdo2_dlc) +
                          worst_frame_bits(pdo::k_tpdo1_dlc) + worst_frame_bits(pdo::k_tpdo2_dlc)
                    : frame_bits(pdo::k_rpdo1_dlc) + frame_bits(pdo::k_rpdo2_dlc) +
                          frame_bits(pdo::k_tpdo1_dlc) + frame_bits(pdo::k_tpdo2_dlc)) +
         (worst ? worst_frame_bits(0) : frame_bits(0));
}

// Bit times per second the heartbeats of `drives` drives (one 1-byte frame every
// lingxtend_bus::k_heartbeat_ms each) and the master's (every k_master_heartbeat_ms) take,
// nominal or at worst, rounded up.
constexpr u32 heartbeat_bits_per_s(u8 drives, bool worst) {
  return static_cast<u32>((static_cast<u32>(drives) * (worst ? worst_frame_bits(1) : frame_bits(1)) *
                               1000u +
                           lingxtend_bus::k_heartbeat_ms - 1u) /
                          lingxtend_bus::k_heartbeat_ms) +
         static_cast<u32>(((worst ? worst_frame_bits(1) : frame_bits(1)) * 1000u +
                           lingxtend_bus::k_master_heartbeat_ms - 1u) /
                          lingxtend_bus::k_master_heartbeat_ms);
}

// Bus load in per mille of a cycle of `drives` drives every `period_us` at `bitrate` bit/s,
// heartbeats included, nominal or at worst (rounded up). 1000 and more: the bus cannot carry it.
constexpr u32 load_per_mille(u8 drives, u32 period_us, u32 bitrate, bool worst) {
  return (period_us == 0 || bitrate == 0)
             ? 0xFFFFFFFFul
             : static_cast<u32>(
                   (static_cast<u64>(cycle_bits(drives, worst)) * 1000000000ull / period_us +
                    static_cast<u64>(heartbeat_bits_per_s(drives, worst)) * 1000u + bitrate -
                    1u) /
                   bitrate);
}

// The shortest sync period (us) at which a cycle of `drives` drives, heartbeats included, loads
// a `bitrate` bus at worst to no more than `max_per_mille`: cycle / (max load - heartbeat
// load), rounded up. 0xFFFFFFFF when the heartbeats alone exceed the limit.
constexpr u32 min_sync_period_us(u8 drives, u32 bitrate, u16 max_per_mille) {
  return (static_cast<u64>(heartbeat_bits_per_s(drives, true)) * 1000u >=
          static_cast<u64>(bitrate) * max_per_mille)
             ? 0xFFFFFFFFul
             : static_cast<u32>(
                   (static_cast<u64>(cycle_bits(drives, true)) * 1000000u * 1000u +
                    (static_cast<u64>(bitrate) * max_per_mille -
                     static_cast<u64>(heartbeat_bits_per_s(drives, true)) * 1000u) -
                    1u) /
                   (static_cast<u64>(bitrate) * max_per_mille -
                    static_cast<u64>(heartbeat_bits_per_s(drives, true)) * 1000u));
}

// The bus load the master keeps under (per mille): room left for SDO, EMCY and retransmissions.
constexpr u16 k_max_load_per_mille = 700;
// The sync period the LingXtend bus runs at on 1 Mbit/s (us): the next whole millisecond above
// min_sync_period_us(6, 1000000, 700) = 4327 us.
constexpr u32 k_sync_period_us = 5000;

}  // namespace lingxtend
}  // namespace bit_time
}  // namespace canopen
}  // namespace tendril
