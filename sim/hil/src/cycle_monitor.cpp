// Cycle measurements and the per-stage profile of the simulated Mega (cycle_monitor.hpp).
#include "tendril/hil/cycle_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace tendril::hil {

namespace {

void keep(std::vector<u64>& v, u64 x) {
  if (v.size() < CycleMonitor::k_max_samples) v.push_back(x);
}

// ATmega2560 vector numbers (datasheet table 14-1).
constexpr u8 k_vector_int0 = 1;
constexpr u8 k_vector_int7 = 8;
constexpr u8 k_vector_usart0_rx = 25;
constexpr u8 k_vector_usart0_udre = 26;
constexpr u8 k_vector_timer5_compa = 47;

constexpr u16 k_op_ret = 0x9508;
constexpr u16 k_op_reti = 0x9518;
constexpr u16 k_op_icall = 0x9509;
constexpr u16 k_op_eicall = 0x9519;

bool is_call(u16 op) {
  return (op & 0xFE0E) == 0x940E;
}  // 32-bit CALL
bool is_rcall(u16 op) {
  return (op & 0xF000) == 0xD000;
}

struct Rule {
  Stage stage;
  const char* text;
};

// First match wins; a function without a match runs in its caller's stage.
constexpr Rule k_rules[] = {
    {Stage::Pid, "control::Pid<"},
    {Stage::Pid, "control::PaperPid<"},
    {Stage::Ik, "worm3dof::inverse<"},
    {Stage::Ik, "worm3dof::detail::ik_"},
    {Stage::Fk, "worm3dof::forward<"},
    {Stage::Encoders, "firmware::encoders::"},
    {Stage::Encoders, "::measure()"},
    {Stage::Encoders, "check_encoder_jumps"},
    {Stage::Encoders, "max_plausible_counts"},
    {Stage::Encoders, "joints_from_control"},
    {Stage::Pwm, "firmware::bridges::"},
    {Stage::Pwm, "::output_stage("},
    {Stage::Pwm, "hbridge_command"},
    {Stage::Pwm, "worm_bridge_commands"},
    {Stage::Monitors, "check_following_error"},
    {Stage::Monitors, "check_soft_limits"},
    {Stage::Monitors, "StallMonitor"},
    {Stage::Monitors, "CollisionMonitor"},
    {Stage::Monitors, "SpeedMonitor"},
    {Stage::Monitors, "LinkWatchdog"},
    {Stage::Target, "ActiveMotion"},
    {Stage::Target, "CartesianTrajectory"},
    {Stage::Target, "evaluate_target"},
    {Stage::Target, "PointMode"},
    {Stage::Target, "FeedScale"},
    {Stage::Target, "tendril::motion::"},
    {Stage::Protocol, "tendril::protocol::"},
    {Stage::Protocol, "firmware::uart::"},
    {Stage::Protocol, "UartSink"},
    {Stage::Protocol, "MainLoop::receive"},
    {Stage::Protocol, "send_status_requests"},
    {Stage::ControlLaw, "::position_cycle("},
    {Stage::ControlLaw, "::jog_cycle("},
    {Stage::StepOther, "::step(unsigned long)"},
};

Stage isr_stage(u8 vector) {
  if (vector >= k_vector_int0 && vector <= k_vector_int7) return Stage::Encoders;
  if (vector == k_vector_usart0_rx || vector == k_vector_usart0_udre) return Stage::Protocol;
  if (vector == k_vector_timer5_compa) return Stage::Tick;
  return Stage::OtherIsr;
}

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Encoders:
      return "encoders";
    case Stage::Target:
      return "target";
    case Stage::Ik:
      return "IK";
    case Stage::Pid:
      return "PID";
    case Stage::Pwm:
      return "PWM";
    case Stage::Monitors:
      return "monitors";
    case Stage::Fk:
      return "FK";
    case Stage::ControlLaw:
      return "PID+FF+monitors";
    case Stage::StepOther:
      return "step (rest)";
    case Stage::Protocol:
      return "protocol";
    case Stage::Tick:
      return "tick ISR";
    case Stage::OtherIsr:
      return "ADC/EEPROM ISRs";
    case Stage::MainLoop:
      return "main loop";
    case Stage::Idle:
      return "idle (sleep)";
    case Stage::Count:
      break;
  }
  return "?";
}

Summary summarize(std::vector<u64> v) {
  Summary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = static_cast<double>(std::accumulate(v.begin(), v.end(), u64{0})) /
           static_cast<double>(v.size());
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * v.size())) - 1)];
  s.worst = v.back();
  return s;
}

CycleMonitor::CycleMonitor(MegaBoard& board, bool profile)
    : board_(board),
      profile_(profile),
      busy_port_(firmware::pins::port_address(firmware::pins::loop_busy().port)),
      busy_mask_(firmware::pins::mask(firmware::pins::loop_busy())) {
  board_.set_observer(this);
}

CycleMonitor::~CycleMonitor() {
  board_.set_observer(nullptr);
}

void CycleMonitor::clear() {
  cycle_times_.clear();
  start_latency_.clear();
  free_.clear();
  periods_.clear();
  enc_latency_.clear();
  for (auto& s : stages_) s.clear();
  function_cycles_.clear();
  cycle_functions_.clear();
  worst_functions_.clear();
  helper_use_.clear();
  isr_ = {};
  longest_gap_ = 0;
  worst_cycle_ = 0;
  worst_enc_latency_ = 0;
  period_start_ = 0;
  period_free_ = 0;
  period_stage_ = {};
}

void CycleMonitor::edge_raised(u8 int_number, u64 cycle) {
  if (int_number < edge_at_.size() && edge_at_[int_number] == 0) edge_at_[int_number] = cycle;
}

void CycleMonitor::busy_edge(bool high, u64 cycle) {
  if (high) {
    if (busy_) return;
    busy_ = true;
    busy_since_ = cycle;
    cycle_functions_.clear();
    if (last_tick_entry_ != 0 && cycle >= last_tick_entry_) {
      keep(start_latency_, cycle - last_tick_entry_);
    }
    if (last_start_ != 0) longest_gap_ = std::max(longest_gap_, cycle - last_start_);
    last_start_ = cycle;
    end_period(cycle);
  } else if (busy_) {
    busy_ = false;
    keep(cycle_times_, cycle - busy_since_);
    if (profile_ && cycle - busy_since_ > worst_cycle_) worst_functions_ = cycle_functions_;
    worst_cycle_ = std::max(worst_cycle_, cycle - busy_since_);
  }
}

void CycleMonitor::end_period(u64 cycle) {
  if (period_start_ != 0) {
    keep(periods_, cycle - period_start_);
    keep(free_, period_free_);
    if (profile_) {
      for (std::size_t i = 0; i < k_stage_count; ++i) keep(stages_[i], period_stage_[i]);
    }
  }
  period_start_ = cycle;
  period_free_ = 0;
  period_stage_ = {};
}

Stage CycleMonitor::stage_of(u32 address, Stage inherited) {
  // Commands run from the protocol count as protocol, whatever they call.
  if (inherited == Stage::Protocol) return inherited;
  auto it = std::lower_bound(stage_cache_.begin(), stage_cache_.end(), address,
                             [](const auto& e, u32 a) { return e.first < a; });
  if (it != stage_cache_.end() && it->first == address) {
    return it->second == Stage::Count ? inherited : it->second;
  }
  Stage found = Stage::Count;
  if (const ElfSymbol* f = board_.image().function_at(address)) {
    for (const Rule& r : k_rules) {
      if (f->name.find(r.text) != std::string::npos) {
        found = r.stage;
        break;
      }
    }
  }
  stage_cache_.insert(it, {address, found});
  return found == Stage::Count ? inherited : found;
}

void CycleMonitor::on_step(const Step& s) {
  // The loop-busy pin, watched in its PORT register after every instruction (exact to the
  // instruction that writes it).
  const bool busy_pin = (board_.reg8(busy_port_) & busy_mask_) != 0;
  const u16 sp = board_.stack_pointer();
  if (sp < lowest_sp_ && sp > 0x200) lowest_sp_ = sp;
  if (busy_pin != busy_) busy_edge(busy_pin, s.cycle + s.cycles);
  const Stage here = stack_.empty() ? Stage::MainLoop : stack_.back().stage;
  if (s.slept) {
    period_free_ += s.cycles;
    period_stage_[static_cast<std::size_t>(Stage::Idle)] += s.cycles;
  } else {
    if (profile_) {
      period_stage_[static_cast<std::size_t>(here)] += s.cycles;
      if (busy_) {
        const FunctionKey k = stack_.empty() ? FunctionKey{0, 0} : stack_.back().key;
        function_cycles_[k] += s.cycles;
        cycle_functions_[k] += s.cycles;
        if (!stack_.empty() && stack_.back().top_helper != 0)
          helper_use_[stack_.back().top_helper].cycles += s.cycles;
      }
    }
    const u16 op = s.opcode;
    if (op == k_op_reti || (profile_ && op == k_op_ret)) {
      // Back to s.pc_next: drop frames down to the one that returns there.
      while (!stack_.empty()) {
        const Frame f = stack_.back();
        stack_.pop_back();
        if (f.isr) {
          IsrStats& st = isr_[f.vector];
          const u64 d = s.cycle + s.cycles - f.entry;
          ++st.count;
          st.cycles += d;
          st.worst = std::max(st.worst, d);
        }
        if (f.ret == s.pc_next) break;
      }
    } else if (profile_ && (is_call(op) || is_rcall(op) || op == k_op_icall || op == k_op_eicall)) {
      const u32 ret = s.pc + (is_call(op) ? 4u : 2u);
      // A helper called by a helper counts for the function that called the first one.
      const u32 caller = stack_.empty()                 ? 0u
                         : stack_.back().key.caller != 0 ? stack_.back().key.caller
                                                         : stack_.back().key.function;
      const bool helper = is_helper(s.pc_next);
      const FunctionKey key{s.pc_next, helper ? caller : 0u};
      u32 top = stack_.empty() ? 0u : stack_.back().top_helper;
      if (helper && top == 0) {
        top = s.pc_next;
        if (busy_) ++helper_use_[top].calls;
      }
      if (!helper) top = 0;
      stack_.push_back(Frame{ret, stage_of(s.pc_next, here), false, 0, 0, key, top});
    }
  }
  if (s.interrupt) {
    const u64 entry = s.cycle + s.cycles;
    stack_.push_back(Frame{s.pc_next, isr_stage(s.vector), true, s.vector, entry,
                           FunctionKey{s.pc_next, 0}});
    if (s.vector >= k_vector_int0 && s.vector <= k_vector_int7) {
      u64& at = edge_at_[s.vector - k_vector_int0];
      if (at != 0) {
        keep(enc_latency_, entry - at);
        worst_enc_latency_ = std::max(worst_enc_latency_, entry - at);
        at = 0;
      }
    } else if (s.vector == k_vector_timer5_compa) {
      last_tick_entry_ = entry;
    }
  }
}

bool CycleMonitor::is_helper(u32 address) {
  auto it = helper_cache_.find(address);
  if (it != helper_cache_.end()) return it->second;
  const ElfSymbol* f = board_.image().function_at(address);
  const bool h = f != nullptr && f->name.rfind("__", 0) == 0;
  helper_cache_[address] = h;
  return h;
}

std::string CycleMonitor::function_report(std::size_t count, u64 cycles) const {
  auto name = [&](u32 a) -> std::string {
    if (a == 0) return "(main loop)";
    const ElfSymbol* f = board_.image().function_at(a);
    std::string n = f ? f->name : "?";
    if (n.size() > 110) n = n.substr(0, 110) + "...";
    return n;
  };
  // The first `count` functions of a profile, largest first, divided by `per`; the helpers
  // merged per caller: "float arithmetic" of that function.
  auto listing = [&](const std::map<FunctionKey, u64>& profile, double per, const char* what) {
    std::map<FunctionKey, u64> merged;
    u64 total = 0;
    for (const auto& [k, c] : profile) {
      merged[k.caller != 0 ? FunctionKey{1, k.caller} : k] += c;
      total += c;
    }
    std::vector<std::pair<u64, FunctionKey>> v;
    for (const auto& [k, c] : merged) v.push_back({c, k});
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string out;
    char b[80];
    std::snprintf(b, sizeof b, "%9.0f  (all, %s)\n", static_cast<double>(total) / per, what);
    out += b;
    for (std::size_t i = 0; i < v.size() && i < count; ++i) {
      std::snprintf(b, sizeof b, "%9.0f  ", static_cast<double>(v[i].first) / per);
      if (v[i].second.caller != 0) {
        out += b + std::string("float/libgcc helpers <- ") + name(v[i].second.caller);
      } else {
        out += b + name(v[i].second.function);
      }
      out += "\n";
    }
    return out;
  };
  const double per = cycles ? static_cast<double>(cycles) : 1.0;
  std::string out = listing(function_cycles_, per, "per control cycle");
  std::vector<std::pair<u64, u32>> h;
  for (const auto& [a, u] : helper_use_) h.push_back({u.cycles, a});
  std::sort(h.begin(), h.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  out += "\nlibgcc helpers called from the code (calls and MCU cycles per control cycle, cycles "
         "per call, their own callees included):\n\n";
  for (const auto& [c, a] : h) {
    const HelperUse& u = helper_use_.at(a);
    char l[160];
    std::snprintf(l, sizeof l, "%9.1f calls %9.0f cycles %6.0f per call  %s\n",
                  static_cast<double>(u.calls) / per, static_cast<double>(c) / per,
                  u.calls ? static_cast<double>(c) / static_cast<double>(u.calls) : 0.0,
                  name(a).c_str());
    out += l;
  }
  out += "\nThe longest control cycle by function (MCU cycles):\n\n";
  out += listing(worst_functions_, 1.0, "the longest control cycle");
  return out;
}

void CycleMonitor::on_reset(u64) {
  stack_.clear();
  lowest_sp_ = k_ramend;
  busy_ = false;
  edge_at_ = {};
  last_tick_entry_ = 0;
  last_start_ = 0;
  period_start_ = 0;
}

}  // namespace tendril::hil
