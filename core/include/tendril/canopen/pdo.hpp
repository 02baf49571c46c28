// The four process-data objects of the LingXtend servo bus, packed and unpacked exactly as
// lingxtend_bus.hpp lays them out, and the communication and mapping parameters that configure
// a drive to that layout (CiA 301 objects 0x1400/0x1600, 0x1800/0x1A00).
//
// Decoders check the COB-ID's function, that the frame is a standard data frame, and that its
// length is exactly the mapped length (7, 6, 7, 7 bytes). CiA 301 lets a device use the first
// bytes of a longer PDO; Tendril's drives never send one, so a longer or shorter frame is
// reported as MalformedFrame rather than partly read.
#pragma once

#include "tendril/canopen/bytes.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/frame.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace canopen {
namespace pdo {

// RPDO1, master -> drive: controlword 0x6040, modes of operation 0x6060, target position
// 0x607A (counts).
struct Rpdo1 {
  u16 controlword;
  i8 mode;
  i32 target_position;
};

// RPDO2, master -> drive: target velocity 0x60FF (counts/s), target torque 0x6071 (per mille
// of the rated torque 0x6076).
struct Rpdo2 {
  i32 target_velocity;
  i16 target_torque;
};

// TPDO1, drive -> master: statusword 0x6041, modes of operation display 0x6061, position
// actual value 0x6064 (counts).
struct Tpdo1 {
  u16 statusword;
  i8 mode_display;
  i32 position_actual;
};

// TPDO2, drive -> master: velocity actual value 0x606C (counts/s), current actual value 0x6078
// (per mille of the rated current 0x6075), error register 0x1001.
struct Tpdo2 {
  i32 velocity_actual;
  i16 current_actual;
  u8 error_register;
};

// Mapped lengths (bytes).
constexpr u8 k_rpdo1_dlc = 7;
constexpr u8 k_rpdo2_dlc = 6;
constexpr u8 k_tpdo1_dlc = 7;
constexpr u8 k_tpdo2_dlc = 7;

namespace detail {
inline bool is_pdo(const Frame& f, u16 base, u8 dlc) {
  return !f.extended && !f.rtr && f.id <= k_max_std_id && function_of(f.id) == base &&
         node_of(f.id) != 0 && f.dlc == dlc;
}
}  // namespace detail

// RPDO1 of `node` (COB-ID 0x200+node, 7 bytes).
inline Frame encode(u8 node, const Rpdo1& p) {
  Frame f = blank_frame(cob_id(k_cob_rpdo1, node), k_rpdo1_dlc);
  put_le(&f.data[0], p.controlword, 2);
  f.data[2] = static_cast<u8>(p.mode);
  put_le(&f.data[3], static_cast<u32>(p.target_position), 4);
  return f;
}

// RPDO2 of `node` (COB-ID 0x300+node, 6 bytes).
inline Frame encode(u8 node, const Rpdo2& p) {
  Frame f = blank_frame(cob_id(k_cob_rpdo2, node), k_rpdo2_dlc);
  put_le(&f.data[0], static_cast<u32>(p.target_velocity), 4);
  put_le(&f.data[4], static_cast<u16>(p.target_torque), 2);
  return f;
}

// TPDO1 of `node` (COB-ID 0x180+node, 7 bytes).
inline Frame encode(u8 node, const Tpdo1& p) {
  Frame f = blank_frame(cob_id(k_cob_tpdo1, node), k_tpdo1_dlc);
  put_le(&f.data[0], p.statusword, 2);
  f.data[2] = static_cast<u8>(p.mode_display);
  put_le(&f.data[3], static_cast<u32>(p.position_actual), 4);
  return f;
}

// TPDO2 of `node` (COB-ID 0x280+node, 7 bytes).
inline Frame encode(u8 node, const Tpdo2& p) {
  Frame f = blank_frame(cob_id(k_cob_tpdo2, node), k_tpdo2_dlc);
  put_le(&f.data[0], static_cast<u32>(p.velocity_actual), 4);
  put_le(&f.data[4], static_cast<u16>(p.current_actual), 2);
  f.data[6] = p.error_register;
  return f;
}

// Decodes an RPDO1. MalformedFrame unless the frame is a standard data frame on 0x201..0x27F
// of exactly 7 bytes; `p` is untouched then.
inline Status decode(const Frame& f, Rpdo1& p) {
  if (!detail::is_pdo(f, k_cob_rpdo1, k_rpdo1_dlc)) return Status::MalformedFrame;
  p.controlword = get_u16(&f.data[0]);
  p.mode = static_cast<i8>(f.data[2]);
  p.target_position = get_i32(&f.data[3]);
  return Status::Ok;
}

// Decodes an RPDO2. MalformedFrame unless a standard data frame on 0x301..0x37F of exactly
// 6 bytes; `p` is untouched then.
inline Status decode(const Frame& f, Rpdo2& p) {
  if (!detail::is_pdo(f, k_cob_rpdo2, k_rpdo2_dlc)) return Status::MalformedFrame;
  p.target_velocity = get_i32(&f.data[0]);
  p.target_torque = get_i16(&f.data[4]);
  return Status::Ok;
}

// Decodes a TPDO1. MalformedFrame unless a standard data frame on 0x181..0x1FF of exactly
// 7 bytes; `p` is untouched then.
inline Status decode(const Frame& f, Tpdo1& p) {
  if (!detail::is_pdo(f, k_cob_tpdo1, k_tpdo1_dlc)) return Status::MalformedFrame;
  p.statusword = get_u16(&f.data[0]);
  p.mode_display = static_cast<i8>(f.data[2]);
  p.position_actual = get_i32(&f.data[3]);
  return Status::Ok;
}

// Decodes a TPDO2. MalformedFrame unless a standard data frame on 0x281..0x2FF of exactly
// 7 bytes; `p` is untouched then.
inline Status decode(const Frame& f, Tpdo2& p) {
  if (!detail::is_pdo(f, k_cob_tpdo2, k_tpdo2_dlc)) return Status::MalformedFrame;
  p.velocity_actual = get_i32(&f.data[0]);
  p.current_actual = get_i16(&f.data[4]);
  p.error_register = f.data[6];
  return Status::Ok;
}

// ---- Configuration: the objects the master writes at bring-up --------------------------------

// A mapping entry of a PDO mapping object: index << 16 | subindex << 8 | length in bits.
constexpr u32 mapping_entry(u16 index, u8 subindex, u8 bits) {
  return (static_cast<u32>(index) << 16) | (static_cast<u32>(subindex) << 8) | bits;
}

// Bit 31 of a PDO COB-ID (communication parameter subindex 1): the PDO does not exist / is
// disabled. Mapping may only change while it is set (CiA 301 7.5.2.35).
constexpr u32 k_pdo_disabled = 0x80000000ul;

// Transmission type 1: a TPDO is sent on every SYNC; an RPDO received is applied on the next
// SYNC.
constexpr u8 k_transmission_sync = 1;

// Which of the four PDOs.
enum class Which : u8 { Rpdo1 = 0, Rpdo2 = 1, Tpdo1 = 2, Tpdo2 = 3 };
constexpr u8 k_pdo_count = 4;

// How one PDO is configured: its communication and mapping objects, its COB-ID base, its
// transmission type and its mapped objects.
struct Config {
  u16 comm_index;   // 0x1400.. (RPDO) or 0x1800.. (TPDO): sub 1 COB-ID, sub 2 transmission type
  u16 map_index;    // 0x1600.. or 0x1A00..: sub 0 count, sub 1..n entries
  u16 cob_base;     // COB-ID without the node id
  u8 transmission;  // transmission type (sub 2)
  u8 entries;       // mapped objects
  u32 map[3];       // mapping entries (mapping_entry())
  u8 dlc;           // mapped length (bytes)
};

// The configuration of PDO `w`, per lingxtend_bus.hpp.
constexpr Config config(Which w) {
  return w == Which::Rpdo1
             ? Config{0x1400, 0x1600, k_cob_rpdo1, k_transmission_sync, 3,
                      {mapping_entry(0x6040, 0, 16), mapping_entry(0x6060, 0, 8),
                       mapping_entry(0x607A, 0, 32)},
                      k_rpdo1_dlc}
         : w == Which::Rpdo2
             ? Config{0x1401, 0x1601, k_cob_rpdo2, k_transmission_sync, 2,
                      {mapping_entry(0x60FF, 0, 32), mapping_entry(0x6071, 0, 16), 0},
                      k_rpdo2_dlc}
         : w == Which::Tpdo1
             ? Config{0x1800, 0x1A00, k_cob_tpdo1, k_transmission_sync, 3,
                      {mapping_entry(0x6041, 0, 16), mapping_entry(0x6061, 0, 8),
                       mapping_entry(0x6064, 0, 32)},
                      k_tpdo1_dlc}
             : Config{0x1801, 0x1A01, k_cob_tpdo2, k_transmission_sync, 3,
                      {mapping_entry(0x606C, 0, 32), mapping_entry(0x6078, 0, 16),
                       mapping_entry(0x1001, 0, 8)},
                      k_tpdo2_dlc};
}

// Total mapped length of a configuration in bytes (the sum of its entries' bit lengths / 8).
constexpr u8 mapped_bytes(const Config& c) {
  return static_cast<u8>(((c.entries > 0 ? (c.map[0] & 0xFF) : 0) +
                          (c.entries > 1 ? (c.map[1] & 0xFF) : 0) +
                          (c.entries > 2 ? (c.map[2] & 0xFF) : 0)) /
                         8);
}

}  // namespace pdo
}  // namespace canopen
}  // namespace tendril
