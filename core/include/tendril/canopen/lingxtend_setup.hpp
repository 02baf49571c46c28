// The object writes that configure one LingXtend drive at bring-up, in order: the four PDOs of
// lingxtend_bus.hpp (each disabled, its transmission type set, its mapping cleared, written and
// counted, then enabled, as CiA 301 requires), the heartbeat producer time, the consumer
// heartbeat of the master (time `comm_loss_ms`) with the reaction to its loss, the quick stop
// option code and the mode of operation. The master sends them as expedited SDO downloads; a
// simulated drive accepts exactly these (and may check them against pdo::config()).
#pragma once

#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/objects.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {
namespace lingxtend_bus {

// One object write.
struct SdoWrite {
  u16 index;
  u8 subindex;
  u32 value;
  u8 size;  // bytes, 1..4
};

// Writes per PDO: COB-ID disabled, transmission type, mapping count 0, the entries, the count,
// COB-ID enabled.
constexpr u8 pdo_setup_writes(const pdo::Config& c) { return static_cast<u8>(5 + c.entries); }

// Writes per drive: the four PDOs (8 + 7 + 8 + 8) and five objects.
constexpr u8 k_setup_writes = 36;

// Write number `step` (0 .. k_setup_writes-1) of the bring-up of node `node`. A step past the
// end gives the last write again.
inline SdoWrite setup_write(u8 node, u8 step, u16 comm_loss_ms = k_comm_loss_ms) {
  for (u8 w = 0; w < pdo::k_pdo_count; ++w) {
    const pdo::Config c = pdo::config(static_cast<pdo::Which>(w));
    const u8 n = pdo_setup_writes(c);
    if (step < n) {
      const u32 cob = static_cast<u32>(c.cob_base) + node;
      if (step == 0) return SdoWrite{c.comm_index, 1, cob | pdo::k_pdo_disabled, 4};
      if (step == 1) return SdoWrite{c.comm_index, 2, c.transmission, 1};
      if (step == 2) return SdoWrite{c.map_index, 0, 0, 1};
      if (step < 3 + c.entries) {
        return SdoWrite{c.map_index, static_cast<u8>(step - 2), c.map[step - 3], 4};
      }
      if (step == 3 + c.entries) return SdoWrite{c.map_index, 0, c.entries, 1};
      return SdoWrite{c.comm_index, 1, cob, 4};
    }
    step = static_cast<u8>(step - n);
  }
  if (step == 0) return SdoWrite{od::k_heartbeat_producer, 0, k_heartbeat_ms, 2};
  if (step == 1) {
    return SdoWrite{od::k_heartbeat_consumer, 1,
                    static_cast<u32>(k_master_node) << 16 | comm_loss_ms, 4};
  }
  if (step == 2) {
    return SdoWrite{od::k_abort_connection, 0,
                    static_cast<u16>(cia402::k_abort_connection_fault), 2};
  }
  if (step == 3) {
    return SdoWrite{od::k_quick_stop_option, 0,
                    static_cast<u16>(cia402::k_quick_stop_option), 2};
  }
  return SdoWrite{od::k_modes_of_operation, 0,
                  static_cast<u8>(cia402::Mode::CyclicSyncPosition), 1};
}

}  // namespace lingxtend_bus
}  // namespace canopen
}  // namespace tendril
