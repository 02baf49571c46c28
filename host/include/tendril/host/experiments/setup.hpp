// The controller configurations the experiments compare and the `set` lines each run starts
// with, in one place so that the report can list every line and why it is there.
//
//   pd100   the paper's structure: section 7.9's PD (`set controller 1`) at the 100 Hz its Mega
//           loop reaches (section 9.6)
//   pid1k   Tendril's PID with velocity and acceleration feed-forward at 1 kHz
//   pid100  Tendril's PID at 100 Hz (the loop rate's share of the difference)
//
// A line marked temporary would loosen a monitor while the controller's tuning for the plant
// is unfinished; reports flag them. None is in force now.
#pragma once

#include <string>
#include <vector>

#include "tendril/host/experiments/bench.hpp"

namespace tendril::host::experiments {

struct LoopConfig {
  std::string id;      // "pd100", "pid1k", "pid100"
  std::string title;   // "paper's PD at 100 Hz"
  int controller = 0;  // the `controller` parameter: 0 Tendril PID, 1 the paper's PD
  int loop_hz = 1000;
};

LoopConfig paper_pd_100hz();
LoopConfig tendril_pid_1khz();
LoopConfig tendril_pid_100hz();

struct SetupLine {
  std::string line;  // "set link_timeout_ms 0"
  std::string why;
  bool temporary = false;
};

// What every run sends after power-up on this configuration: its structure, rate and gains,
// the link watchdog off (the bench is the host, in process, and never falls silent), and for
// the paper's PD the following-error limit it never had.
std::vector<SetupLine> setup_lines(const LoopConfig& c);

// Sends setup_lines(c) (and `extra` after them); throws ExperimentError on a refusal.
void apply_setup(Bench& b, const LoopConfig& c, const std::vector<SetupLine>& extra = {});

// The lines as a Markdown list for a report, temporary ones marked.
std::string setup_markdown(const std::vector<SetupLine>& lines);

}  // namespace tendril::host::experiments
