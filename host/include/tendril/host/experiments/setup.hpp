// The controller configurations the experiments compare and the `set` lines each run starts
// with, in one place so that the report can list every line and why it is there.
//
//   pd100   the paper's structure: section 7.9's PD (`set controller 1`) at the 100 Hz its Mega
//           loop reaches (section 9.6)
//   pid1k   Tendril's PID with velocity and acceleration feed-forward at 1 kHz
//   pid100  Tendril's PID at 100 Hz (the loop rate's share of the difference)
//
// Lines marked temporary loosen a monitor that trips on the plant as it is tuned now; they
// are listed in every report and go once the controller's tuning for this plant lands.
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

// Which experiment a run belongs to: the collision experiment keeps the collision monitor
// armed, the others may loosen it.
enum class Purpose { Tracking, Hold, Collision, Repeatability };

// What every run sends after power-up, for this configuration and purpose: its structure and
// rate, the link watchdog off (the bench is the host, in process, and never falls silent), the
// paper's PD without the monitors it never had, and the temporary thresholds.
std::vector<SetupLine> setup_lines(const LoopConfig& c, Purpose p);

// Sends setup_lines(c, p) (and `extra` after them); throws ExperimentError on a refusal.
void apply_setup(Bench& b, const LoopConfig& c, Purpose p,
                 const std::vector<SetupLine>& extra = {});

// The lines as a Markdown list for a report, temporary ones marked.
std::string setup_markdown(const std::vector<SetupLine>& lines);

}  // namespace tendril::host::experiments
