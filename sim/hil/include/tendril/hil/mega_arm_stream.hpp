// A byte stream straight into the simulated Mega's USB serial port, in simulated time.
//
// The host's LineClient talks through it to the firmware running on the simulated ATmega2560
// exactly as through /dev/ttyACM0 to the board: writes go to UART0 at the arm's current time
// (the UART takes them at 115 200 baud); a read that finds no output runs the simulation
// forward, a millisecond at a time, until output appears or the read's timeout has passed in
// simulated time. Tests and benchmarks use it; tendril-hil puts the arm on a pty instead.
#pragma once

#include <string>

#include "tendril/hil/mega_arm.hpp"
#include "tendril/link/byte_stream.hpp"

namespace tendril::hil {

class MegaArmStream : public link::ByteStream {
 public:
  explicit MegaArmStream(MegaArm& arm, std::string name = "simulated Arduino Mega (simavr)")
      : arm_(arm), name_(std::move(name)) {}

  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  const std::string& name() const override { return name_; }

 private:
  void write_all(const void* data, std::size_t n, link::Nanoseconds timeout) override;
  std::size_t write_some(const void* data, std::size_t n) override;
  std::size_t read_some(void* buf, std::size_t cap, link::Nanoseconds timeout) override;
  void check_open() const;

  MegaArm& arm_;
  std::string name_;
  bool open_ = true;
};

}  // namespace tendril::hil
