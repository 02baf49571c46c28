// A USB-CAN adapter speaking SLCAN (Lawicel), emulated on a pseudo-terminal in front of the
// simulated LingXtend bus: a master opening the pty's slave with can::SlcanBus talks to the
// virtual drives exactly as to a CAN-USB stick on /dev/ttyACM0.
//
// Commands served (each line ends in CR; a reply CR = OK, BELL = refused):
//   Sn     bit rate S0..S8, only while the channel is closed
//   O      open the channel (BELL when open already)      C   close it (BELL when closed)
//   V      "V1013": hardware 1.0, software 1.3             N   serial number "NSIM1"
//   F      status flags "Fhh" (open only): tx FIFO full when frames were refused since the last
//          F, data overrun when the receive queue overflowed (slcan_codec.hpp's bits)
//   Z0/Z1  receive timestamps off / on (4 hex digits of milliseconds, modulo 60000)
//   tiiildd.., Tiiiiiiiildd.., riiil, Riiiiiiiil   a frame to send (open only): "z" / "Z"
//          once queued on the bus, BELL when the bus refused it (queue full)
// Frames from the drives go to the pty as frame lines while the channel is open. A channel
// opened at a bit rate other than the bus's sees no frames and its frames are refused (on a
// real bus: error frames). A malformed line injected on the bus (inject_malformed) goes to the
// pty as it is; a bus disconnect() closes the pty (the client's reads fail, as when an adapter
// is unplugged).
//
// Time: the serving thread runs the simulated bus at `speed` times the wall clock (1: real
// time), since a client on a pty waits on the wall clock. While it runs, touch the bus only
// through with_bus(), which holds the thread off.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "tendril/can/slcan_codec.hpp"
#include "tendril/link/pty.hpp"
#include "tendril/sim/lingxtend/simulated_bus.hpp"

namespace tendril::sim::lingxtend {

struct SlcanAdapterStats {
  std::uint64_t commands = 0;    // lines received from the client
  std::uint64_t frames_in = 0;   // frame lines forwarded to the bus
  std::uint64_t frames_out = 0;  // frames written to the client
  std::uint64_t refused = 0;     // BELLs answered
};

class SlcanAdapter {
 public:
  // Serves `bus` (which must outlive the adapter) on a new pty, with a symbolic link at
  // `link_path` when not empty; starts the serving thread.
  explicit SlcanAdapter(SimulatedBus& bus, std::string link_path = "", double speed = 1.0);
  // Stops the thread and closes the pty.
  ~SlcanAdapter();
  SlcanAdapter(const SlcanAdapter&) = delete;
  SlcanAdapter& operator=(const SlcanAdapter&) = delete;

  // The path a client opens (the link if there is one, else the pty's slave).
  std::string client_path() const { return client_path_; }
  // Runs `f` on the bus with the serving thread held off.
  void with_bus(const std::function<void(SimulatedBus&)>& f);
  bool channel_open() const { return open_.load(); }
  SlcanAdapterStats stats() const;
  // Stops serving (the thread ends; the pty stays until destruction).
  void stop();

 private:
  void serve();
  void step(std::chrono::steady_clock::time_point now);
  void on_line(std::string_view line);
  void reply(std::string_view text);

  SimulatedBus& bus_;
  double speed_;
  std::unique_ptr<link::Pty> pty_;
  std::string client_path_;
  can::slcan::LineSplitter splitter_;
  mutable std::mutex mutex_;  // the bus and everything below
  std::atomic<bool> stop_{false}, open_{false};
  std::uint32_t bitrate_ = 0;  // the S command's, 0 before one
  bool timestamps_ = false;
  std::uint64_t dropped_seen_ = 0, overruns_seen_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
  std::uint64_t sim_start_us_ = 0;
  SlcanAdapterStats stats_;
  std::thread thread_;
};

}  // namespace tendril::sim::lingxtend
