// Timing of the firmware on the simulated Mega, from simavr's cycle counter: what runs in each
// control period and how long it takes, measured, not estimated.
//
//   cycle time      loop-busy pin (pins.hpp, D13) high to low: the real-time bytes and the
//                   controller's step, interrupts that preempt it included
//   start latency   the tick interrupt's entry to the cycle's start (the pin going high)
//   period          one cycle's start to the next: the tick period when the loop keeps up,
//                   longer when a cycle or a command overruns it
//   free time       cycles the core sleeps per period
//   interrupts      per vector: count, cycles in the routine (entry to reti), worst; for the
//                   encoders also the latency from the pin's edge to the routine's entry
//   stages          with profiling on: every MCU cycle of a period attributed to one stage by
//                   the function running (a shadow call stack follows call/ret/reti, so a
//                   function's callees count for it unless they have a stage of their own):
//                   encoders, target, IK, PID, PWM (the output stage and the bridges),
//                   monitors, FK, PID+FF+monitors (what the compiler inlined into the
//                   position cycle), the rest of the step, protocol, interrupts (tick, ADC,
//                   EEPROM), main loop, idle
//
// The stages are recognised by the demangled names of the image's functions (elf_image.hpp),
// so they follow the code wherever the compiler put it; code the compiler inlined counts for
// the function it was inlined into.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tendril/hil/elf_image.hpp"
#include "tendril/hil/mega_board.hpp"

namespace tendril::hil {

enum class Stage : u8 {
  Encoders = 0,
  Target,
  Ik,
  Pid,
  Pwm,
  Monitors,
  Fk,
  ControlLaw,  // position_cycle's own code: the PIDs, feed-forward and monitors inlined there
  StepOther,
  Protocol,
  Tick,
  OtherIsr,
  MainLoop,
  Idle,
  Count
};
constexpr std::size_t k_stage_count = static_cast<std::size_t>(Stage::Count);
const char* stage_name(Stage s);

// Median, 99th percentile, worst and mean of a set of cycle counts.
struct Summary {
  std::size_t count = 0;
  double mean = 0;
  u64 median = 0;
  u64 p99 = 0;
  u64 worst = 0;
};
Summary summarize(std::vector<u64> v);

struct IsrStats {
  u64 count = 0;
  u64 cycles = 0;  // total, entry to reti
  u64 worst = 0;
};

class CycleMonitor : public StepObserver {
 public:
  // Watches `board` (sets itself as its observer and follows the loop-busy pin). With
  // `profile`, keeps the shadow call stack and the per-stage budget (slower).
  CycleMonitor(MegaBoard& board, bool profile);
  ~CycleMonitor() override;
  CycleMonitor(const CycleMonitor&) = delete;
  CycleMonitor& operator=(const CycleMonitor&) = delete;

  // Forgets everything measured so far (e.g. after start-up), but the deepest stack.
  void clear();
  // An edge was put on external interrupt INTn's pin at `cycle` (for the latency).
  void edge_raised(u8 int_number, u64 cycle);

  // Samples kept per measure (older runs go on measuring the worst cases only).
  static constexpr std::size_t k_max_samples = 2000000;

  const std::vector<u64>& cycle_times() const { return cycle_times_; }
  u64 worst_cycle() const { return worst_cycle_; }
  // Deepest stack seen since the last reset (clear() keeps it): bytes below the top of SRAM.
  u16 peak_stack() const { return static_cast<u16>(k_ramend - lowest_sp_); }
  static constexpr u16 k_ramend = 0x21FF;
  u64 worst_encoder_latency() const { return worst_enc_latency_; }
  const std::vector<u64>& start_latencies() const { return start_latency_; }
  const std::vector<u64>& free_per_period() const { return free_; }
  const std::vector<u64>& period_lengths() const { return periods_; }
  const std::vector<u64>& encoder_latencies() const { return enc_latency_; }
  const std::array<IsrStats, MegaBoard::k_vector_count>& isr() const { return isr_; }
  // Per stage, its cycles in each complete period (profiling only).
  const std::array<std::vector<u64>, k_stage_count>& stage_cycles() const { return stages_; }
  bool profiling() const { return profile_; }
  // Longest stretch (cycles) without the loop-busy pin going high, i.e. the longest gap
  // between two cycle starts.
  u64 longest_gap() const { return longest_gap_; }

  // Profiling only: MCU cycles spent in each function itself (its callees apart) while the
  // loop-busy pin is high, keyed by the function's entry address; libgcc's helpers (names
  // starting with "__": the float operations) are keyed by helper and caller, so the float
  // work of each function shows. Address 0: code outside any call.
  struct FunctionKey {
    u32 function;
    u32 caller;  // for a helper: the function that called it; 0 otherwise
    bool operator<(const FunctionKey& o) const {
      return function != o.function ? function < o.function : caller < o.caller;
    }
  };
  const std::map<FunctionKey, u64>& function_cycles() const { return function_cycles_; }
  // The profile as lines "cycles-per-control-cycle name [<- caller]", largest first, the
  // first `count` of them, divided by `cycles` control cycles; then each libgcc helper called
  // from outside the helpers (the float operations): calls and MCU cycles (its own and its
  // callees') per control cycle, and cycles per call; then the longest control cycle's
  // functions the same way (MCU cycles in that cycle).
  std::string function_report(std::size_t count, u64 cycles) const;

  void on_step(const Step& s) override;
  void on_reset(u64 cycle) override;

 private:
  struct Frame {
    u32 ret;      // return address the frame's ret/reti goes back to
    Stage stage;  // where its cycles go
    bool isr;
    u8 vector;
    u64 entry;
    FunctionKey key{0, 0};  // the function running in this frame (profiling)
    u32 top_helper = 0;     // the libgcc helper a function called, this frame in it (or 0)
  };
  bool is_helper(u32 function_address);
  Stage stage_of(u32 function_address, Stage inherited);
  void busy_edge(bool high, u64 cycle);
  void end_period(u64 cycle);

  MegaBoard& board_;
  bool profile_;
  u16 busy_port_;
  u8 busy_mask_;
  std::vector<Frame> stack_;
  std::vector<std::pair<u32, Stage>> stage_cache_;  // function address -> stage (sorted)
  std::map<u32, bool> helper_cache_;                 // function address -> a libgcc helper
  std::map<FunctionKey, u64> function_cycles_;
  std::map<FunctionKey, u64> cycle_functions_;  // the control cycle running (or the last)
  std::map<FunctionKey, u64> worst_functions_;  // the longest control cycle so far
  struct HelperUse {
    u64 calls = 0;   // from outside any helper
    u64 cycles = 0;  // in it and the helpers it calls
  };
  std::map<u32, HelperUse> helper_use_;  // per helper entry address
  std::array<u64, k_stage_count> period_stage_{};
  std::array<std::vector<u64>, k_stage_count> stages_;
  std::array<IsrStats, MegaBoard::k_vector_count> isr_{};
  std::array<u64, 8> edge_at_{};  // per INTn: cycle of the oldest edge not yet served (0: none)
  std::vector<u64> cycle_times_, start_latency_, free_, periods_, enc_latency_;
  u64 worst_cycle_ = 0, worst_enc_latency_ = 0;
  u16 lowest_sp_ = k_ramend;
  u64 busy_since_ = 0;
  bool busy_ = false;
  u64 last_tick_entry_ = 0;
  u64 last_start_ = 0;
  u64 longest_gap_ = 0;
  u64 period_start_ = 0;
  u64 period_free_ = 0;
  u32 isr_depth_ = 0;
};

}  // namespace tendril::hil
