// The simulated LingXtend CAN bus: the master's can::Bus on one side, the six virtual drives
// (drive.hpp) on the other, and the wire between them in simulated time.
//
// The bus owns the clock (now_us(), starting at 0). Time passes only when asked:
//   - receive(out, timeout) with nothing waiting lets up to `timeout` pass, returning as soon as
//     a frame reaches the master, so a master's blocking waits at bring-up (SDO answers, the
//     boot-up messages) work unchanged;
//   - advance_to(t) / advance_by(us) lets a controller loop pace itself: per cycle it sends its
//     frames, calls advance_by(cycle), and reads what arrived with receive(..., 0). The physics
//     of the axes runs inside, so controller and drives stay in lock-step.
//
// The wire: one frame at a time at the bit rate (1 Mbit/s by default), each frame taking its
// length with the bit stuffing of its actual bits (a CRC-15 computed, stuff bits counted,
// ISO 11898-1) plus the interframe space; between frames, arbitration: of every frame ready at
// the moment the bus goes idle, the lowest identifier goes first (for equal ids, the older).
// A frame reaches every other node when its last bit has passed. The master's transmit queue
// holds tx_queue_frames frames (a USB-CAN adapter's buffer): offered faster than the wire
// carries, frames queue, and once the queue is full send() returns false and the frame is lost
// (counted in stats().tx_dropped). The master's receive queue holds rx_queue_frames; beyond
// that arriving frames are lost (stats().rx_overruns).
//
// Fault injection: silence a node (its transmitter stays off: no heartbeat, no PDO, no SDO
// answer), a drive fault with an EMCY code, a frame storm (a foreign node sending one id back to
// back), any frame from a foreign node (an RPDO or TPDO with the wrong length, say), a
// malformed transport line (the next receive() reports Malformed with that text), and a
// disconnect (every later call throws can::BusError, as an unplugged adapter).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "tendril/can/bus.hpp"
#include "tendril/sim/lingxtend/drive.hpp"

namespace tendril::sim::lingxtend {

struct BusConfig {
  std::uint32_t bitrate = 1'000'000;     // bit/s
  std::size_t tx_queue_frames = 64;      // the master adapter's transmit queue
  std::size_t rx_queue_frames = 1024;    // the master adapter's receive queue
  std::uint64_t max_idle_step_us = 100;  // physics granularity while the wire is idle
  DriveTiming drive_timing{};
};

struct BusStats {
  std::uint64_t frames = 0;        // frames carried by the wire
  std::uint64_t busy_us = 0;       // time the wire was busy
  std::uint64_t tx_dropped = 0;    // send() refused: the master's queue was full
  std::uint64_t rx_overruns = 0;   // frames lost: the master's receive queue was full
  std::uint64_t storm_frames = 0;  // frames the storm put on the wire
};

// Bit times of `f` on the wire, stuff bits of its actual content and the 3-bit interframe
// space included (ISO 11898-1; standard and extended frames).
std::uint32_t stuffed_frame_bits(const canopen::Frame& f);

class SimulatedBus final : public can::Bus {
 public:
  // The six drives of the paper's arm (paper_servo_params()).
  explicit SimulatedBus(BusConfig config = {});
  // Drives with the given parameters (axis i is node i + 1).
  SimulatedBus(std::array<ServoParams, 6> params, BusConfig config);

  // can::Bus.
  bool send(const canopen::Frame& f) override;
  can::RxStatus receive(canopen::Frame& out, can::Microseconds timeout) override;
  const std::string& malformed_text() const override { return malformed_text_; }
  const std::string& name() const override { return name_; }
  std::uint32_t bitrate() const override { return config_.bitrate; }

  // Simulated time.
  std::uint64_t now_us() const { return now_us_; }
  void advance_to(std::uint64_t t_us);
  void advance_by(std::uint64_t us) { advance_to(now_us_ + us); }

  Drive& drive(std::uint8_t axis) { return *drives_.at(axis); }
  const Drive& drive(std::uint8_t axis) const { return *drives_.at(axis); }
  const BusStats& stats() const { return stats_; }
  // Frames waiting in the master's transmit queue.
  std::size_t tx_pending() const;

  // ---- Fault injection ----
  // The node's transmitter off (true) or back on (false); frames it would send are lost.
  void silence_node(std::uint8_t node, bool silent);
  // The drive of `axis` detects a fault with EMCY code `code` (e.g. 0x4310 over-temperature).
  void raise_drive_fault(std::uint8_t axis, std::uint16_t code);
  // A foreign node sends frames with identifier `id` (dlc 8) back to back from now for
  // `duration_us`: everything with a higher id waits.
  void start_storm(std::uint32_t id, std::uint64_t duration_us);
  // A foreign node sends `f` now (all drives and the master see it).
  void inject_frame(const canopen::Frame& f);
  // The next receive() reports RxStatus::Malformed with `text` (a garbled adapter line).
  void inject_malformed(std::string text);
  // The adapter is gone: every later send()/receive() throws can::BusError.
  void disconnect() { connected_ = false; }

 private:
  // A frame competing for the wire.
  struct Pending {
    canopen::Frame frame;
    std::uint64_t ready_us;
    std::uint64_t seq;
    int source;  // -1 master, -2 foreign, 0..5 a drive
  };
  void check_connected() const;
  void collect(std::uint64_t t_us);
  void run_nodes(std::uint64_t t_us);
  bool start_next();
  void deliver(const Pending& p);
  // Advances until t_us, or until a frame reaches the master when `stop_on_rx`.
  void run(std::uint64_t t_us, bool stop_on_rx);

  BusConfig config_;
  std::string name_ = "simulated";
  std::string malformed_text_;
  std::vector<std::unique_ptr<Drive>> drives_;
  std::array<bool, 128> silent_{};
  std::vector<Pending> pending_;
  std::deque<canopen::Frame> rx_;
  std::deque<std::string> malformed_;
  bool busy_ = false;
  Pending on_wire_{};
  std::uint64_t busy_end_us_ = 0;
  std::uint64_t now_us_ = 0, seq_ = 0;
  std::uint32_t storm_id_ = 0;
  std::uint64_t storm_end_us_ = 0;
  bool connected_ = true;
  BusStats stats_;
};

}  // namespace tendril::sim::lingxtend
