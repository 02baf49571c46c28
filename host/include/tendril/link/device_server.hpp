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
// hanging up (Pty::connected), tells the device, and drops output nobody is there to read.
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
  // Bytes received from the client (any split: a line may arrive in pieces).
  virtual void feed(const char* bytes, std::size_t n, u64 now_us) = 0;
  // One control cycle.
  virtual void tick(u64 now_us) = 0;
  // Moves up to `cap` bytes of pending output into `out`; returns the count (0: none).
  virtual std::size_t drain(char* out, std::size_t cap) = 0;
  // A client connected (true) or hung up (false). Output is discarded while none is there.
  virtual void connection_changed(bool connected, u64 now_us) {
    (void)connected;
    (void)now_us;
  }
};

struct DeviceServerOptions {
  u32 tick_hz = 1000;               // control rate (ticks per second of device time)
  bool fast = false;                // simulated time: ticks back to back, no sleeping
  u64 max_ticks = 0;                // run() returns after this many ticks (0: when stopped)
  u64 max_late_ticks = 100;         // fall this many periods behind and the server skips ahead
  std::size_t max_pending = 65536;  // output held for a client that reads slowly (bytes)
  const std::atomic<bool>* stop_also = nullptr;  // a second stop flag (SignalStop::flag())
  // Called on each overrun with the tick's index and how late it started (µs).
  std::function<void(u64 tick, u64 late_us)> on_overrun = nullptr;
};

struct DeviceServerStats {
  u64 ticks = 0;            // tick() calls
  u64 overruns = 0;         // ticks that started more than one period after their deadline
  u64 max_late_us = 0;      // the latest a tick started after its deadline
  u64 skipped_ticks = 0;    // periods skipped after falling max_late_ticks behind
  u64 bytes_in = 0;         // bytes fed to the device
  u64 bytes_out = 0;        // bytes written to a client
  u64 bytes_discarded = 0;  // output dropped: no client, or a client too slow to read it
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
  void do_tick(u64 tick_index);
  void flush_output();
  u64 tick_time_ns(u64 k) const;

  Device& device_;
  ByteStream& stream_;
  DeviceServerOptions options_;
  std::atomic<bool> stop_{false};
  bool connected_ = false;
  std::string pending_;  // output not yet taken by the client

  std::atomic<u64> ticks_{0}, overruns_{0}, max_late_us_{0}, skipped_{0};
  std::atomic<u64> bytes_in_{0}, bytes_out_{0}, bytes_discarded_{0};
  std::atomic<u64> connects_{0}, disconnects_{0}, now_us_{0};
  std::atomic<bool> connected_now_{false};
};

}  // namespace tendril::link
