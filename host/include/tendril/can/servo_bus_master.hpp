// The host's CANopen master for the LingXtend servo bus: the ServoHal (servo_hal.hpp, T =
// double) of the six CiA 402 drives, on top of any can::Bus (SLCAN adapter, SocketCAN, the
// simulated bus).
//
//   ServoBusMaster master(bus);              // sync period 1/60 s unless configured otherwise
//   MasterResult r = master.bring_up(200ms); // NMT reset, SDO set-up of every drive, NMT start
//   if (!r.ok()) { print(r.message); return; }
//   master.enable(true, now_us);
//   loop: report = master.read(fb, now_us); ...controller...; master.write(cmd, now_us);
//
// bring_up() configures the drives to the layout of lingxtend_bus.hpp with the SDO writes of
// lingxtend_setup.hpp (all six in parallel, each answer checked); it waits on the bus with
// receive() only, so it runs the same on a real bus (wall time) and on the simulated one
// (simulated time). The cyclic members never block: write() sends SYNC, then RPDO1 + RPDO2 to
// every drive (applied at the next SYNC), once per sync period (the controller may call it
// faster: the latest setpoint goes out at the next due sync); read() drains what has arrived and
// returns the first fault since the previous read(), with last_fault_message() naming the drive,
// the limit and the value. No allocation and no exceptions on the cyclic path; a BusError from the
// transport (adapter gone) propagates. docs/servo_bus.md, "The master", is the user's reference.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "tendril/can/bus.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/controller/servo_hal.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril::can {

// How the master runs the bus.
struct MasterConfig {
  // Time between SYNCs (us): 1/60 s as in the paper, rounded. Refused when a cycle's frames,
  // heartbeats included, would load the bus above bit_time::lingxtend::k_max_load_per_mille
  // at worst-case bit stuffing (check_config()).
  Microseconds sync_period{16667};
  // bring_up() reads each drive's device type 0x1000 (it must be a CiA 402 drive) and identity
  // 0x1018:1..4 before configuring it.
  bool read_identity = true;
  // The longest single wait bring_up() hands to receive() (us).
  Microseconds poll_slice{1000};
  // Watch each drive's heartbeat (off only for drives that have none).
  bool monitor_heartbeat = true;
  // The drives' consumer time of the master's heartbeat (ms; written to 0x1016 at bring-up):
  // a drive that hears no heartbeat for this long (a frame storm, the PC stalled, the cable
  // off) faults on its own and stops (0x6007). 0 leaves the drives without the watch.
  u16 comm_loss_ms = canopen::lingxtend_bus::k_comm_loss_ms;
};

// The outcome of configuring or bringing up: Ok, or a status with a sentence for the user.
struct MasterResult {
  Status status = Status::Ok;
  u8 axis = controller::k_servo_axes;  // the drive concerned (0..5), k_servo_axes for none
  std::string message;
  bool ok() const { return status == Status::Ok; }
};

// What bring_up() read from a drive (read_identity). Zero where not read or not provided.
struct DriveIdentity {
  bool read = false;
  u32 device_type = 0;  // 0x1000: low 16 bits the profile (402), high 16 the drive's modes
  u32 vendor = 0;       // 0x1018:1
  u32 product = 0;      // 0x1018:2
  u32 revision = 0;     // 0x1018:3
  u32 serial = 0;       // 0x1018:4
};

// Counters since construction (bring_up() included).
struct MasterStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t sends_refused = 0;  // send() returned false, or the adapter refused later
  std::uint64_t malformed = 0;      // RxStatus::Malformed from the transport
  std::uint64_t syncs = 0;          // SYNCs sent (quick stop's included)
  // Bus load of the last complete sync period, frames sent and received, at worst-case bit
  // stuffing: an upper estimate in per mille of the bus's capacity; and its maximum.
  u32 bus_load_per_mille = 0;
  u32 max_bus_load_per_mille = 0;
  // Longest time from a SYNC to a TPDO answering it, as seen by the times given to read() and
  // write() (so never shorter than the time between those calls) (us).
  u32 max_latency_us = 0;
};

class ServoBusMaster {
 public:
  using Command = controller::ServoCommand<double>;
  using Feedback = controller::ServoFeedback<double>;
  static constexpr u8 k_axes = controller::k_servo_axes;

  // Ok when `config` fits a bus of `bitrate` bit/s; else InvalidArgument with the figures
  // (period, bits per cycle, load, the shortest period that fits).
  static MasterResult check_config(const MasterConfig& config, u32 bitrate,
                                   const std::string& bus_name);

  // The master of `bus`, which must outlive it. A configuration that check_config() refuses
  // leaves the master refused: bring_up() returns the refusal, write() sends nothing and
  // read() reports BusOverload with the refusal as its message.
  explicit ServoBusMaster(Bus& bus, const MasterConfig& config = {});

  // check_config()'s verdict on the configuration given.
  const MasterResult& config_result() const { return config_result_; }
  const MasterConfig& config() const { return config_; }

  // NMT reset communication to all; waits up to `timeout` for every drive's boot-up message;
  // reads the identity (read_identity), writes the set-up objects of each drive and reads its
  // statusword and position, each answer within `timeout`; NMT start all. Missing drives are
  // listed, an SDO abort names the drive, the object and the CiA 301 meaning. Leaves every
  // drive with enable off: the first SYNC takes one still enabled from an earlier session out
  // of operation, holding the position read here.
  MasterResult bring_up(Microseconds timeout);

  // ServoHal. enable(true) walks each drive to "operation enabled" (fault reset first if it is
  // in fault), one CiA 402 step per sync, driven by its statusword; enable(false) takes each
  // to "switched on". The controlwords go out with write()'s next sync. Only a new request
  // acts (enable(true) after enable(false), after quick_stop(), or the first): repeating it
  // changes nothing, and a drive that faulted or dropped out stays off until then.
  void enable(bool on, u32 now_us);
  // Stores this cycle's setpoints; when a sync is due, sends the SYNC and then them (RPDO1 +
  // RPDO2 to every drive), which the drives apply at the next SYNC. A non-finite value or an
  // unknown mode: nothing is sent, every drive is quick-stopped and read() reports InvalidArgument
  // naming the axis.
  void write(const Command (&cmd)[k_axes], u32 now_us);
  // Drains the bus, fills `fb`, and returns the first fault since the previous call.
  controller::BusReport read(Feedback (&fb)[k_axes], u32 now_us);
  // RPDO1 "quick stop" to every drive, then SYNC, at once; every frame is sent even when the
  // bus refuses one. Holds until enable(true): every later sync carries it. Idempotent: while
  // held, a further call resends the burst only when a sync period has passed since the last
  // one (a controller may call it every cycle). Safe from any fault path.
  void quick_stop(u32 now_us);

  // The sentence of the fault read() last returned ("" before any).
  const char* last_fault_message() const { return reported_message_.data(); }
  const MasterStats& stats() const { return stats_; }
  const DriveIdentity& identity(u8 axis) const { return identity_[axis < k_axes ? axis : 0]; }

 private:
  // What the master knows of one drive.
  struct Drive {
    // Feedback, drive units.
    bool seen_tpdo1 = false;        // a TPDO1 ever arrived (its position is known)
    bool state_known = false;       // bring-up read its statusword and position by SDO
    bool tpdo1_since_sync = false;  // one arrived since the last SYNC sent
    u8 misses = 0;                  // consecutive syncs without a TPDO1
    bool pdo_lost = false;          // declared silent (ServoTimeout reported)
    canopen::pdo::Tpdo1 tpdo1{};
    canopen::pdo::Tpdo2 tpdo2{};
    u16 emcy_code = 0;          // last EMCY error code, 0 after an error reset
    bool fault_active = false;  // fault bit, error register or EMCY seen (reported once)
    u16 reported_code = 0;      // the EMCY code the report of this fault carried
    // Heartbeat.
    u32 heartbeat_us = 0;  // when the last one was drained
    bool heartbeat_lost = false;
    bool operational = false;  // its heartbeat said operational
    // Enable sequence.
    bool want_on = false;
    bool reached_enabled = false;  // got to operation enabled since enable(true)
    // The first sync whose TPDO can show what the last enable() asked for (a statusword from
    // before, e.g. still "enabled" just after a quick stop, proves nothing).
    std::uint64_t confirm_sync = 0;
    u8 fault_syncs = 0;            // syncs sent in Fault toward a fault reset
    u16 last_controlword = 0;
    // This cycle's setpoint, drive units.
    bool have_setpoint = false;
    i8 mode = 8;
    i32 target_position = 0;
    i32 target_velocity = 0;
    i16 target_torque = 0;
  };

  void reset_cyclic_state();
  void arm(u32 now_us);
  bool send(const Frame& f);
  void drain(u32 now_us);
  void check_late_refusals();
  void process(const Frame& f, u32 now_us);
  void on_tpdo1(u8 axis, const canopen::pdo::Tpdo1& p, u32 now_us);
  void on_tpdo2(u8 axis, const canopen::pdo::Tpdo2& p, u32 now_us);
  void check_heartbeats(u32 now_us);
  bool sync_due(u32 now_us) const;
  void account_misses();
  void send_cycle(u32 now_us);
  void send_sync(u32 now_us);
  void close_window(u32 now_us);
  u16 next_controlword(Drive& d);
  void note_latency(u32 now_us);
  // Keeps the first fault until read() returns it; formats the sentence (printf style) after
  // "servo <axis> (node n): " when `axis` names a drive.
  void latch(Status s, u8 axis, u16 code, const char* fmt, ...)
      __attribute__((format(printf, 5, 6)));

  Bus& bus_;
  MasterConfig config_;
  MasterResult config_result_;
  std::array<Drive, k_axes> drives_{};
  std::array<DriveIdentity, k_axes> identity_{};
  MasterStats stats_{};

  std::uint64_t late_refusals_ = 0;  // Bus::refused_after_send() last seen
  bool armed_ = false;               // the first cyclic call has set the clocks
  bool quick_stopped_ = false;       // quick stop holds until enable(true)
  bool enable_requested_ = false;    // the last enable() asked for on
  u32 last_quick_stop_us_ = 0;       // when quick_stop() last sent its frames
  bool started_ = false;             // NMT start sent (heartbeat states are checked)
  u32 last_sync_us_ = 0;             // when the last SYNC went out
  u32 next_heartbeat_us_ = 0;        // when the master's own heartbeat is next due
  u32 next_sync_us_ = 0;             // when the next one is due
  u32 last_write_us_ = 0;            // the previous write()
  u32 write_interval_us_ = 0;        // the time between the last two (it sets the early margin)
  bool sync_sent_ = false;           // any SYNC since arming
  bool sync_judged_ = true;          // the last SYNC's missing answers were counted
  // Traffic since the last SYNC: frames received (overload check) and bits sent + received.
  u32 window_frames_ = 0;
  u32 window_foreign_ = 0;  // of them, frames no drive of the layout sends
  u32 window_syncs_ = 0;
  u64 window_bits_ = 0;
  bool window_overload_ = false;
  u32 window_start_us_ = 0;

  controller::BusReport pending_{Status::Ok, k_axes, 0};
  std::array<char, 256> pending_message_{};
  std::array<char, 256> reported_message_{};
};

}  // namespace tendril::can
