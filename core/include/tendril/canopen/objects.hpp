// The object dictionary entries Tendril reads or writes on a servo drive (CiA 301 communication
// objects, CiA 402 drive-profile objects), with a name for each in messages.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {
namespace od {

// CiA 301 communication profile.
constexpr u16 k_device_type = 0x1000;        // u32
constexpr u16 k_error_register = 0x1001;     // u8
constexpr u16 k_heartbeat_consumer = 0x1016; // array of u32: node << 16 | time (ms); 0 = off
constexpr u16 k_heartbeat_producer = 0x1017; // u16, ms; 0 = off
constexpr u16 k_identity = 0x1018;           // record: 1 vendor, 2 product, 3 revision, 4 serial
constexpr u16 k_rpdo_comm = 0x1400;          // + PDO number - 1
constexpr u16 k_rpdo_map = 0x1600;
constexpr u16 k_tpdo_comm = 0x1800;
constexpr u16 k_tpdo_map = 0x1A00;

// CiA 402 drive profile.
constexpr u16 k_abort_connection = 0x6007;      // i16, reaction to a communication loss
constexpr u16 k_error_code = 0x603F;            // u16, last error (as in EMCY)
constexpr u16 k_controlword = 0x6040;           // u16
constexpr u16 k_statusword = 0x6041;            // u16
constexpr u16 k_quick_stop_option = 0x605A;     // i16
constexpr u16 k_modes_of_operation = 0x6060;    // i8
constexpr u16 k_modes_display = 0x6061;         // i8
constexpr u16 k_position_actual = 0x6064;       // i32, counts
constexpr u16 k_velocity_actual = 0x606C;       // i32, counts/s
constexpr u16 k_target_torque = 0x6071;         // i16, per mille of 0x6076
constexpr u16 k_rated_current = 0x6075;         // u32, mA
constexpr u16 k_rated_torque = 0x6076;          // u32, mN m
constexpr u16 k_torque_actual = 0x6077;         // i16, per mille of 0x6076
constexpr u16 k_current_actual = 0x6078;        // i16, per mille of 0x6075
constexpr u16 k_target_position = 0x607A;       // i32, counts
constexpr u16 k_target_velocity = 0x60FF;       // i32, counts/s
constexpr u16 k_supported_modes = 0x6502;       // u32

// A short name of an object for messages ("TPDO1 mapping", "heartbeat producer time"), or
// "object" for one not listed.
constexpr const char* object_name(u16 index) {
  return index == 0x1000   ? "device type"
         : index == 0x1001 ? "error register"
         : index == 0x1016 ? "consumer heartbeat time"
         : index == 0x1017 ? "heartbeat producer time"
         : index == 0x1018 ? "identity"
         : index == 0x1400 ? "RPDO1 communication"
         : index == 0x1401 ? "RPDO2 communication"
         : index == 0x1600 ? "RPDO1 mapping"
         : index == 0x1601 ? "RPDO2 mapping"
         : index == 0x1800 ? "TPDO1 communication"
         : index == 0x1801 ? "TPDO2 communication"
         : index == 0x1A00 ? "TPDO1 mapping"
         : index == 0x1A01 ? "TPDO2 mapping"
         : index == 0x6007 ? "abort connection option code"
         : index == 0x603F ? "error code"
         : index == 0x6040 ? "controlword"
         : index == 0x6041 ? "statusword"
         : index == 0x605A ? "quick stop option code"
         : index == 0x6060 ? "modes of operation"
         : index == 0x6061 ? "modes of operation display"
         : index == 0x6064 ? "position actual value"
         : index == 0x606C ? "velocity actual value"
         : index == 0x6071 ? "target torque"
         : index == 0x6075 ? "motor rated current"
         : index == 0x6076 ? "motor rated torque"
         : index == 0x6077 ? "torque actual value"
         : index == 0x6078 ? "current actual value"
         : index == 0x607A ? "target position"
         : index == 0x60FF ? "target velocity"
         : index == 0x6502 ? "supported drive modes"
                           : "object";
}

}  // namespace od
}  // namespace canopen
}  // namespace tendril
