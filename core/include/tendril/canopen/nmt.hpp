// Network management (CiA 301): NMT commands from the master, the node states, the heartbeat
// every node produces, and the SYNC that paces the synchronous PDOs.
//
//   NMT      0x000  dlc 2  [0] command  [1] node id (0 = every node)
//   SYNC     0x080  dlc 0  (dlc 1 with a sync counter 1..240 is accepted when decoding)
//   heartbeat 0x700+n dlc 1 [0] state (0x00 boot-up, 0x04 stopped, 0x05 operational,
//                          0x7F pre-operational; bit 7 is node guarding's toggle, ignored)
#pragma once

#include "tendril/canopen/bytes.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/frame.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace canopen {
namespace nmt {

enum class Command : u8 {
  Start = 0x01,               // to operational: PDOs flow
  Stop = 0x02,                // to stopped: only NMT and heartbeat
  EnterPreOperational = 0x80, // SDO and EMCY, no PDOs
  ResetNode = 0x81,           // application and communication reset, then boot-up
  ResetCommunication = 0x82,  // communication parameters reset, then boot-up
};

enum class State : u8 {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
};

// Node id 0 in an NMT command addresses every node at once.
constexpr u8 k_all_nodes = 0;

// True when `b` is one of the five NMT command bytes.
constexpr bool is_command(u8 b) {
  return b == 0x01 || b == 0x02 || b == 0x80 || b == 0x81 || b == 0x82;
}

// True when `b` (toggle bit already cleared) is one of the four heartbeat states.
constexpr bool is_state(u8 b) { return b == 0x00 || b == 0x04 || b == 0x05 || b == 0x7F; }

// Short lower-case name of a state for messages.
constexpr const char* state_name(State s) {
  return s == State::BootUp           ? "boot-up"
         : s == State::Stopped        ? "stopped"
         : s == State::Operational    ? "operational"
         : s == State::PreOperational ? "pre-operational"
                                      : "unknown";
}

// The NMT frame that sends `cmd` to `node` (k_all_nodes for every node).
inline Frame command_frame(Command cmd, u8 node) {
  Frame f = blank_frame(k_cob_nmt, 2);
  f.data[0] = static_cast<u8>(cmd);
  f.data[1] = node;
  return f;
}

// Decodes an NMT frame into its command and addressed node. MalformedFrame when the frame is
// not on COB-ID 0x000, is a remote frame, is not 2 bytes long or carries an unknown command.
inline Status decode_command(const Frame& f, Command& cmd, u8& node) {
  if (f.extended || f.rtr || f.id != k_cob_nmt || f.dlc != 2 || !is_command(f.data[0]) ||
      f.data[1] > k_max_node)
    return Status::MalformedFrame;
  cmd = static_cast<Command>(f.data[0]);
  node = f.data[1];
  return Status::Ok;
}

// True when an NMT command addressed to `addressed` concerns node `node`.
constexpr bool addresses(u8 addressed, u8 node) {
  return addressed == k_all_nodes || addressed == node;
}

// The heartbeat (or, with State::BootUp, the boot-up message) of `node`.
inline Frame heartbeat_frame(u8 node, State s) {
  Frame f = blank_frame(cob_id(k_cob_heartbeat, node), 1);
  f.data[0] = static_cast<u8>(s);
  return f;
}

// Decodes a heartbeat into the producing node and its state. MalformedFrame when the frame is
// not 0x701..0x77F, is a remote frame (node guarding requests are not used), is not 1 byte long
// or carries an unknown state.
inline Status decode_heartbeat(const Frame& f, u8& node, State& s) {
  if (f.extended || f.rtr || service_of(f.id) != Service::Heartbeat || f.dlc != 1)
    return Status::MalformedFrame;
  const u8 b = static_cast<u8>(f.data[0] & 0x7F);
  if (!is_state(b)) return Status::MalformedFrame;
  node = node_of(f.id);
  s = static_cast<State>(b);
  return Status::Ok;
}

// The SYNC frame (no counter): drives apply their received RPDOs and send their TPDOs on it.
inline Frame sync_frame() { return blank_frame(k_cob_sync, 0); }

// True when `f` is a SYNC: COB-ID 0x080, not remote, with no data or a 1-byte counter.
inline bool is_sync(const Frame& f) {
  return !f.extended && !f.rtr && f.id == k_cob_sync && f.dlc <= 1;
}

}  // namespace nmt
}  // namespace canopen
}  // namespace tendril
