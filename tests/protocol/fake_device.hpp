// A controller stand-in for the protocol tests and the fuzzers: it records every call the
// session makes, answers with replies and data set by the test, and queues events to push.
// The worm arm's request and report by default; Req and Report are another grammar's (the
// LingXtend's: lx::Request<T>, lx::StatusReport<T>). Also a sink that keeps the lines written
// and checks their framing.
#pragma once

#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "tendril/protocol/messages.hpp"

namespace tendril::protocol::test {

template <typename T, typename Req = Request<T>, typename Report = StatusReport<T>>
struct FakeDevice {
  // What the session asked.
  std::vector<Req> handled;
  std::vector<Realtime> realtime_bytes;
  mutable int status_calls = 0;

  // What it answers.
  Reply<T> reply{Status::Ok, Detail<T>{0, 0, 0}};
  Report report{};
  std::deque<Event<T>> events;
  std::vector<ParamInfo<T>> params{
      ParamInfo<T>{"kp_v_per_deg", "V/deg", T(200), T(0), T(500)},
      ParamInfo<T>{"max_speed_mm_s", "mm/s", T(50), T(1), T(120)},
      ParamInfo<T>{"filter_s", "s", T(0.002), T(0), T(0.1)},
      ParamInfo<T>{"encoder_counts", "", T(44), T(1), T(10000)},
  };
  const char* arm = "worm3dof";
  const char* firmware = "0.1.0";

  // Deferred replies (a grammar with held lines, session.hpp): with `defer` set, handle() leaves
  // its reply for later, and poll_reply() gives it at the `defer_polls`-th poll after.
  bool defer = false;
  int defer_polls = 0;

  Reply<T> handle(const Req& r, u32) {
    handled.push_back(r);
    if (defer) {
      deferring_ = true;
      waiting_ = true;
      polls_left_ = defer_polls;
      deferred_ = reply;
    }
    return reply;
  }
  bool take_deferred() {
    const bool d = deferring_;
    deferring_ = false;
    return d;
  }
  bool poll_reply(Reply<T>& r) {
    if (!waiting_ || polls_left_-- > 0) return false;
    waiting_ = false;
    r = deferred_;
    return true;
  }
  void realtime(Realtime b, u32) { realtime_bytes.push_back(b); }
  Report status() const {
    ++status_calls;
    return report;
  }
  bool poll_event(Event<T>& e) {
    if (events.empty()) return false;
    e = events.front();
    events.pop_front();
    return true;
  }
  usize param_count() const { return params.size(); }
  ParamInfo<T> param(usize i) const { return params.at(i); }
  bool find_param(const char* name, ParamInfo<T>& out) const {
    for (const ParamInfo<T>& p : params) {
      if (std::strcmp(p.name, name) == 0) {
        out = p;
        return true;
      }
    }
    return false;
  }
  const char* arm_name() const { return arm; }
  const char* version() const { return firmware; }
  T loop_hz() const { return T(100); }

 private:
  bool deferring_ = false;
  bool waiting_ = false;
  int polls_left_ = 0;
  Reply<T> deferred_{Status::Ok, Detail<T>{0, 0, 0}};
};

// Keeps each written line (without its CR LF); `framing_errors` counts writes that were not
// exactly one line ending in CR LF with printable ASCII before it.
struct LineSink {
  std::vector<std::string> lines;
  int framing_errors = 0;
  int reply_count = 0;

  void write(const char* s, usize n) {
    std::string line(s, n);
    if (n < 2 || line.substr(n - 2) != "\r\n") {
      ++framing_errors;
    } else {
      line.resize(n - 2);
    }
    for (char c : line) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
        ++framing_errors;
        break;
      }
    }
    reply_count += is_reply(line) ? 1 : 0;
    lines.push_back(line);
  }

  // Final replies (ok / error lines) so far.
  int replies() const { return reply_count; }
  static bool is_reply(const std::string& l) {
    return l == "ok" || l.rfind("ok*", 0) == 0 || l.rfind("error ", 0) == 0;
  }
};

}  // namespace tendril::protocol::test
