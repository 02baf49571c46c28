// Expedited SDO transfers (CiA 301 7.2.4): reading and writing one object of up to 4 bytes.
//
// Every SDO frame is 8 bytes: [0] command specifier  [1..2] index (LE)  [3] subindex
// [4..7] data (LE) or abort code. The client (master) sends on 0x600+n, the server (drive)
// answers on 0x580+n.
//
//   download (write) request   0x23 / 0x27 / 0x2B / 0x2F  = 4 / 3 / 2 / 1 data bytes
//                              (0x22: expedited, size not indicated, taken as 4)
//   download response          0x60
//   upload (read) request      0x40
//   upload response            0x43 / 0x47 / 0x4B / 0x4F  = 4 / 3 / 2 / 1 data bytes
//                              (0x42: expedited, size not indicated, taken as 4)
//   abort                      0x80, [4..7] abort code (either direction)
//
// Segmented and block transfers are not used by Tendril: a segmented upload response (0x41) or
// download request (0x21) decodes as MalformedFrame, so a drive that answers a read of a long
// object that way is reported rather than misread.
#pragma once

#include "tendril/canopen/bytes.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/frame.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace canopen {
namespace sdo {

// SDO abort codes (CiA 301 table 22).
enum class Abort : u32 {
  ToggleBit = 0x05030000,            // toggle bit not alternated
  Timeout = 0x05040000,              // SDO protocol timed out
  BadCommand = 0x05040001,           // client/server command specifier not valid or unknown
  OutOfMemory = 0x05040005,          // out of memory
  UnsupportedAccess = 0x06010000,    // unsupported access to an object
  WriteOnly = 0x06010001,            // attempt to read a write-only object
  ReadOnly = 0x06010002,             // attempt to write a read-only object
  NoObject = 0x06020000,             // object does not exist in the object dictionary
  NotMappable = 0x06040041,          // object cannot be mapped to the PDO
  PdoTooLong = 0x06040042,           // number and length of mapped objects exceed PDO length
  ParameterIncompatible = 0x06040043,  // general parameter incompatibility
  DeviceIncompatible = 0x06040047,   // general internal incompatibility in the device
  Hardware = 0x06060000,             // access failed due to a hardware error
  LengthMismatch = 0x06070010,       // data type does not match, length does not match
  TooLong = 0x06070012,              // data type does not match, length too high
  TooShort = 0x06070013,             // data type does not match, length too low
  NoSubindex = 0x06090011,           // subindex does not exist
  InvalidValue = 0x06090030,         // invalid value for parameter (download only)
  ValueTooHigh = 0x06090031,         // value of parameter written too high
  ValueTooLow = 0x06090032,          // value of parameter written too low
  MaxBelowMin = 0x06090036,          // maximum value is less than minimum value
  General = 0x08000000,              // general error
  CannotStore = 0x08000020,          // data cannot be transferred or stored to the application
  CannotStoreLocal = 0x08000021,     // ... because of local control
  CannotStoreState = 0x08000022,     // ... because of the present device state
  NoDictionary = 0x08000023,         // object dictionary not present or generation failed
};

// The standard sentence for an abort code, or "unknown abort code" for one not in CiA 301.
constexpr const char* abort_text(u32 code) {
  return code == 0x05030000   ? "toggle bit not alternated"
         : code == 0x05040000 ? "SDO protocol timed out"
         : code == 0x05040001 ? "command specifier not valid or unknown"
         : code == 0x05040005 ? "out of memory"
         : code == 0x06010000 ? "unsupported access to an object"
         : code == 0x06010001 ? "attempt to read a write-only object"
         : code == 0x06010002 ? "attempt to write a read-only object"
         : code == 0x06020000 ? "object does not exist in the object dictionary"
         : code == 0x06040041 ? "object cannot be mapped to the PDO"
         : code == 0x06040042 ? "mapped objects exceed the PDO length"
         : code == 0x06040043 ? "general parameter incompatibility"
         : code == 0x06040047 ? "general internal incompatibility in the device"
         : code == 0x06060000 ? "access failed due to a hardware error"
         : code == 0x06070010 ? "data type or length does not match"
         : code == 0x06070012 ? "data type does not match, length too high"
         : code == 0x06070013 ? "data type does not match, length too low"
         : code == 0x06090011 ? "subindex does not exist"
         : code == 0x06090030 ? "invalid value for parameter"
         : code == 0x06090031 ? "value of parameter written too high"
         : code == 0x06090032 ? "value of parameter written too low"
         : code == 0x06090036 ? "maximum value is less than minimum value"
         : code == 0x08000000 ? "general error"
         : code == 0x08000020 ? "data cannot be transferred or stored to the application"
         : code == 0x08000021 ? "data cannot be stored because of local control"
         : code == 0x08000022 ? "data cannot be stored in the present device state"
         : code == 0x08000023 ? "object dictionary not present"
                              : "unknown abort code";
}

// What an SDO request asks for.
enum class RequestKind : u8 { Download, Upload, Abort };
// What an SDO response says.
enum class ResponseKind : u8 { Downloaded, Uploaded, Abort };

// A decoded request (client -> server).
struct Request {
  RequestKind kind;
  u8 node;     // the server addressed (from the COB-ID)
  u16 index;
  u8 subindex;
  u8 size;     // data bytes 1..4 for a download, 0 for an upload or abort
  u32 value;   // the data for a download (zero-extended), the abort code for an abort
};

// A decoded response (server -> client).
struct Response {
  ResponseKind kind;
  u8 node;     // the server that answered (from the COB-ID)
  u16 index;
  u8 subindex;
  u8 size;     // data bytes 1..4 for an upload, 0 for a download response or abort
  u32 value;   // the data for an upload (zero-extended), the abort code for an abort
};

// Command specifiers.
constexpr u8 k_ccs_download = 0x20;  // with n, e, s bits
constexpr u8 k_scs_download = 0x60;
constexpr u8 k_ccs_upload = 0x40;
constexpr u8 k_scs_upload = 0x40;  // with n, e, s bits
constexpr u8 k_cs_abort = 0x80;

// Expedited command byte with `size` (1..4) data bytes indicated: base | (4-size)<<2 | e | s.
constexpr u8 expedited_cs(u8 base, u8 size) {
  return static_cast<u8>(base | ((4u - size) << 2) | 0x03u);
}

// Data bytes of an expedited command byte: from its n field when s is set, else 4. 0 when the
// byte is not expedited (e clear: a segmented transfer).
constexpr u8 expedited_size(u8 cs) {
  return (cs & 0x02u) == 0 ? 0 : (cs & 0x01u) ? static_cast<u8>(4u - ((cs >> 2) & 0x03u)) : 4;
}

namespace detail {
// The low `size` bytes (1..4) of `v`.
constexpr u32 low_bytes(u32 v, u8 size) {
  return size >= 4 ? v : static_cast<u32>(v & ((static_cast<u32>(1) << (8u * size)) - 1u));
}

inline Frame sdo_frame(u16 base, u8 node, u8 cs, u16 index, u8 sub, u32 data) {
  Frame f = blank_frame(cob_id(base, node), 8);
  f.data[0] = cs;
  put_le(&f.data[1], index, 2);
  f.data[3] = sub;
  put_le(&f.data[4], data, 4);
  return f;
}
}  // namespace detail

// The request writing the low `size` bytes (1..4; other values are taken as 4) of `value` to
// object index:subindex of `node`.
inline Frame download_request(u8 node, u16 index, u8 subindex, u32 value, u8 size) {
  if (size < 1 || size > 4) size = 4;
  const u32 masked = detail::low_bytes(value, size);
  return detail::sdo_frame(k_cob_sdo_rx, node, expedited_cs(k_ccs_download, size), index,
                           subindex, masked);
}

// The request reading object index:subindex of `node`.
inline Frame upload_request(u8 node, u16 index, u8 subindex) {
  return detail::sdo_frame(k_cob_sdo_rx, node, k_ccs_upload, index, subindex, 0);
}

// A server's confirmation that index:subindex was written.
inline Frame download_response(u8 node, u16 index, u8 subindex) {
  return detail::sdo_frame(k_cob_sdo_tx, node, k_scs_download, index, subindex, 0);
}

// A server's answer to a read: the low `size` bytes (1..4; other values are taken as 4).
inline Frame upload_response(u8 node, u16 index, u8 subindex, u32 value, u8 size) {
  if (size < 1 || size > 4) size = 4;
  const u32 masked = detail::low_bytes(value, size);
  return detail::sdo_frame(k_cob_sdo_tx, node, expedited_cs(k_scs_upload, size), index,
                           subindex, masked);
}

// A server's abort of a transfer of index:subindex with `code` (an Abort value).
inline Frame abort_response(u8 node, u16 index, u8 subindex, u32 code) {
  return detail::sdo_frame(k_cob_sdo_tx, node, k_cs_abort, index, subindex, code);
}

// A client's abort of a transfer (e.g. after its own timeout).
inline Frame abort_request(u8 node, u16 index, u8 subindex, u32 code) {
  return detail::sdo_frame(k_cob_sdo_rx, node, k_cs_abort, index, subindex, code);
}

// Decodes a request on 0x600+n (the drive's side). MalformedFrame for another COB-ID, a remote
// or extended frame, a length other than 8, or a command the codec does not serve (segmented,
// block, or unknown).
inline Status decode_request(const Frame& f, Request& r) {
  if (f.extended || f.rtr || service_of(f.id) != Service::SdoRequest || f.dlc != 8)
    return Status::MalformedFrame;
  const u8 cs = f.data[0];
  r.node = node_of(f.id);
  r.index = get_u16(&f.data[1]);
  r.subindex = f.data[3];
  if ((cs & 0xE0u) == k_ccs_download && (cs & 0x10u) == 0 && expedited_size(cs) != 0) {
    r.kind = RequestKind::Download;
    r.size = expedited_size(cs);
    r.value = get_le(&f.data[4], r.size);
    return Status::Ok;
  }
  if (cs == k_ccs_upload) {
    r.kind = RequestKind::Upload;
    r.size = 0;
    r.value = 0;
    return Status::Ok;
  }
  if (cs == k_cs_abort) {
    r.kind = RequestKind::Abort;
    r.size = 0;
    r.value = get_u32(&f.data[4]);
    return Status::Ok;
  }
  return Status::MalformedFrame;
}

// Decodes a response on 0x580+n (the master's side). MalformedFrame for another COB-ID, a
// remote or extended frame, a length other than 8, or a command byte that is not an expedited
// upload response, a download response or an abort (a segmented answer included).
inline Status decode_response(const Frame& f, Response& r) {
  if (f.extended || f.rtr || service_of(f.id) != Service::SdoResponse || f.dlc != 8)
    return Status::MalformedFrame;
  const u8 cs = f.data[0];
  r.node = node_of(f.id);
  r.index = get_u16(&f.data[1]);
  r.subindex = f.data[3];
  if (cs == k_scs_download) {
    r.kind = ResponseKind::Downloaded;
    r.size = 0;
    r.value = 0;
    return Status::Ok;
  }
  if ((cs & 0xF0u) == k_scs_upload && expedited_size(cs) != 0) {
    r.kind = ResponseKind::Uploaded;
    r.size = expedited_size(cs);
    r.value = get_le(&f.data[4], r.size);
    return Status::Ok;
  }
  if (cs == k_cs_abort) {
    r.kind = ResponseKind::Abort;
    r.size = 0;
    r.value = get_u32(&f.data[4]);
    return Status::Ok;
  }
  return Status::MalformedFrame;
}

}  // namespace sdo
}  // namespace canopen
}  // namespace tendril
