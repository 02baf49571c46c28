// Experiment 2: the power goes off in the middle of a move with a 1 kg payload, and the worm
// gears have to hold the arm (the paper's sections 2.5 and 9.1: the worm drives are not
// back-drivable, so the arm keeps its posture without power).
//
// A fresh arm carries 1 kg at the endpoint, starts a move, and half-way through the plant's
// 24 V supply is switched off (Plant::set_supply_on(false)). The motors coast to rest on their
// own friction; once they stand still the links ring out on the belts for a moment (the belts
// are springs, damping ratio about 0.2), and from `settle_s` after that nothing should move:
// the drift is the largest distance of the true endpoint from where it was at the start of the
// hold window (10 s; 1 s with --quick), and the same from the encoders. The
// coast from the cut to rest is reported apart, with what the controller said about it (its
// alarm and its status line) and the gap between its encoder view and the true endpoint (the
// belts stretched by the payload, which the encoders on the motor shafts cannot see).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"
#include "tendril/host/experiments/setup.hpp"

namespace tendril::host::experiments {

struct HoldOptions {
  bool quick = false;
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct HoldResult {
  LoopConfig config;
  double payload_kg = 1;
  std::string move_line;
  double cut_s = 0;   // when the supply went off
  double rest_s = 0;  // when every motor shaft had come to rest after it
  bool came_to_rest = false;
  double settle_s = 0.5;       // the belts' ring-out after rest, before the window
  double window_s = 0;         // the hold window, from rest_s + settle_s
  double ring_m = 0;           // largest endpoint movement during the ring-out
  double coast_m = 0;          // endpoint travel from the cut to rest
  double drift_m = 0;          // largest |p - p(window start)| in the window, true endpoint
  double encoder_drift_m = 0;  // the same as the encoders see it
  double window_start_s() const { return rest_s + settle_s; }
  double encoder_gap_m = 0;  // |encoder view - true endpoint| at the end
  std::string alarm;         // the alarm the controller raised ("" if none)
  bool alarmed = false;      // the controller was in alarm at some cycle after the cut
  double alarm_after_cut_s = 0;
  std::string status_line;  // its status line at the end
  std::vector<CycleRecord> records;
};

HoldResult run_hold_experiment(const HoldOptions& options);

}  // namespace tendril::host::experiments
