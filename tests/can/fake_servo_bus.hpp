// A scripted can::Bus with six minimal CANopen CiA 402 drives behind it, for the servo-bus
// master's tests.
//
// Everything happens inside send(): a drive answers an SDO request at once, acts on NMT
// commands, and on SYNC applies the RPDOs it received since the previous SYNC (controlword
// through the CiA 402 state machine, targets followed exactly in cyclic synchronous position),
// then queues its TPDO1 and TPDO2. receive() hands the queue over frame by frame; an empty
// queue counts the timeout as waited (bring-up's time). Heartbeats are produced by
// advance_to(now), which the test calls with the controller's clock.
//
// A test scripts faults on the drives (silence, a fault with or without EMCY, a wrong-length
// TPDO, SDO aborts), on the bus (refused sends, malformed input, a frame flood) and reads back
// every frame the master tried to send.
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tendril/can/bus.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/port/types.hpp"

namespace tendril::can::test {

// One SDO request as a drive received it.
struct SdoRecord {
  bool upload;
  u16 index;
  u8 subindex;
  u32 value;  // written (downloads)
  u8 size;    // bytes written (downloads)
};

struct FakeDrive {
  // Scripted behaviour.
  bool silent = false;            // answers nothing at all (unpowered, wrong node id)
  bool tpdo_silent = false;       // no TPDOs (heartbeats and SDOs go on)
  bool heartbeat_silent = false;  // no heartbeats
  int sdo_answers_left = -1;      // answers this many SDO requests more, then none (-1: all)
  std::map<std::pair<u16, u8>, u32> aborts;  // object -> abort code it answers with
  u8 bad_tpdo1_dlc = 0;                      // the next TPDO1 goes out with this length (0: normal)
  bool fault_persists = false;               // a fault reset does not clear the fault
  u32 device_type = 0x00020192;              // CiA 402, servo drive
  u32 vendor = 0x000000AB, product = 0x00001234, revision = 0x00010002, serial = 0x0BADF00D;

  // State.
  canopen::cia402::State state = canopen::cia402::State::SwitchOnDisabled;
  canopen::nmt::State nmt = canopen::nmt::State::PreOperational;
  i8 mode = 8;
  i32 position = 0;  // counts
  i32 velocity = 0;  // counts/s
  i16 current = 0;   // per mille of the rated current
  u8 error_register = 0;
  u16 heartbeat_ms = 0;  // 0x1017 as written
  bool heartbeat_running = false;
  u32 next_heartbeat_us = 0;
  std::map<std::pair<u16, u8>, u32> objects;  // every object written

  // What it received.
  std::vector<SdoRecord> sdo;
  std::vector<u16> controlwords;  // applied at each SYNC, in order
  bool rpdo1_pending = false, rpdo2_pending = false;
  u16 rx_controlword = 0, last_controlword = 0;
  i8 rx_mode = 8;
  i32 rx_position = 0, rx_velocity = 0;
  i16 rx_torque = 0;
  i32 last_target_position = 0, last_target_velocity = 0;
  i16 last_target_torque = 0;
  u32 syncs_seen = 0;
};

class FakeServoBus : public Bus {
 public:
  explicit FakeServoBus(u32 bitrate = 1000000) : bitrate_(bitrate) {}

  bool send(const Frame& f) override;
  RxStatus receive(Frame& out, Microseconds timeout) override;
  const std::string& malformed_text() const override { return malformed_text_; }
  const std::string& name() const override { return name_; }
  std::uint32_t bitrate() const override { return bitrate_; }
  std::uint64_t refused_after_send() const override { return late_refusals; }

  // Queues the heartbeats due up to `now_us`.
  void advance_to(u32 now_us);

  FakeDrive& drive(u8 axis) { return drives_[axis]; }

  // The drive goes to Fault (error register: generic | current) and, with a nonzero code,
  // sends an EMCY now.
  void raise_fault(u8 axis, u16 emcy_code);
  // An EMCY from the drive, its state untouched.
  void send_emcy(u8 axis, u16 code, u8 error_register);
  // `n` frames on `id` queued at once.
  void flood(u32 n, u32 id);
  // A raw frame, or a piece of input that is not a frame, queued.
  void push(const Frame& f) { rx_.push_back({false, f, {}}); }
  void push_malformed(std::string text) { rx_.push_back({true, Frame{}, std::move(text)}); }

  // send() refuses a frame when this returns true; `n` counts every send() call from 0.
  std::function<bool(const Frame& f, usize n)> refuse;

  u64 late_refusals = 0;         // frames "refused after send" (an SLCAN adapter's late BELL)
  std::vector<Frame> attempted;  // every frame given to send()
  std::vector<Frame> sent;       // the ones accepted
  u64 waited_us = 0;             // timeouts receive() counted on an empty queue
  usize pending() const { return rx_.size(); }

 private:
  struct Item {
    bool malformed;
    Frame frame;
    std::string text;
  };
  void on_sdo(u8 axis, const Frame& f);
  void on_nmt(const Frame& f);
  void on_sync();
  void apply_controlword(FakeDrive& d, u16 cw);
  void queue_tpdos(u8 axis);

  std::array<FakeDrive, 6> drives_{};
  std::deque<Item> rx_;
  std::string malformed_text_;
  std::string name_ = "fake bus";
  u32 bitrate_;
};

}  // namespace tendril::can::test
