// The LingXtend controller on the fake servos (lingxtend_fake_servos.hpp), with the protocol
// session in front of it: what the controller tests drive.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lingxtend_fake_servos.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/controller/lingxtend_controller.hpp"
#include "tendril/protocol/lingxtend_grammar.hpp"
#include "tendril/protocol/session.hpp"

namespace tendril::controller::test {

struct Lines {
  std::vector<std::string> lines;
  void write(const char* s, usize n) {
    std::string l(s, n);
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.pop_back();
    lines.push_back(l);
  }
};

// Drive readings at the reference pose are offset by these (m, rad): calibrate must learn them.
constexpr double k_offsets[6] = {0.031, -0.047, 0.3, -0.2, 0.1, 0.5};

template <typename T>
struct LxRig {
  using Ctl = LingxtendController<T, FakeServos<T>>;
  FakeServos<T> hal;
  Ctl c{hal};
  Lines sink;
  protocol::Session<T, Ctl, Lines, protocol::lx::Grammar<T>> session{c, sink};
  u32 now = 0;
  u32 steps = 0;

  explicit LxRig(const lingxtend::Inputs<T>& at = lingxtend_reference_pose<T>()) {
    T q[6], off[6];
    for (int i = 0; i < 6; ++i) {
      q[i] = at[i];
      off[i] = static_cast<T>(k_offsets[i]);
    }
    hal.place(q, off);
    c.begin(now);
  }

  // The lines the controller answered to `line` (sent with its LF).
  std::vector<std::string> send(const std::string& line) {
    const std::size_t before = sink.lines.size();
    const std::string bytes = line + "\n";
    for (char ch : bytes) session.receive(static_cast<u8>(ch), now);
    return std::vector<std::string>(sink.lines.begin() + static_cast<long>(before),
                                    sink.lines.end());
  }
  // The final reply to `line`; a deferred one (`clear` waits for the drives) after the cycles
  // it takes, at most 5 s.
  std::string reply(const std::string& line) {
    const std::size_t before = sink.lines.size();
    send(line);
    for (u32 k = 0; session.reply_pending() && k < 5000000u / c.loop_period_us(); ++k) cycle();
    for (std::size_t i = sink.lines.size(); i > before; --i) {
      const std::string& l = sink.lines[i - 1];
      if (l == "ok" || l.rfind("error ", 0) == 0) return l;
    }
    return std::string();
  }

  // The test is the host: alive every cycle unless it plays a host that fell silent.
  bool host_silent = false;

  void cycle() {
    now += c.loop_period_us();
    if (!host_silent) c.link_activity(now);
    c.step(now);
    session.tick(now);
    ++steps;
  }
  // Runs for `s` seconds of controller time, calling f() after every cycle.
  template <typename F>
  void run(double s, F f) {
    const u32 n = static_cast<u32>(s * 1e6 / c.loop_period_us() + 0.5);
    for (u32 k = 0; k < n; ++k) {
      cycle();
      f();
    }
  }
  void run(double s) {
    run(s, [] {});
  }
  // Runs until the controller is no longer Moving (at most `max_s`), then `settle_s` more.
  template <typename F>
  bool run_until_idle(double max_s, double settle_s, F f) {
    const u32 n = static_cast<u32>(max_s * 1e6 / c.loop_period_us());
    for (u32 k = 0; k < n; ++k) {
      cycle();
      f();
      if (c.state() != protocol::State::Moving) {
        run(settle_s, f);
        return true;
      }
    }
    return false;
  }
  bool run_until_idle(double max_s = 20, double settle_s = 0.3) {
    return run_until_idle(max_s, settle_s, [] {});
  }

  // The plant's inputs (m, rad) and their tool tip (m).
  lingxtend::Inputs<T> plant() const {
    lingxtend::Inputs<T> q{};
    for (u8 i = 0; i < 6; ++i) q[i] = hal.input(i);
    return q;
  }
  Vec3<T> tip() const { return lingxtend::forward(c.model(), plant()).p_m; }

  bool has_line(const std::string& part) const {
    for (const std::string& l : sink.lines)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
};

inline std::string fmt(const char* f, double a, double b, double c) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a, b, c);
  return buf;
}

}  // namespace tendril::controller::test
