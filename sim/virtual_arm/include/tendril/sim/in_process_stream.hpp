// A byte stream straight into a VirtualArm, in the arm's simulated time.
//
// `tendril` commands given no serial port talk to an in-process simulated arm through this
// stream with the same LineClient they use for a real board. Writes go to the arm at its
// current time; a read that finds no output runs the arm forward, one control period at a
// time, until output appears or the read's timeout has passed in arm time. So a move that
// takes the arm 3 s completes in the fraction of a second the simulation needs.
#pragma once

#include <string>

#include "tendril/link/byte_stream.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::sim {

class InProcessStream : public link::ByteStream {
 public:
  explicit InProcessStream(VirtualArm& arm, std::string name = "simulated worm3dof (in-process)")
      : arm_(arm), name_(std::move(name)) {}

  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  const std::string& name() const override { return name_; }

 private:
  void write_all(const void* data, std::size_t n, link::Nanoseconds timeout) override;
  std::size_t write_some(const void* data, std::size_t n) override;
  std::size_t read_some(void* buf, std::size_t cap, link::Nanoseconds timeout) override;
  void check_open() const;

  VirtualArm& arm_;
  std::string name_;
  bool open_ = true;
};

}  // namespace tendril::sim
