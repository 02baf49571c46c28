// Little-endian packing of the integers CANopen carries (CiA 301 sends every multi-byte value
// least significant byte first), shared by the SDO, PDO and EMCY codecs.
#pragma once

#include "tendril/canopen/frame.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {

// Writes the low `n` bytes (1..4) of `v` at `p`, least significant first.
inline void put_le(u8* p, u32 v, u8 n) {
  for (u8 i = 0; i < n; ++i) p[i] = static_cast<u8>(v >> (8u * i));
}

// Reads `n` bytes (1..4) at `p`, least significant first, zero-extended.
inline u32 get_le(const u8* p, u8 n) {
  u32 v = 0;
  for (u8 i = 0; i < n; ++i) v |= static_cast<u32>(p[i]) << (8u * i);
  return v;
}

// 16-bit little-endian value at `p`.
inline u16 get_u16(const u8* p) { return static_cast<u16>(get_le(p, 2)); }
// Signed 16-bit little-endian value at `p` (two's complement).
inline i16 get_i16(const u8* p) { return static_cast<i16>(get_u16(p)); }
// 32-bit little-endian value at `p`.
inline u32 get_u32(const u8* p) { return get_le(p, 4); }
// Signed 32-bit little-endian value at `p` (two's complement).
inline i32 get_i32(const u8* p) { return static_cast<i32>(get_u32(p)); }

// A frame with every field cleared: the starting point of every encoder.
inline Frame blank_frame(u32 id, u8 dlc) {
  Frame f{};
  f.id = id;
  f.dlc = dlc;
  f.extended = false;
  f.rtr = false;
  for (u8 i = 0; i < k_max_dlc; ++i) f.data[i] = 0;
  return f;
}

}  // namespace canopen
}  // namespace tendril
