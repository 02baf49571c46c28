// CANopen identifiers (CiA 301 predefined connection set): an 11-bit COB-ID is a 4-bit function
// code and a 7-bit node id, so every service of node n has a fixed identifier.
//
//   NMT 0x000 · SYNC 0x080 · EMCY 0x080+n · TPDO1 0x180+n · RPDO1 0x200+n · TPDO2 0x280+n
//   RPDO2 0x300+n · (TPDO3/RPDO3/TPDO4/RPDO4 0x380..0x500+n) · SDO server->client 0x580+n
//   SDO client->server 0x600+n · heartbeat / boot-up 0x700+n
//
// "T" and "R" are from the drive's side: the drive transmits TPDOs and receives RPDOs.
#pragma once

#include "tendril/canopen/frame.hpp"
#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {

// Base identifiers of the services (add the node id where the service has one).
constexpr u16 k_cob_nmt = 0x000;
constexpr u16 k_cob_sync = 0x080;
constexpr u16 k_cob_emcy = 0x080;
constexpr u16 k_cob_time = 0x100;
constexpr u16 k_cob_tpdo1 = 0x180;
constexpr u16 k_cob_rpdo1 = 0x200;
constexpr u16 k_cob_tpdo2 = 0x280;
constexpr u16 k_cob_rpdo2 = 0x300;
constexpr u16 k_cob_tpdo3 = 0x380;
constexpr u16 k_cob_rpdo3 = 0x400;
constexpr u16 k_cob_tpdo4 = 0x480;
constexpr u16 k_cob_rpdo4 = 0x500;
constexpr u16 k_cob_sdo_tx = 0x580;  // SDO response, server (drive) -> client (master)
constexpr u16 k_cob_sdo_rx = 0x600;  // SDO request, client (master) -> server (drive)
constexpr u16 k_cob_heartbeat = 0x700;

// Highest CANopen node id.
constexpr u8 k_max_node = 127;

// What a COB-ID carries.
enum class Service : u8 {
  Nmt,
  Sync,
  Emcy,
  Time,
  Tpdo1,
  Rpdo1,
  Tpdo2,
  Rpdo2,
  Tpdo3,
  Rpdo3,
  Tpdo4,
  Rpdo4,
  SdoResponse,  // 0x580+n
  SdoRequest,   // 0x600+n
  Heartbeat,    // 0x700+n (boot-up too)
  Unknown,      // an identifier outside the predefined connection set
};

// The COB-ID of `base` for node `node` (1..127); the base alone for NMT, SYNC and TIME.
constexpr u16 cob_id(u16 base, u8 node) { return static_cast<u16>(base + (node & 0x7F)); }

// The node id in a COB-ID (its low 7 bits); 0 for NMT, SYNC and TIME.
constexpr u8 node_of(u32 id) { return static_cast<u8>(id & 0x7F); }

// The function-code part of a COB-ID (its high 4 bits, as a base identifier like 0x180).
constexpr u16 function_of(u32 id) { return static_cast<u16>(id & 0x780); }

// The service of an 11-bit identifier. Unknown for identifiers above 0x7FF, for node id 0 on a
// per-node service, and for function codes not in the predefined set (0x780..0x7FF, where LSS
// 0x7E4/0x7E5 lives: LSS is not used here).
constexpr Service service_of(u32 id) {
  return id > k_max_std_id ? Service::Unknown
         : id == k_cob_nmt  ? Service::Nmt
         : id == k_cob_sync ? Service::Sync
         : id == k_cob_time ? Service::Time
         : node_of(id) == 0 ? Service::Unknown
         : function_of(id) == k_cob_emcy      ? Service::Emcy
         : function_of(id) == k_cob_tpdo1     ? Service::Tpdo1
         : function_of(id) == k_cob_rpdo1     ? Service::Rpdo1
         : function_of(id) == k_cob_tpdo2     ? Service::Tpdo2
         : function_of(id) == k_cob_rpdo2     ? Service::Rpdo2
         : function_of(id) == k_cob_tpdo3     ? Service::Tpdo3
         : function_of(id) == k_cob_rpdo3     ? Service::Rpdo3
         : function_of(id) == k_cob_tpdo4     ? Service::Tpdo4
         : function_of(id) == k_cob_rpdo4     ? Service::Rpdo4
         : function_of(id) == k_cob_sdo_tx    ? Service::SdoResponse
         : function_of(id) == k_cob_sdo_rx    ? Service::SdoRequest
         : function_of(id) == k_cob_heartbeat ? Service::Heartbeat
                                              : Service::Unknown;
}

// The service of a frame: as service_of(id), but Unknown for extended (29-bit) frames, which
// CANopen does not use.
constexpr Service service_of(const Frame& f) {
  return f.extended ? Service::Unknown : service_of(f.id);
}

// Short lower-case name of a service for messages ("tpdo1", "sdo response").
constexpr const char* service_name(Service s) {
  return s == Service::Nmt           ? "nmt"
         : s == Service::Sync        ? "sync"
         : s == Service::Emcy        ? "emcy"
         : s == Service::Time        ? "time"
         : s == Service::Tpdo1       ? "tpdo1"
         : s == Service::Rpdo1       ? "rpdo1"
         : s == Service::Tpdo2       ? "tpdo2"
         : s == Service::Rpdo2       ? "rpdo2"
         : s == Service::Tpdo3       ? "tpdo3"
         : s == Service::Rpdo3       ? "rpdo3"
         : s == Service::Tpdo4       ? "tpdo4"
         : s == Service::Rpdo4       ? "rpdo4"
         : s == Service::SdoResponse ? "sdo response"
         : s == Service::SdoRequest  ? "sdo request"
         : s == Service::Heartbeat   ? "heartbeat"
                                     : "unknown";
}

}  // namespace canopen
}  // namespace tendril
