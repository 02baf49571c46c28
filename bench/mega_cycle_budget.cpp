// tendril_mega_bench: the Arduino Mega firmware's cycle budget, measured cycle-accurately on the
// simulated ATmega2560 (sim/hil): per stage (encoders, target, IK, PID, PWM, monitors, FK,
// protocol, interrupts, idle), the control cycle, interrupt latency, free time, and the loop
// rate the worst case allows against the paper's 100 Hz. `./run bench` runs it at the
// controller's 1 kHz and at the paper's 100 Hz.
//
//   tendril_mega_bench [--loop-hz N]... [--command "run circle xy"] [--set "NAME VALUE"]...
//                      [--elf PATH] [--functions N]
//
// --functions N adds the N functions that take the most MCU cycles of a control cycle
// themselves, libgcc's float helpers listed per caller.
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "tendril/hil/cycle_budget.hpp"

int main(int argc, char** argv) {
  tendril::hil::BudgetOptions base;
  std::vector<tendril::u32> rates;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--loop-hz" && i + 1 < argc) {
      rates.push_back(static_cast<tendril::u32>(std::strtoul(argv[++i], nullptr, 10)));
    } else if (a == "--command" && i + 1 < argc) {
      base.command = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      base.settings.push_back(argv[++i]);
    } else if (a == "--functions" && i + 1 < argc) {
      base.functions = static_cast<std::size_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (a == "--elf" && i + 1 < argc) {
      base.elf = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::cout << "usage: tendril_mega_bench [--loop-hz N]... [--command TEXT] [--set \"NAME "
                   "VALUE\"]... [--elf PATH] [--functions N]\n";
      return 0;
    } else {
      std::cerr << "tendril_mega_bench: unknown argument '" << a << "' (try --help)\n";
      return 2;
    }
  }
  if (rates.empty()) rates = {1000, 100};
  try {
    for (const tendril::u32 hz : rates) {
      tendril::hil::BudgetOptions o = base;
      o.loop_hz = hz;
      std::cout << tendril::hil::format_budget(tendril::hil::measure_cycle_budget(o)) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "tendril_mega_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
