// The parameters as a stored byte image: the same bytes in the Mega's EEPROM and in the
// simulator's memory.
//
// Layout (little-endian, independent of the scalar type the controller runs in):
//
//   offset  size  field
//   0       2     magic 'T' 'W'
//   2       1     layout version (k_param_version)
//   3       1     number of values (k_param_count)
//   4       4 n   the values in table order, IEEE-754 binary32 (float on both targets)
//   4 + 4n  2     CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) of bytes 0 .. 4n + 3
//
// Loading tells apart storage that holds nothing (the HAL cannot read it, or it is erased to
// all 0xFF or all 0x00: a first start, no alarm), an image of another layout version
// (ParamsVersion: the magic and a version byte other than ours and other than the erased
// 0xFF) and an image that fails its magic, CRC or ranges or stops before its version byte
// (ParamsCorrupt). In the last two cases the defaults are loaded and the controller latches
// the alarm.
#pragma once

#include "tendril/controller/params.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

// Bump whenever the table's order, count or meaning changes.
constexpr u8 k_param_version = 1;
constexpr u8 k_param_magic0 = 'T';
constexpr u8 k_param_magic1 = 'W';
constexpr usize k_param_image_size = 4 + 4 * k_param_count + 2;
// An erased EEPROM byte; never a layout version.
constexpr u8 k_param_erased_version = 0xFF;

// CRC-16/CCITT-FALSE of n bytes; "123456789" gives 0x29B1.
inline u16 crc16_ccitt(const u8* data, usize n, u16 crc = 0xFFFF) {
  for (usize i = 0; i < n; ++i) {
    crc = static_cast<u16>(crc ^ (static_cast<u16>(data[i]) << 8));
    for (int b = 0; b < 8; ++b) {
      crc =
          (crc & 0x8000) != 0 ? static_cast<u16>((crc << 1) ^ 0x1021) : static_cast<u16>(crc << 1);
    }
  }
  return crc;
}

namespace detail {

inline void put_u32(u8* p, u32 x) {
  p[0] = static_cast<u8>(x);
  p[1] = static_cast<u8>(x >> 8);
  p[2] = static_cast<u8>(x >> 16);
  p[3] = static_cast<u8>(x >> 24);
}

inline u32 get_u32(const u8* p) {
  return static_cast<u32>(p[0]) | (static_cast<u32>(p[1]) << 8) | (static_cast<u32>(p[2]) << 16) |
         (static_cast<u32>(p[3]) << 24);
}

inline u32 float_bits(float f) {
  u32 u;
  __builtin_memcpy(&u, &f, 4);
  return u;
}

inline float bits_float(u32 u) {
  float f;
  __builtin_memcpy(&f, &u, 4);
  return f;
}

}  // namespace detail

// Writes the image of `p` to out (k_param_image_size bytes).
template <typename T>
inline void serialize_params(const Params<T>& p, u8 (&out)[k_param_image_size]) {
  out[0] = k_param_magic0;
  out[1] = k_param_magic1;
  out[2] = k_param_version;
  out[3] = static_cast<u8>(k_param_count);
  for (usize i = 0; i < k_param_count; ++i) {
    detail::put_u32(&out[4 + 4 * i], detail::float_bits(static_cast<float>(p.v[i])));
  }
  const u16 crc = crc16_ccitt(out, k_param_image_size - 2);
  out[k_param_image_size - 2] = static_cast<u8>(crc);
  out[k_param_image_size - 1] = static_cast<u8>(crc >> 8);
}

enum class LoadOutcome : u8 {
  Loaded = 0,   // the stored image was valid
  Empty = 1,    // nothing stored (unreadable or erased): defaults, no alarm
  Version = 2,  // another layout version (not ours, not 0xFF): defaults, ParamsVersion
  Corrupt = 3,  // bad magic, erased version byte, CRC or value: defaults, ParamsCorrupt
};

template <typename T>
struct LoadResult {
  LoadOutcome outcome;
  u8 stored_version;  // for Version
  u16 index;          // for a value out of range: its index (0-based), else k_param_count
};

// Parses an image read from storage (`readable` false: the HAL could not read it). On
// anything but Loaded, `out` holds the defaults.
template <typename T>
inline LoadResult<T> parse_params(const u8 (&img)[k_param_image_size], bool readable,
                                  const worm3dof::Model<T>& m, Params<T>& out) {
  out = default_params(m);
  LoadResult<T> r{LoadOutcome::Empty, 0, static_cast<u16>(k_param_count)};
  if (!readable) return r;
  bool all_ff = true, all_00 = true;
  for (usize i = 0; i < k_param_image_size; ++i) {
    all_ff = all_ff && img[i] == 0xFF;
    all_00 = all_00 && img[i] == 0x00;
  }
  if (all_ff || all_00) return r;
  if (img[0] != k_param_magic0 || img[1] != k_param_magic1) {
    r.outcome = LoadOutcome::Corrupt;
    return r;
  }
  // The version byte still erased: the header was never written whole (an image cut short,
  // or a write interrupted after the magic), so no layout wrote it: corrupt, not a version.
  if (img[2] == k_param_erased_version) {
    r.outcome = LoadOutcome::Corrupt;
    return r;
  }
  if (img[2] != k_param_version) {
    r.outcome = LoadOutcome::Version;
    r.stored_version = img[2];
    return r;
  }
  const u16 crc = static_cast<u16>(img[k_param_image_size - 2] |
                                   (static_cast<u16>(img[k_param_image_size - 1]) << 8));
  if (img[3] != k_param_count || crc != crc16_ccitt(img, k_param_image_size - 2)) {
    r.outcome = LoadOutcome::Corrupt;
    return r;
  }
  Params<T> p = default_params(m);
  for (usize i = 0; i < k_param_count; ++i) {
    const T v = static_cast<T>(detail::bits_float(detail::get_u32(&img[4 + 4 * i])));
    p.v[i] = v;
  }
  // Every value in its range, checked against the loaded neighbours (soft-limit pairs).
  for (usize i = 0; i < k_param_count; ++i) {
    const ParamId id = static_cast<ParamId>(i);
    if (!check_param(id, p.v[i], p, m).ok) {
      r.outcome = LoadOutcome::Corrupt;
      r.index = static_cast<u16>(i);
      return r;
    }
    p.v[i] = clamp_param(id, p.v[i], m);
  }
  out = p;
  r.outcome = LoadOutcome::Loaded;
  return r;
}

// Stores `p` through the HAL; false if the write failed.
template <typename T, typename Hal>
inline bool store_params(Hal& hal, const Params<T>& p) {
  u8 img[k_param_image_size];
  serialize_params(p, img);
  return hal.store_params(img, k_param_image_size);
}

// Loads the parameters through the HAL into `out` (defaults unless Loaded).
template <typename T, typename Hal>
inline LoadResult<T> load_params(Hal& hal, const worm3dof::Model<T>& m, Params<T>& out) {
  u8 img[k_param_image_size];
  for (usize i = 0; i < k_param_image_size; ++i) img[i] = 0xFF;
  const bool readable = hal.load_params(img, k_param_image_size);
  return parse_params(img, readable, m, out);
}

}  // namespace controller
}  // namespace tendril
