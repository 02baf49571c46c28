// One classic CAN 2.0 data frame, as every transport (SLCAN, SocketCAN, the simulated bus)
// carries it.
//
// Only what CANopen uses: 11-bit identifiers, 0..8 data bytes, remote frames for completeness.
// A plain struct with no behaviour, so the codec (canopen/*.hpp), the host transports and the
// simulated drives agree on one shape.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {

// Largest classic CAN payload (bytes).
constexpr u8 k_max_dlc = 8;
// Largest 11-bit identifier.
constexpr u16 k_max_std_id = 0x7FF;

struct Frame {
  u32 id;         // 11-bit (standard) or 29-bit (extended) identifier
  u8 dlc;         // data length 0..8
  bool extended;  // 29-bit identifier (CANopen uses 11-bit; accepted and ignored)
  bool rtr;       // remote transmission request (no data)
  u8 data[k_max_dlc];
};

}  // namespace canopen
}  // namespace tendril
