// Fixed-width integer types for the portable core.
//
// The core builds with avr-g++ 5.4 (no C++ standard library) and with the host compiler, so it
// cannot include <cstdint>. GCC and Clang both predefine the underlying types as macros; this is
// the only place the core spells them.
#pragma once

namespace tendril {

using i8 = __INT8_TYPE__;
using u8 = __UINT8_TYPE__;
using i16 = __INT16_TYPE__;
using u16 = __UINT16_TYPE__;
using i32 = __INT32_TYPE__;
using u32 = __UINT32_TYPE__;
using i64 = __INT64_TYPE__;
using u64 = __UINT64_TYPE__;
using usize = __SIZE_TYPE__;

}  // namespace tendril
