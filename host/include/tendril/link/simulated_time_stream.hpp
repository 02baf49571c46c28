// A byte stream straight into a simulated device, in the device's own simulated time.
//
// The line client talks through it to a simulated controller — the virtual arm, the firmware
// on the simulated Mega — exactly as through a serial port: writes go to the device at its
// current time; a read that finds no output runs the device forward, a step at a time, until
// output appears or the read's timeout has passed in simulated time. So a move that takes the
// arm 3 s completes in the fraction of a second the simulation needs.
//
// Bytes the device does not take at once (its reply buffer is full, or its input queue) wait
// in the stream, as in a pty's kernel buffer, and are offered again as reads drain output and
// run the device; urgent bytes (the emergency stop) pass them, as through DeviceServer.
//
// Sim is any link::Device that also tells its time and whether output waits:
//   std::size_t feed(const char*, std::size_t, u64 now_us);  void tick(u64 now_us);
//   std::size_t drain(char*, std::size_t);  u64 now_us() const;  bool has_output() const;
//   bool urgent(char) const;  void feed_urgent(char, u64 now_us);
#pragma once

#include <algorithm>
#include <string>

#include "tendril/link/byte_stream.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/port/types.hpp"

namespace tendril::link {

template <typename Sim>
class SimulatedTimeStream : public ByteStream {
 public:
  // A read with nothing to take runs `sim` forward step_us at a time (devices answer at
  // control cycles: 1 ms is one cycle of a 1 kHz loop).
  SimulatedTimeStream(Sim& sim, std::string name, u64 step_us = 1000)
      : sim_(sim), name_(std::move(name)), step_us_(step_us > 0 ? step_us : 1) {}

  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  const std::string& name() const override { return name_; }

 private:
  void check_open() const {
    if (!open_) throw LinkError(LinkError::Kind::HungUp, name_ + ": stream closed");
  }
  void write_all(const void* data, std::size_t n, Nanoseconds) override { write_some(data, n); }
  std::size_t write_some(const void* data, std::size_t n) override {
    check_open();
    held_.append(static_cast<const char*>(data), n);
    offer();
    // What the device did not take waits, but not its urgent bytes.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < held_.size(); ++i) {
      if (sim_.urgent(held_[i])) {
        sim_.feed_urgent(held_[i], sim_.now_us());
      } else {
        held_[kept++] = held_[i];
      }
    }
    held_.resize(kept);
    return n;
  }
  std::size_t read_some(void* buf, std::size_t cap, Nanoseconds timeout) override {
    check_open();
    const u64 wait_us = timeout.count() > 0 ? static_cast<u64>(timeout.count()) / 1000u : 0u;
    const u64 deadline_us = sim_.now_us() + wait_us;
    offer();
    while (!sim_.has_output() && sim_.now_us() < deadline_us) {
      sim_.tick(std::min(sim_.now_us() + step_us_, deadline_us));
      offer();
    }
    const std::size_t n = sim_.drain(static_cast<char*>(buf), cap);
    offer();
    return n;
  }
  // Gives the device what it takes of the held bytes.
  void offer() {
    if (held_.empty()) return;
    held_.erase(0, sim_.feed(held_.data(), held_.size(), sim_.now_us()));
  }

  Sim& sim_;
  std::string name_;
  u64 step_us_;
  bool open_ = true;
  std::string held_;  // written, not yet taken by the device
};

}  // namespace tendril::link
