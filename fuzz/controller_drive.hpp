// How the controller targets read their input, and what they check of every controller: the
// input is the host's byte stream to the session (stream_check.hpp), with two additions:
//   - bytes 0x01..0x07 are not sent: each is an event of the fake plant (Rig::inject, the
//     target says which), at the input's position;
//   - after each line (CR or LF) the controller runs cycles_after(b) control cycles, b the
//     input's next byte (its first byte after the last line), at most k_cycle_budget in all:
//     a leading blank, the case of a word or an empty line changes how long a motion runs.
// drive() aborts (fail()) when
//   - Ctrl-X, an executed `estop` line, or one held behind a deferred reply does not latch the
//     emergency stop at once (Alarm, EmergencyStop the reason), or `estop` is not answered ok;
//   - after it, until an executed `clear`, a cycle leaves the alarm, another reason replaces
//     the emergency stop, or the drives are not stopped (Rig::stopped());
// and the Rig's cycle() checks the rest (outputs finite, setpoints within limits).
// A Rig provides:
//   Outcome receive(u8 b)   the byte to the session (StreamCheck::receive)
//   auto cycle()            one control cycle and the session's tick, with its checks; returns
//                           the held lines the tick executed (StreamCheck::tick)
//   void inject(u8 b, std::size_t i)   plant event b (0x01..0x07) at input position i
//   bool estop_latched()    Alarm with EmergencyStop latched
//   bool stopped()          the drives were stopped by the last cycle
//   static bool is_estop(const Ref&), is_clear(const Ref&)   the reference's verbs
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "stream_check.hpp"

namespace tendril::fuzz {

// Control cycles a whole input may run (at 1 kHz, 5 s of controller time): under the sanitizers
// a cycle of a continuous `move` on the LingXtend takes up to 0.3 ms, so an input takes at most
// some 3 s of CPU time (both scalar types), and a hang stands out against k_cpu_seconds.
constexpr std::uint32_t k_cycle_budget = 5000;
constexpr unsigned k_cpu_seconds = 20;

// Cycles after a line, from the next byte's low four bits: from none to a few seconds.
inline std::uint32_t cycles_after(std::uint8_t b) {
  static constexpr std::uint16_t k_cycles[16] = {0,  1,   2,   3,   5,   8,    13,   21,
                                                 50, 100, 200, 400, 800, 1500, 3000, 6000};
  return k_cycles[b & 15u];
}

inline bool is_plant_event(std::uint8_t b) {
  return b >= 0x01 && b <= 0x07;
}

template <typename Rig>
void drive(Rig& rig, const std::uint8_t* data, std::size_t size) {
  std::uint32_t budget = k_cycle_budget;
  bool estopped = false;  // an emergency stop sent and no clear executed since
  std::string last;       // the last line, for the failure message
  // An executed line: an estop answered ok and latched, a clear ends the watch.
  const auto executed = [&](const auto& ref, Status answer, const std::string& line) {
    if (Rig::is_estop(ref)) {
      if (answer != Status::Ok) fail("estop refused", line);
      if (!rig.estop_latched()) fail("estop did not latch the emergency stop", line);
      estopped = true;
    } else if (Rig::is_clear(ref)) {
      estopped = false;
    }
  };
  const auto run = [&](std::uint32_t n) {
    if (n > budget) n = budget;
    budget -= n;
    if (tracing() && n > 0) std::fprintf(stderr, "~ %u cycles\n", static_cast<unsigned>(n));
    for (std::uint32_t k = 0; k < n; ++k) {
      const auto held = rig.cycle();
      if (estopped) {
        if (!rig.estop_latched()) fail("a cycle left the emergency stop's alarm", last);
        if (!rig.stopped()) fail("the drives run after an emergency stop", last);
      }
      for (const auto& e : held) executed(e.ref, e.answer, "(a held line)");
    }
  };
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t b = data[i];
    if (is_plant_event(b)) {
      if (tracing()) std::fprintf(stderr, "~ plant event %u at %zu\n", b, i);
      rig.inject(b, i);
      continue;
    }
    const auto out = rig.receive(b);
    if (b == 0x18) {
      if (!rig.estop_latched()) fail("Ctrl-X did not latch the emergency stop", rig.pending());
      estopped = true;
    }
    if (!out.line_ended) continue;
    last = out.line;
    if (out.held && out.ref && Rig::is_estop(*out.ref)) {  // acts now, answered in its turn
      if (!rig.estop_latched()) fail("a held estop did not latch the emergency stop", last);
      estopped = true;
    }
    if (out.executed) executed(*out.ref, out.answer, last);
    run(cycles_after(data[(i + 1) % size]));
  }
}

}  // namespace tendril::fuzz
