// tendril-sim --arm lingxtend: the virtual LingXtend arm on pseudo-terminals (lingxtend_sim.cpp).
#pragma once

#include <string>
#include <vector>

namespace tendril::sim_app {

struct LingxtendSimArgs {
  std::string link_path;      // a symlink to the protocol pty ("" none)
  std::string can_link_path;  // a symlink to the servo bus's SLCAN pty ("" none)
  std::string bus = "slcan";  // "slcan": the master through the SLCAN pty; "sim": in-process
  bool calibrated = false;
  bool quiet = false;
  double loop_hz = 0;       // 0: the controller's default
  unsigned sync_us = 0;     // 0: the path's default
  unsigned tick_hz = 1000;  // DeviceServer ticks per second
  double base_speed_mm_s = 0;
  double base_yaw_rate_deg_s = 0;
  std::vector<std::string> silence;  // N@T
  std::vector<std::string> fault;    // N@T[:CODE]
  std::vector<std::string> storm;    // T[:MS]
  std::vector<std::string> bad_pdo;  // N@T
  std::vector<std::string> garble;   // T
};

// Runs until Ctrl-C or SIGTERM; the process's exit code.
int run_lingxtend(const LingxtendSimArgs& args);

}  // namespace tendril::sim_app
