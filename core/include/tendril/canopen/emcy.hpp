// Emergency messages (CiA 301 7.2.7): a drive sends one when an error occurs and one with error
// code 0x0000 when its errors are cleared.
//
//   EMCY 0x080+n  dlc 8  [0..1] error code (LE)  [2] error register 0x1001  [3..7] manufacturer
//
// The error code's high byte is its class (CiA 301 table 21, CiA 402 adds drive codes):
// 0x1000 generic, 0x2xxx current, 0x3xxx voltage, 0x4xxx temperature, 0x5xxx device hardware,
// 0x6xxx software, 0x7xxx additional modules (motor, sensors), 0x8xxx monitoring and
// communication (0x8611 following error), 0x9xxx external, 0xFFxx device specific.
#pragma once

#include "tendril/canopen/bytes.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/frame.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace canopen {
namespace emcy {

// A few error codes that servo drives commonly send.
constexpr u16 k_no_error = 0x0000;          // error reset
constexpr u16 k_generic = 0x1000;
constexpr u16 k_overcurrent = 0x2310;       // continuous over-current
constexpr u16 k_short_circuit = 0x2320;     // short circuit / earth leakage at the output
constexpr u16 k_overvoltage = 0x3210;       // DC link over-voltage
constexpr u16 k_undervoltage = 0x3220;      // DC link under-voltage
constexpr u16 k_drive_overtemp = 0x4310;    // drive temperature
constexpr u16 k_device_overtemp = 0x4210;   // excess temperature of the device
constexpr u16 k_encoder = 0x7305;           // incremental sensor 1 fault
constexpr u16 k_can_overrun = 0x8110;       // CAN overrun (objects lost)
constexpr u16 k_can_passive = 0x8120;       // CAN in error passive mode
constexpr u16 k_heartbeat_error = 0x8130;   // life guard or heartbeat error
constexpr u16 k_bus_off_recovered = 0x8140; // recovered from bus off
constexpr u16 k_pdo_length = 0x8210;        // PDO not processed due to length error
constexpr u16 k_pdo_length_exceeded = 0x8220;
constexpr u16 k_following_error = 0x8611;   // position following error
constexpr u16 k_device_specific = 0xFF00;

// Error register 0x1001 bits.
constexpr u8 k_er_generic = 1u << 0;
constexpr u8 k_er_current = 1u << 1;
constexpr u8 k_er_voltage = 1u << 2;
constexpr u8 k_er_temperature = 1u << 3;
constexpr u8 k_er_communication = 1u << 4;
constexpr u8 k_er_profile = 1u << 5;
constexpr u8 k_er_manufacturer = 1u << 7;

// A decoded emergency message.
struct Message {
  u8 node;
  u16 error_code;
  u8 error_register;
  u8 manufacturer[5];
};

// The EMCY frame of `node` with `code`, `error_register` and five manufacturer bytes (zero when
// `manufacturer` is null).
inline Frame encode(u8 node, u16 code, u8 error_register, const u8* manufacturer = nullptr) {
  Frame f = blank_frame(cob_id(k_cob_emcy, node), 8);
  put_le(&f.data[0], code, 2);
  f.data[2] = error_register;
  for (u8 i = 0; i < 5; ++i) f.data[3 + i] = manufacturer ? manufacturer[i] : 0;
  return f;
}

// Decodes an EMCY. MalformedFrame unless a standard data frame on 0x081..0x0FF of exactly
// 8 bytes (the length CiA 301 fixes); `m` is untouched then.
inline Status decode(const Frame& f, Message& m) {
  if (f.extended || f.rtr || service_of(f.id) != Service::Emcy || f.dlc != 8)
    return Status::MalformedFrame;
  m.node = node_of(f.id);
  m.error_code = get_u16(&f.data[0]);
  m.error_register = f.data[2];
  for (u8 i = 0; i < 5; ++i) m.manufacturer[i] = f.data[3 + i];
  return Status::Ok;
}

// True when the message clears the drive's errors (error code 0x0000).
constexpr bool is_reset(const Message& m) { return m.error_code == k_no_error; }

// A short description of an error code: the exact meaning for the codes above, else its
// class ("current", "voltage", ...).
constexpr const char* code_text(u16 code) {
  return code == 0x0000   ? "no error"
         : code == 0x2310 ? "continuous over-current"
         : code == 0x2320 ? "short circuit at the output"
         : code == 0x3210 ? "DC link over-voltage"
         : code == 0x3220 ? "DC link under-voltage"
         : code == 0x4310 ? "drive over-temperature"
         : code == 0x4210 ? "device over-temperature"
         : code == 0x7305 ? "encoder fault"
         : code == 0x8110 ? "CAN overrun, frames lost"
         : code == 0x8120 ? "CAN error passive"
         : code == 0x8130 ? "heartbeat or life guard error"
         : code == 0x8140 ? "recovered from bus off"
         : code == 0x8210 ? "PDO not processed: length error"
         : code == 0x8220 ? "PDO length exceeded"
         : code == 0x8611 ? "following error"
         : (code >> 12) == 0x1 ? "generic error"
         : (code >> 12) == 0x2 ? "current error"
         : (code >> 12) == 0x3 ? "voltage error"
         : (code >> 12) == 0x4 ? "temperature error"
         : (code >> 12) == 0x5 ? "device hardware error"
         : (code >> 12) == 0x6 ? "device software error"
         : (code >> 12) == 0x7 ? "additional modules error"
         : (code >> 12) == 0x8 ? "monitoring error"
         : (code >> 12) == 0x9 ? "external error"
         : (code >> 8) == 0xF0 ? "additional functions error"
         : (code >> 8) == 0xFF ? "device specific error"
                               : "unknown error code";
}

}  // namespace emcy
}  // namespace canopen
}  // namespace tendril
