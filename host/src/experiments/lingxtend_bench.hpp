// The LingXtend experiments' bench: a fresh virtual LingXtend arm on the in-process bus,
// calibrated at its power-up pose, driven line by line as a host would, recorded every
// control cycle from the simulated axes (the truth) and the controller (its view).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/lingxtend.hpp"
#include "tendril/sim/virtual_lingxtend.hpp"

namespace tendril::host::experiments::lx {

class LxBench {
 public:
  // The controller at `loop_hz` (0: its default, 1 kHz) and the master's SYNC every
  // `sync_us` (0: 5 ms).
  explicit LxBench(double loop_hz = 0, std::uint32_t sync_us = 0);

  // Sends `line` and runs until its final reply; the reply.
  std::string send(const std::string& line);
  // As send(); ExperimentError naming the line and the reply unless "ok".
  void must(const std::string& line);
  // Runs until the controller leaves Moving (at most max_s); "" or the alarm's line.
  std::string run_until_done(double max_s);
  void run_for(double s) { arm_.run_for(s); }

  // Records every cycle into `out` (nullptr: stop).
  void record(std::vector<Sample>* out) { rec_ = out; }
  // The true inputs and tip now, and their averages over `s` seconds of running.
  std::array<double, 6> true_inputs();
  Vec3d true_tip();
  std::array<double, 6> mean_inputs(double s);
  Vec3d mean_tip(double s);

  sim::VirtualLingxtend& arm() { return arm_; }
  double now_s() const { return static_cast<double>(arm_.now_us()) * 1e-6; }

 private:
  void on_cycle(const sim::LxCycleView& v);

  sim::VirtualLingxtend arm_;
  std::vector<Sample>* rec_ = nullptr;
  std::string alarm_;
};

}  // namespace tendril::host::experiments::lx
