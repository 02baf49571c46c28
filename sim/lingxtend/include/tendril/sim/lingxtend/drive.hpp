// One virtual LingXtend servo drive: a CANopen CiA 402 slave around a ServoAxis, speaking the
// core codec (core/include/tendril/canopen/*.hpp) exactly as the master expects.
//
//   NMT        boot-up message at power-on, then pre-operational; start / stop / enter
//              pre-operational / reset node / reset communication (CiA 301)
//   SDO server expedited uploads and downloads of the objects below, with CiA 301 abort codes:
//              0x06020000 no object, 0x06090011 no subindex, 0x06070012/13 length too high/low,
//              0x06010002 read only, 0x06040041 not mappable, 0x06040043 mapping count,
//              0x06090030 invalid value, 0x08000022 not in this state (mapping of an enabled PDO)
//   PDOs       RPDO1/RPDO2 kept as received and applied at the next SYNC; TPDO1 + TPDO2 sent
//              after each SYNC (transmission type 1, lingxtend_bus.hpp's layout); an RPDO of the
//              wrong length is not processed and answered with EMCY 0x8210
//   CiA 402    the state machine driven by the controlword (from RPDO1 at SYNC or by SDO),
//              modes 8 / 9 / 10, quick stop option 2 (ramp, then switch on disabled, brake)
//   heartbeat  every 0x1017 ms (50 ms as configured), carrying the NMT state
//   EMCY       on a fault (the axis's own: following error 0x8611, over-current 0x2310; or one
//              injected: over-temperature 0x4310, anything), and 0x0000 when a fault reset
//              clears it; fault reaction = the quick-stop ramp, then the brake
//   SYNC watch in operation enabled, no SYNC for sync_timeout_us (100 ms) is a fault 0x8130:
//              a drive whose master stopped cycling stops its axis
//   consumer   0x1016:1 = node << 16 | time (ms): once that node's first heartbeat arrived, none
//              for the time is a communication loss; in operation enabled the drive reacts as
//              0x6007 says (1 the fault signal, EMCY 0x8130; 2 disable voltage; 3 quick stop;
//              0 nothing). Watching again from the node's next heartbeat
//
// Objects: 0x1000 device type, 0x1001 error register, 0x1016 consumer heartbeat time, 0x1017
// heartbeat time, 0x1018 identity,
// 0x1400/1401/1800/1801 PDO communication, 0x1600/1601/1A00/1A01 PDO mapping (only the layout
// of lingxtend_bus.hpp is mappable), 0x6007 abort connection option, 0x603F error code, 0x6040
// controlword, 0x6041 statusword,
// 0x605A quick stop option (2 only), 0x6060 / 0x6061 modes, 0x6064 / 0x606C / 0x6077 / 0x6078
// actual values, 0x6071 / 0x607A / 0x60FF targets, 0x6075 / 0x6076 rated current and torque,
// 0x6502 supported modes.
//
// Time is passed in: run_until(t) advances the axis and the timers; receive(f, t) hands it a
// frame delivered at t (the bus has run it up to t first). What the drive sends waits in its
// outbox, each frame stamped with the time it is ready to go; the bus arbitrates.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/frame.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/sim/lingxtend/servo_axis.hpp"

namespace tendril::sim::lingxtend {

using canopen::Frame;

// A frame the drive wants to send, ready from `ready_us` on.
struct Outgoing {
  Frame frame;
  std::uint64_t ready_us;
};

// Processing times of the drive's firmware (assumed; typical of servo drives' CANopen stacks).
struct DriveTiming {
  std::uint64_t sdo_response_us = 150;      // request received -> response ready
  std::uint64_t tpdo_us = 40;               // SYNC received -> TPDO1 ready (TPDO2 right after)
  std::uint64_t sync_timeout_us = 100'000;  // 0: no SYNC watch
};

class Drive {
 public:
  // The drive of `axis` (0..5; node id axis + 1) at power-on: boot-up message ready at t = 0.
  Drive(std::uint8_t axis, ServoParams p, DriveTiming timing = {});

  // Runs the axis and the drive's timers up to `now_us`.
  void run_until(std::uint64_t now_us);
  // A frame on the bus, delivered at `now_us` (>= the last run_until).
  void receive(const Frame& f, std::uint64_t now_us);
  // The frames waiting to be sent (the bus takes them from the front as they win arbitration).
  std::deque<Outgoing>& outbox() { return outbox_; }

  // Fault injection: the drive detects a fault with EMCY code `code` (0x4310 over-temperature,
  // 0x2310 over-current, ...): fault reaction, then Fault.
  void inject_fault(std::uint16_t code);
  // Power cycle: as at construction, the axis where it is (brake engaged).
  void power_cycle(std::uint64_t now_us);

  std::uint8_t axis_index() const { return axis_; }
  std::uint8_t node() const { return static_cast<std::uint8_t>(axis_ + 1); }
  canopen::nmt::State nmt_state() const { return nmt_; }
  canopen::cia402::State state() const { return state_; }
  std::uint16_t statusword() const;
  std::uint16_t error_code() const { return error_code_; }
  std::uint8_t error_register() const { return error_register_; }
  // EMCY messages sent so far (each with its code), RPDOs refused for their length.
  std::uint32_t emcy_count() const { return emcy_count_; }
  // Communication losses the consumer heartbeat detected.
  std::uint32_t comm_losses() const { return comm_losses_; }
  std::uint32_t bad_pdo_count() const { return bad_pdo_count_; }
  ServoAxis& servo() { return axis_model_; }
  const ServoAxis& servo() const { return axis_model_; }

 private:
  struct PdoSlot {
    canopen::pdo::Config config;  // the layout this PDO supports
    std::uint32_t cob_id;         // 0x1400/0x1800 sub 1 (bit 31: disabled)
    std::uint8_t transmission;    // sub 2
    std::uint8_t count;           // mapping sub 0
    std::uint32_t map[8];         // mapping sub 1..8
  };

  void boot(std::uint64_t now_us, bool reset_application);
  void send(const Frame& f, std::uint64_t ready_us);
  void on_nmt(const Frame& f, std::uint64_t now_us);
  void on_sdo(const Frame& f, std::uint64_t now_us);
  void on_sync(std::uint64_t now_us);
  void on_heartbeat(const Frame& f, std::uint64_t now_us);
  void check_consumer();
  void on_rpdo(const Frame& f, std::uint64_t now_us);
  // SDO object access: 0 or an abort code.
  std::uint32_t read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                            std::uint8_t& size) const;
  std::uint32_t write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             std::uint8_t size, std::uint64_t now_us);
  std::uint32_t write_pdo(PdoSlot& s, bool comm, std::uint8_t sub, std::uint32_t value,
                          std::uint8_t size);
  PdoSlot* pdo_of(std::uint16_t index, bool& comm);
  const PdoSlot* pdo_of(std::uint16_t index, bool& comm) const;
  bool pdo_valid(const PdoSlot& s) const;
  void apply_controlword(std::uint16_t cw, std::uint64_t now_us);
  void apply_mode(std::int8_t mode);
  void update_state(std::uint64_t now_us);
  void emcy(std::uint16_t code, std::uint64_t now_us);

  std::uint8_t axis_;
  ServoAxis axis_model_;
  DriveTiming timing_;
  std::deque<Outgoing> outbox_;
  std::uint64_t now_us_ = 0;
  // NMT and heartbeat.
  canopen::nmt::State nmt_ = canopen::nmt::State::BootUp;
  std::uint16_t heartbeat_ms_ = 0;
  std::uint64_t next_heartbeat_us_ = 0;
  // Consumer heartbeat (0x1016:1) and the reaction to its loss (0x6007).
  std::uint32_t consumer_ = 0;  // node << 16 | time (ms); time 0 = off
  std::int16_t abort_option_ = 1;
  bool consumer_watching_ = false;  // the node's first heartbeat arrived
  std::uint64_t consumer_heard_us_ = 0;
  std::uint32_t comm_losses_ = 0;
  // CiA 402.
  canopen::cia402::State state_ = canopen::cia402::State::NotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;
  std::int8_t mode_ = 8;  // 0x6060
  std::int16_t quick_stop_option_ = canopen::cia402::k_quick_stop_option;
  std::uint16_t error_code_ = 0;
  std::uint8_t error_register_ = 0;
  std::uint32_t emcy_count_ = 0, bad_pdo_count_ = 0;
  // Process data: the objects as last written, and whether an RPDO waits for SYNC.
  std::int32_t target_position_ = 0, target_velocity_ = 0;
  std::int16_t target_torque_ = 0;
  canopen::pdo::Rpdo1 rpdo1_{};
  canopen::pdo::Rpdo2 rpdo2_{};
  bool rpdo1_pending_ = false, rpdo2_pending_ = false;
  std::uint64_t last_sync_us_ = 0;
  bool synced_ = false;
  PdoSlot pdos_[canopen::pdo::k_pdo_count];
};

}  // namespace tendril::sim::lingxtend
