// The measured cycle budget of the firmware (cycle_budget.hpp).
#include "tendril/hil/cycle_budget.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "tendril/hil/mega_arm_stream.hpp"
#include "tendril/link/line_client.hpp"
#include "tendril/link/link_error.hpp"

namespace tendril::hil {

namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr double k_cycles_per_us = MegaBoard::k_frequency_hz / 1e6;

IsrStats merged(const CycleMonitor& m, std::initializer_list<u8> vectors) {
  IsrStats s;
  for (u8 v : vectors) {
    const IsrStats& x = m.isr()[v];
    s.count += x.count;
    s.cycles += x.cycles;
    s.worst = std::max(s.worst, x.worst);
  }
  return s;
}

std::string us(double cycles) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", cycles / k_cycles_per_us);
  return b;
}

void row(std::ostringstream& o, const char* name, const Summary& s, const char* note = "") {
  char b[200];
  std::snprintf(b, sizeof b, "| %-22s | %9llu | %9llu | %9llu | %7s | %7s | %s\n", name,
                static_cast<unsigned long long>(s.median), static_cast<unsigned long long>(s.p99),
                static_cast<unsigned long long>(s.worst), us(static_cast<double>(s.median)).c_str(),
                us(static_cast<double>(s.worst)).c_str(), note);
  o << b;
}

}  // namespace

std::vector<std::string> mega_gain_settings() {
  return {"pid1_kp 7", "pid2_kp 7", "pid3_kp 7", "pid1_ki 10", "pid2_ki 10", "pid3_ki 10"};
}

CycleBudget measure_cycle_budget(const BudgetOptions& options) {
  CycleBudget b;
  b.options = options;
  MegaArmOptions ao;
  ao.elf = options.elf;
  ao.profile = options.profile;
  MegaArm arm(ao);
  b.size = arm.board().image().size();
  MegaArmStream stream(arm);
  link::LineClient client(stream);
  client.wait_event("boot", seconds(2));
  client.request_ok("set link_timeout_ms 0", seconds(2));
  client.request_ok("set loop_hz " + std::to_string(options.loop_hz), seconds(2));
  for (const std::string& v : options.settings) client.request_ok("set " + v, seconds(2));
  arm.run_for(0.15);  // the encoders must have been still for 100 ms
  client.request_ok("calibrate", seconds(2));
  // The settings are being written to the EEPROM (a whole image after an erased one: 0.7 s);
  // the budget is of the motion alone.
  arm.wait_eeprom(2.0);
  arm.run_for(0.05);
  arm.monitor().clear();
  const link::Response r = client.request(options.command, seconds(30));
  b.command_pause = arm.monitor().longest_gap();
  arm.monitor().clear();
  const double t0 = arm.now_s();
  if (!r.ok) {
    b.outcome = r.line;
    return b;
  }
  try {
    client.wait_event("motion_complete", std::chrono::duration_cast<link::Nanoseconds>(
                                             std::chrono::duration<double>(options.time_limit_s)));
    b.outcome = "motion_complete";
  } catch (const link::LinkError& e) {
    b.outcome = e.what();
  }
  b.motion_s = arm.now_s() - t0;
  const CycleMonitor& m = arm.monitor();
  b.cycle = summarize(m.cycle_times());
  b.start_latency = summarize(m.start_latencies());
  b.period = summarize(m.period_lengths());
  b.free = summarize(m.free_per_period());
  b.encoder_latency = summarize(m.encoder_latencies());
  for (std::size_t i = 0; i < k_stage_count; ++i) b.stages[i] = summarize(m.stage_cycles()[i]);
  b.encoder_isr = merged(m, {1, 2, 3, 4, 5, 6});
  b.tick_isr = merged(m, {47});
  b.uart_isr = merged(m, {25, 26});
  b.periods = m.period_lengths().size();
  b.peak_stack = m.peak_stack();
  if (options.profile && options.functions > 0) {
    b.function_profile = m.function_report(options.functions, m.cycle_times().size());
  }
  const u64 period_cycles = MegaBoard::k_frequency_hz / std::max<u32>(options.loop_hz, 1);
  b.overruns = static_cast<u64>(std::count_if(m.cycle_times().begin(), m.cycle_times().end(),
                                              [&](u64 c) { return c > period_cycles; }));
  return b;
}

std::string format_budget(const CycleBudget& b) {
  std::ostringstream o;
  const u64 period_cycles = MegaBoard::k_frequency_hz / std::max<u32>(b.options.loop_hz, 1);
  o << "Simulated ATmega2560 at 16 MHz (simavr), firmware " << b.options.elf << "\n";
  o << "Scenario: `" << b.options.command << "` at loop_hz " << b.options.loop_hz << " ("
    << period_cycles << " cycles a period)";
  for (const std::string& v : b.options.settings) o << ", " << v;
  o << ": " << b.outcome << " after " << b.motion_s << " s, " << b.periods << " cycles\n\n";
  o << "Per control cycle (cycle start to the next), MCU cycles:\n\n";
  o << "| stage                  |    median |       p99 |     worst | med. us | wst. us |\n";
  o << "|------------------------|-----------|-----------|-----------|---------|---------|\n";
  if (b.options.profile) {
    for (std::size_t i = 0; i < k_stage_count; ++i) {
      row(o, stage_name(static_cast<Stage>(i)), b.stages[i]);
    }
  }
  o << "\nTiming:\n\n";
  o << "| measure                |    median |       p99 |     worst | med. us | wst. us |\n";
  o << "|------------------------|-----------|-----------|-----------|---------|---------|\n";
  row(o, "control cycle (D13)", b.cycle);
  row(o, "tick to cycle start", b.start_latency);
  row(o, "cycle start to start", b.period);
  row(o, "free (sleep) / period", b.free);
  row(o, "encoder edge to ISR", b.encoder_latency);
  char line[256];
  auto isr = [&](const char* name, const IsrStats& s) {
    std::snprintf(line, sizeof line, "%s: %llu calls, %.0f cycles each on average, worst %llu\n",
                  name, static_cast<unsigned long long>(s.count),
                  s.count ? static_cast<double>(s.cycles) / static_cast<double>(s.count) : 0.0,
                  static_cast<unsigned long long>(s.worst));
    o << line;
  };
  o << "\n";
  isr("encoder interrupts", b.encoder_isr);
  isr("tick interrupt", b.tick_isr);
  isr("UART interrupts", b.uart_isr);
  std::snprintf(line, sizeof line,
                "command `%s` before the motion: the loop paused %.1f ms (%llu cycles)\n",
                b.options.command.c_str(), static_cast<double>(b.command_pause) / 16000.0,
                static_cast<unsigned long long>(b.command_pause));
  o << line;
  std::snprintf(line, sizeof line, "cycles longer than the period: %llu of %llu\n",
                static_cast<unsigned long long>(b.overruns),
                static_cast<unsigned long long>(b.cycle.count));
  o << line;
  const double worst_hz = b.cycle.worst ? 16e6 / static_cast<double>(b.cycle.worst) : 0;
  const double median_hz = b.cycle.median ? 16e6 / static_cast<double>(b.cycle.median) : 0;
  std::snprintf(line, sizeof line,
                "loop rate the controller cycle allows: %.0f Hz at its worst case, %.0f Hz at its "
                "median (the paper: about 100 Hz; target 1000 Hz = 16000 cycles)\n",
                worst_hz, median_hz);
  o << line;
  std::snprintf(line, sizeof line,
                "image: flash %u bytes (.text %u + .data %u), static RAM %u bytes (.data %u + "
                ".bss %u + .noinit %u) of 8192\n",
                b.size.flash(), b.size.text, b.size.data, b.size.static_ram(), b.size.data,
                b.size.bss, b.size.noinit);
  o << line;
  std::snprintf(line, sizeof line, "stack: %u bytes at its deepest, %d bytes of SRAM never used\n",
                b.peak_stack, 8192 - static_cast<int>(b.size.static_ram()) - b.peak_stack);
  o << line;
  if (!b.function_profile.empty()) {
    o << "\nMCU cycles per control cycle by function (its own; the float and other libgcc helpers it calls as one line):\n\n"
      << b.function_profile;
  }
  return o.str();
}

}  // namespace tendril::hil
