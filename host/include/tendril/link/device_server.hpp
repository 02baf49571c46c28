// Runs a device — a controller, a simulated arm, a test double — in real time behind a byte
// stream: the loop of `tendril-sim`, which puts the controller and its simulated plant behind a
// pseudo-terminal so that clients talk to it exactly as to the Arduino.
//
// The device is a plain interface with no clock of its own: the server feeds it the bytes that
// arrive, calls tick() at the control rate and sends whatever it has to say. Ticks are paced
// by the monotonic clock against absolute deadlines (tick k is due at start + k/rate), so the
// rate does not drift however long each tick takes; a tick that starts more than one period
// late is an overrun, and after falling far behind (e.g. the process was suspended) the server
// skips ahead instead of racing through the missed ticks. Between ticks it waits for input
// and the next deadline at once. In fast mode time is simulated: ticks run back to back with
// no sleeping, which is what tests and batch simulations want.
//
// The server knows nothing about what the device is. It notices clients connecting and
// hanging up (Pty::connected), tells the device, and drops output nobody is there to read
// (counted, and told through on_output_lost when a client connects).
//
// Flow control is back-pressure, as on a serial line with hardware handshake: output a client
// has not read yet waits, up to max_pending bytes in the server and then in the device; a
// device whose reply buffer is full takes no more input (feed returns less than it was
// given), and the server then reads nothing more from the stream until the device has taken
// what it holds, so the client's own writes wait in the kernel. A client that pipelines
// requests without reading therefore gets every reply once it reads; nothing is dropped while
// it is connected. Urgent bytes (Device::urgent: the emergency stop) do not wait: while input
// is held back the server reads on, up to max_held bytes, and hands them to the device ahead
// of the rest.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

#include "tendril/link/byte_stream.hpp"
#include "tendril/port/types.hpp"

namespace tendril::link {

// What a DeviceServer runs. Times are microseconds since the server started: tick k runs at
// device time k / rate exactly; bytes are fed with the time they were read, but never later
// than the tick that follows (in fast mode, that tick's time), so time never runs backwards.
class Device {
 public:
  virtual ~Device() = default;
  // Bytes received from the client (any split: a line may arrive in pieces). Returns how
  // many it took, from the front: fewer than n while its reply buffer is full (the server
  // offers the rest again once output has been drained).
  virtual std::size_t feed(const char* bytes, std::size_t n, u64 now_us) = 0;
  // One control cycle.
  virtual void tick(u64 now_us) = 0;
  // Moves up to `cap` bytes of pending output into `out`; returns the count (0: none).
  virtual std::size_t drain(char* out, std::size_t cap) = 0;
  // A client connected (true) or hung up (false). Output is discarded while none is there.
  virtual void connection_changed(bool connected, u64 now_us) {
    (void)connected;
    (void)now_us;
  }
  // Bytes of output the device itself had to drop so far because a connected client did not
  // read them (a device that cannot hold back what it says, e.g. a board pushing reports).
  virtual u64 output_dropped() const { return 0; }
  // True for a byte that must not wait behind input the device has not taken: a real-time
  // byte that needs no reply (the emergency stop, feed hold, resume).
  virtual bool urgent(char byte) const {
    (void)byte;
    return false;
  }
  // Takes an urgent byte at once, ahead of the input held back, however full its output is.
  virtual void feed_urgent(char byte, u64 now_us) {
    (void)byte;
    (void)now_us;
  }
};

struct DeviceServerOptions {
  u32 tick_hz = 1000;               // control rate (ticks per second of device time)
  bool fast = false;                // simulated time: ticks back to back, no sleeping
  u64 max_ticks = 0;                // run() returns after this many ticks (0: when stopped)
  u64 max_late_ticks = 100;         // fall this many periods behind and the server skips ahead
  // Output held for a client that reads slowly (bytes); beyond it output waits in the device.
  std::size_t max_pending = 65536;
  // Input read on while the device takes none, for the urgent bytes in it (bytes); beyond it
  // the client's writes wait in the kernel.
  std::size_t max_held = 4096;
  const std::atomic<bool>* stop_also = nullptr;  // a second stop flag (SignalStop::flag())
  // Called on each overrun with the tick's index and how late it started (µs).
  std::function<void(u64 tick, u64 late_us)> on_overrun = nullptr;
  // Called when output was lost, with the bytes lost since the last call. `connected` false:
  // discarded while no client was connected (told when the next one connects, and when run()
  // returns); true: dropped by the device while a client did not read (told the tick it
  // happens).
  std::function<void(u64 bytes, bool connected)> on_output_lost = nullptr;
};

struct DeviceServerStats {
  u64 ticks = 0;            // tick() calls
  u64 overruns = 0;         // ticks that started more than one period after their deadline
  u64 max_late_us = 0;      // the latest a tick started after its deadline
  u64 skipped_ticks = 0;    // periods skipped after falling max_late_ticks behind
  u64 bytes_in = 0;         // bytes fed to the device
  u64 bytes_out = 0;        // bytes written to a client
  u64 bytes_discarded = 0;  // output dropped because no client was connected
  u64 bytes_dropped = 0;    // output the device dropped while a client did not read it
  u64 input_waits = 0;      // times input was held back because the device's output was full
  u64 urgent_bytes = 0;     // urgent bytes handed on ahead of input held back
  u64 connects = 0;         // clients that connected
  u64 disconnects = 0;      // clients that hung up
  bool connected = false;   // a client is connected now
  u64 now_us = 0;           // device time of the last tick
};

class DeviceServer {
 public:
  DeviceServer(Device& device, ByteStream& stream, DeviceServerOptions options = {});
  DeviceServer(const DeviceServer&) = delete;
  DeviceServer& operator=(const DeviceServer&) = delete;

  // Runs until stop(), options.stop_also or options.max_ticks ticks. LinkError if the stream
  // fails. May be called again after it returns: device time restarts at 0, counters go on.
  void run();
  // Makes run() return soon (within a tick). Safe from any thread and from signal handlers.
  void stop() { stop_.store(true); }
  bool stop_requested() const;

  // Counters so far; safe to call from another thread while run() goes on.
  DeviceServerStats stats() const;
  // The tick period (ns; rounded: tick k is due at k * 1e9 / tick_hz ns exactly).
  u64 period_ns() const { return 1000000000ULL / options_.tick_hz; }

 private:
  void run_real_time();
  void run_fast();
  void update_connection(u64 now_us);
  void feed(const char* bytes, std::size_t n, u64 now_us);
  // Offers the input held back to the device; true when none is left.
  bool offer_input(u64 now_us);
  // Bytes read while input is held back: urgent ones to the device now, the rest held.
  void hold(const char* bytes, std::size_t n, u64 now_us);
  void do_tick(u64 tick_index);
  // Drains the device (up to max_pending) and writes; true if it took any output.
  bool flush_output();
  void report_discarded();
  u64 tick_time_ns(u64 k) const;

  Device& device_;
  ByteStream& stream_;
  DeviceServerOptions options_;
  std::atomic<bool> stop_{false};
  bool connected_ = false;
  std::string pending_;  // output not yet taken by the client
  std::string input_;    // input read but not yet taken by the device (its output was full)
  u64 discard_told_ = 0;  // bytes_discarded_ already told through on_output_lost
  u64 dropped_told_ = 0;  // the device's output_dropped() already told

  std::atomic<u64> ticks_{0}, overruns_{0}, max_late_us_{0}, skipped_{0};
  std::atomic<u64> bytes_in_{0}, bytes_out_{0}, bytes_discarded_{0}, bytes_dropped_{0};
  std::atomic<u64> input_waits_{0}, urgent_{0};
  std::atomic<u64> connects_{0}, disconnects_{0}, now_us_{0};
  std::atomic<bool> connected_now_{false};
};

}  // namespace tendril::link
