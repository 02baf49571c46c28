// The firmware's cycle budget, measured on the simulated Mega: one motion run end to end over
// the serial protocol, every control period profiled (cycle_monitor.hpp), and the figures the
// firmware documentation and the benchmark report.
//
// The run: power-up, `set link_timeout_ms 0` (nothing but the motion on the link, so that no
// status traffic distorts the budget), `set loop_hz`, any other settings, `calibrate`, a wait
// until the settings are written to the EEPROM, the motion command (its
// check before anything moves is timed apart: the longest pause between two cycles while the
// command was being handled), then every period until `event motion_complete`, an alarm, or
// the time limit.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tendril/hil/cycle_monitor.hpp"
#include "tendril/hil/elf_image.hpp"
#include "tendril/hil/mega_arm.hpp"

namespace tendril::hil {

// Gains for the Mega's loop: the controller's defaults are tuned for its 1 kHz loop without
// latency; at the Mega's 100 Hz, with its bridges written some 9 ms after its encoders are
// read, they make the arm oscillate. kp 7 V/deg and ki 10 V/(deg s) on every axis hold it
// (docs/firmware.md).
std::vector<std::string> mega_gain_settings();

struct BudgetOptions {
  std::string elf = default_firmware_elf();
  u32 loop_hz = 1000;
  std::string command = "run circle xy";
  std::vector<std::string> settings = mega_gain_settings();  // `set NAME VALUE` before calibrating
  double time_limit_s = 8;                                   // simulated, after the command's reply
  bool profile = true;                                       // per-stage figures (slower)
  std::size_t functions = 0;  // with profile: list this many functions by their own cycles
};

struct CycleBudget {
  BudgetOptions options;
  std::string outcome;      // "motion_complete", or the alarm's event line, or "time limit"
  double motion_s = 0;      // simulated time from the reply to the outcome
  u64 command_pause = 0;    // longest gap between two cycle starts while the command ran
  Summary cycle;            // loop-busy time per cycle (cycles)
  Summary start_latency;    // tick to cycle start (cycles)
  Summary period;           // tick to tick (cycles)
  Summary free;             // sleep per period (cycles)
  Summary encoder_latency;  // encoder edge to its interrupt (cycles)
  std::array<Summary, k_stage_count> stages{};  // per period (cycles)
  IsrStats encoder_isr, tick_isr, uart_isr;
  u64 periods = 0;
  u64 overruns = 0;  // periods whose cycle took longer than the period
  ImageSize size{};
  u16 peak_stack = 0;         // deepest stack seen (bytes below the top of SRAM)
  std::string function_profile;  // options.functions > 0: CycleMonitor::function_report()
};

// Runs the scenario; std::runtime_error if the firmware does not answer.
CycleBudget measure_cycle_budget(const BudgetOptions& options = {});

// The budget as text tables (stages, timing, sizes), with the achievable loop rate against the
// paper's 100 Hz.
std::string format_budget(const CycleBudget& b);

}  // namespace tendril::hil
