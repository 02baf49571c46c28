// What every fuzz target checks of the protocol session, whichever grammar and device: the
// input is the byte stream a host sends, fed one byte at a time to a Session whose device is
// wrapped in a Recorder, and StreamCheck aborts (fail()) when
//   - a line that ends (CR or LF) does not get exactly one final reply (ok/error), unless it is
//     empty or blank once its real-time bytes are taken out; or anything else writes one. The
//     reply comes at once or, while another reply is deferred (the LingXtend's `clear`), in
//     its turn after that one (StreamCheck models the held lines);
//   - handle() is not called exactly for the lines the grammar's reference parser accepts as a
//     command for the controller, once, in order, with the same verb, selector and numbers;
//   - a real-time byte other than '?', or an `estop` line held behind a deferred reply, does
//     not reach realtime() once at once, or '?' does not write one status line;
//   - the reply to an executed line is not the controller's (ok exactly when it answered Ok);
//   - a written line is not one line of printable ASCII ending in CR LF, no longer than the
//     line buffer, with a correct checksum when it carries one.
// With TENDRIL_FUZZ_TRACE set, every line received and written is printed to stderr ("> ",
// "< "): how a failing input is read when it is replayed. fuzz/README.md describes the targets.
#pragma once

#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fake_device.hpp"
#include "lingxtend_reference_parser.hpp"
#include "reference_parser.hpp"
#include "tendril/protocol/lingxtend_grammar.hpp"
#include "tendril/protocol/session.hpp"

namespace tendril::fuzz {

using protocol::test::LineSink;

[[noreturn]] inline void fail(const char* what, const std::string& line) {
  std::fprintf(stderr, "invariant broken: %s\nline: '%s'\n", what, line.c_str());
  std::abort();
}

// A hang is an input that takes more than `seconds` of CPU time (the process's, not the wall
// clock's: the campaign runs at nice 19 beside other builds, which can stretch a second of CPU
// to a minute of wall time, past libFuzzer's -timeout). While a CpuLimit lives, a profiling
// timer aborts the run there, and libFuzzer keeps the input as a crash with the stack.
class CpuLimit {
 public:
  explicit CpuLimit(unsigned seconds) {
    static const bool installed = [] {
      struct sigaction a {};
      a.sa_handler = [](int) {
        static const char k_msg[] = "hang: the input ran past its CPU-time limit\n";
        (void)!::write(2, k_msg, sizeof(k_msg) - 1);
        std::abort();
      };
      return sigaction(SIGPROF, &a, nullptr) == 0;
    }();
    (void)installed;
    set(seconds);
  }
  ~CpuLimit() { set(0); }
  CpuLimit(const CpuLimit&) = delete;
  CpuLimit& operator=(const CpuLimit&) = delete;

 private:
  static void set(unsigned seconds) {
    itimerval t{};
    t.it_value.tv_sec = seconds;
    setitimer(ITIMER_PROF, &t, nullptr);
  }
};

// A value from one input byte: ordinary, extreme, or not finite, so that every formatting path
// sees it.
template <typename T>
T value_from(std::uint8_t b) {
  switch (b % 8) {
    case 0:
      return std::numeric_limits<T>::quiet_NaN();
    case 1:
      return std::numeric_limits<T>::infinity();
    case 2:
      return -std::numeric_limits<T>::max();
    case 3:
      return std::numeric_limits<T>::denorm_min();
    default:
      return static_cast<T>(static_cast<int>(b) - 128) * T(7.25);
  }
}

// A result code from one input byte: each of them, Ok more often.
inline Status status_from(std::uint8_t b) {
  static constexpr Status k_codes[32] = {
      Status::Ok,           Status::InvalidArgument,  Status::ConstraintViolated,
      Status::OutOfReach,   Status::JointLimit,       Status::Singular,
      Status::Infeasible,   Status::UnknownCommand,   Status::QueueFull,
      Status::NotAllowed,   Status::NotCalibrated,    Status::UnknownParameter,
      Status::AlarmLatched, Status::EmergencyStop,    Status::SoftLimit,
      Status::SpeedLimit,   Status::FollowingError,   Status::Stall,
      Status::Collision,    Status::LinkTimeout,      Status::ParamsCorrupt,
      Status::ParamsVersion, Status::EncoderImplausible, Status::LoopOverrun,
      Status::WatchdogReset, Status::ServoTimeout,    Status::ServoFault,
      Status::BusOverload,  Status::MalformedFrame,   Status::Ok,
      Status::Ok,           Status::Ok};
  return k_codes[b % 32];
}

// An event's code. UnknownParameter is left out: no controller sends it as an event, and
// format_event does not handle it (fuzz/README.md, "Findings").
inline Status event_status(std::uint8_t b) {
  const Status s = status_from(b);
  return s == Status::UnknownParameter ? Status::LinkTimeout : s;
}

// A detail for code s: index -2..17 (none, every joint, axis and acceleration, out of range).
// A ServoFault's value is an EMCY code, 0..0xffff: the LingXtend formatter converts it to u16
// and does not check its range (fuzz/README.md, "Findings").
template <typename T>
protocol::Detail<T> detail_from(Status s, std::uint8_t a, std::uint8_t b) {
  const T value = s == Status::ServoFault ? static_cast<T>(a * 257 + b) : value_from<T>(b);
  return protocol::Detail<T>{static_cast<i8>(a % 20 - 2), value, value_from<T>(a)};
}

// The lines written from index `from` on: framed, short enough, correctly checksummed.
inline void check_written(const LineSink& sink, std::size_t from, const std::string& line) {
  if (sink.framing_errors != 0) fail("a written line is not one line of printable ASCII", line);
  for (std::size_t i = from; i < sink.lines.size(); ++i) {
    const std::string& l = sink.lines[i];
    if (l.empty() || l.size() > protocol::k_max_out_line + 3) {
      fail("written line empty or too long", l);
    }
    const std::size_t star = l.rfind('*');
    if (star != std::string::npos && star + 3 == l.size()) {
      unsigned x = 0;
      for (std::size_t k = 0; k < star; ++k) x ^= static_cast<unsigned char>(l[k]);
      if (x != std::stoul(l.substr(star + 1), nullptr, 16)) fail("wrong checksum sent", l);
    }
  }
}

// Whether a request's name and numbers are the reference's.
template <typename Q, typename R>
bool same_args(const Q& q, const R& r) {
  if (q.argc != r.args.size() || std::string(q.name) != r.name) return false;
  for (std::size_t k = 0; k < r.args.size(); ++k) {
    if (!protocol::test::same_number(q.arg[k], r.args[k])) return false;
  }
  return true;
}

// Whether a word of the line is a number just past T's largest finite value, which T rounds
// to that value (up to half an ulp above it) but parse_number<T> refuses (fuzz/README.md,
// "Findings"). The oracles follow the parser there until it is fixed, so that the targets run
// on.
template <typename T>
bool has_edge_number(const std::string& line) {
  const long double max = std::numeric_limits<T>::max();
  const long double half_ulp = sizeof(T) == sizeof(float) ? 0x1p103L : 0x1p970L;
  std::size_t i = 0;
  while (i < line.size()) {
    const std::size_t j = line.find_first_of(" \t*", i);
    const std::string w = line.substr(i, j == std::string::npos ? std::string::npos : j - i);
    i = j == std::string::npos ? line.size() : j + 1;
    double ignored = 0;
    if (w.empty() || !protocol::test::reference_number<T>(w, ignored)) continue;
    const long double v = std::fabs(std::strtold(w.c_str(), nullptr));
    if (v > max && v < max + half_ulp) return true;
  }
  return false;
}

// The reference's reading of a line, but for has_edge_number<T>().
template <typename T, typename Ref>
std::optional<Ref> follow_edge(std::optional<Ref> r, const std::string& line) {
  if (r && has_edge_number<T>(line)) return std::nullopt;
  return r;
}

// The worm grammar's oracle (tests/protocol/reference_parser.hpp).
struct WormOracle {
  using Ref = protocol::test::ReferenceRequest;
  template <typename T>
  static std::optional<Ref> parse(const std::string& line) {
    return follow_edge<T>(protocol::test::reference_parse<T>(line), line);
  }
  static bool by_session(const Ref& r) { return protocol::test::answered_by_session(r.verb); }
  static bool is_estop(const Ref& r) { return r.verb == protocol::Verb::Estop; }
  template <typename T>
  static bool same(const protocol::Request<T>& q, const Ref& r) {
    return q.verb == r.verb && q.selector == r.selector && q.direction == r.direction &&
           same_args(q, r);
  }
};

// The LingXtend grammar's oracle (tests/protocol/lingxtend_reference_parser.hpp).
struct LingxtendOracle {
  using Ref = protocol::lx::test::ReferenceRequest;
  template <typename T>
  static std::optional<Ref> parse(const std::string& line) {
    return follow_edge<T>(protocol::lx::test::reference_parse<T>(line), line);
  }
  static bool by_session(const Ref& r) { return protocol::lx::test::answered_by_session(r.verb); }
  static bool is_estop(const Ref& r) { return r.verb == protocol::lx::Verb::Estop; }
  template <typename T>
  static bool same(const protocol::lx::Request<T>& q, const Ref& r) {
    return q.verb == r.verb && q.selector == r.selector && same_args(q, r);
  }
};

// The session's Device: forwards every call to `device` and records the requests, the answers,
// the deferred replies and the real-time calls.
template <typename T, typename Device, typename Grammar>
struct Recorder {
  Device& device;
  std::vector<typename Grammar::Request> handled;
  std::vector<Status> answers;  // handle()'s answer to each request
  std::vector<bool> deferred;   // ... whether its reply was deferred
  std::size_t realtime_calls = 0;
  std::size_t polled = 0;  // deferred replies given
  Status last_polled = Status::Ok;

  protocol::Reply<T> handle(const typename Grammar::Request& r, u32 now_us) {
    handled.push_back(r);
    const protocol::Reply<T> reply = device.handle(r, now_us);
    answers.push_back(reply.status);
    deferred.push_back(false);
    return reply;
  }
  bool take_deferred()
    requires requires(Device& d) { d.take_deferred(); }
  {
    const bool d = device.take_deferred();
    if (d) deferred.back() = true;
    return d;
  }
  bool poll_reply(protocol::Reply<T>& r)
    requires requires(Device& d) { d.poll_reply(r); }
  {
    if (!device.poll_reply(r)) return false;
    ++polled;
    last_polled = r.status;
    return true;
  }
  void realtime(protocol::Realtime b, u32 now_us) {
    ++realtime_calls;
    device.realtime(b, now_us);
  }
  typename Grammar::Report status() const { return device.status(); }
  bool poll_event(protocol::Event<T>& e) { return device.poll_event(e); }
  usize param_count() const { return device.param_count(); }
  protocol::ParamInfo<T> param(usize i) const { return device.param(i); }
  bool find_param(const char* name, protocol::ParamInfo<T>& out) const {
    return device.find_param(name, out);
  }
  const char* arm_name() const { return device.arm_name(); }
  const char* version() const { return device.version(); }
  T loop_hz() const { return device.loop_hz(); }
};

// Whether to print the lines (TENDRIL_FUZZ_TRACE set).
inline bool tracing() {
  static const bool on = std::getenv("TENDRIL_FUZZ_TRACE") != nullptr;
  return on;
}

// A sink that also prints each line when tracing.
struct TraceSink : LineSink {
  void write(const char* s, usize n) {
    LineSink::write(s, n);
    if (tracing()) std::fprintf(stderr, "< %s\n", lines.back().c_str());
  }
};

// A session on `device` and the checks above, byte by byte. For a grammar whose replies may be
// deferred (held_lines > 0) it models the session: a line that arrives while a reply is
// outstanding is held (up to held_lines, the rest refused with 403 in their turn), an `estop`
// among them reaches realtime() at once, and when tick() gives the deferred reply the held
// lines are executed in order, each with its one reply, until one defers again.
template <typename T, typename Device, typename Grammar, typename Oracle>
class StreamCheck {
 public:
  using Rec = Recorder<T, Device, Grammar>;
  using Ref = typename Oracle::Ref;

  // What one received byte ended.
  struct Outcome {
    bool line_ended = false;  // a CR or LF ended a line (maybe empty or blank)
    bool blank = false;       // ... with nothing but blanks in it: no reply
    bool held = false;        // ... while a reply was outstanding: held (or refused later)
    bool executed = false;    // the line reached the controller's handle()
    bool deferred = false;    // ... which left its reply for later
    Status answer = Status::Ok;  // handle()'s answer when executed
    std::optional<Ref> ref;      // the reference's reading of the line
    std::string line;
  };
  // A held line tick() executed.
  struct Executed {
    Ref ref;
    Status answer;
    bool deferred;
  };

  explicit StreamCheck(Device& d) : rec_{d, {}, {}, {}, 0, 0, Status::Ok} {}

  Outcome receive(std::uint8_t b, u32 now_us) {
    Outcome out;
    const int replies = sink_.replies();
    const std::size_t handled = rec_.handled.size();
    const std::size_t lines = sink_.lines.size();
    const bool was_pending = session_.reply_pending();
    if (tracing() && (b == '\r' || b == '\n' || protocol::is_realtime(b))) {
      if (b == '\r' || b == '\n') {
        std::fprintf(stderr, "> %s%s%s\n", pending_.c_str(), b == '\r' ? " (CR)" : "",
                     was_pending ? " (held)" : "");
      } else {
        std::fprintf(stderr, "> real-time 0x%02x\n", b);
      }
    }
    session_.receive(b, now_us);
    if (protocol::is_realtime(b)) {
      if (b == '?') {
        if (sink_.lines.size() != lines + 1 || sink_.lines.back().rfind("status ", 0) != 0) {
          fail("'?' must write one status line", pending_);
        }
        check_written(sink_, lines, pending_);
      } else {
        ++realtime_expected_;
      }
      if (rec_.realtime_calls != realtime_expected_) fail("realtime() calls", pending_);
      if (sink_.replies() != replies) fail("a real-time byte produced a reply", pending_);
      return out;
    }
    if (b != '\r' && b != '\n') {
      pending_ += static_cast<char>(b);
      if (sink_.replies() != replies) fail("a reply before the line ended", pending_);
      if (rec_.handled.size() != handled) fail("handle() before the line ended", pending_);
      return out;
    }
    out.line_ended = true;
    out.line = pending_;
    pending_.clear();
    const std::string& line = out.line;
    check_written(sink_, lines, line);
    out.blank = line.size() <= protocol::k_max_line &&
                line.find_first_not_of(" \t") == std::string::npos;
    if (out.blank) {
      if (sink_.replies() != replies) fail("a reply to a blank line", line);
      return out;
    }
    out.ref = Oracle::template parse<T>(line);
    if (was_pending) {
      out.held = true;
      if (out.ref && Oracle::is_estop(*out.ref)) ++realtime_expected_;  // stops the arm now
      if (rec_.realtime_calls != realtime_expected_) fail("a held estop did not act", line);
      if (sink_.replies() != replies) fail("a reply while another is outstanding", line);
      if (rec_.handled.size() != handled) fail("handle() while a reply is outstanding", line);
      if (overflow_ == 0 && held_.size() < Grammar::held_lines) {
        held_.push_back(Held{line, out.ref});
      } else {
        ++overflow_;
      }
      return out;
    }
    const bool device = out.ref && !Oracle::by_session(*out.ref);
    if (rec_.handled.size() != handled + (device ? 1 : 0)) fail("handle() called wrongly", line);
    if (device) {
      if (!Oracle::same(rec_.handled.back(), *out.ref)) {
        fail("the request differs from the reference", line);
      }
      out.executed = true;
      out.answer = rec_.answers.back();
      out.deferred = rec_.deferred.back();
    }
    if (session_.reply_pending() != out.deferred) fail("a reply deferred wrongly", line);
    if (sink_.replies() != replies + (out.deferred ? 0 : 1)) fail("not exactly one reply", line);
    if (device && !out.deferred && !same_reply(last_reply(lines), out.answer)) {
      fail("the final reply is not the controller's", line);
    }
    return out;
  }

  // The session's periodic work: pushed lines, and a deferred reply once it comes, then the
  // held lines' replies. Returns the held lines it executed.
  std::vector<Executed> tick(u32 now_us) {
    std::vector<Executed> done;
    const bool was_pending = session_.reply_pending();
    const std::size_t polled = rec_.polled;
    const std::size_t first = sink_.lines.size();
    std::size_t h = rec_.handled.size();
    session_.tick(now_us);
    check_written(sink_, first, pending_);
    std::vector<const std::string*> replies;
    for (std::size_t k = first; k < sink_.lines.size(); ++k) {
      if (LineSink::is_reply(sink_.lines[k])) replies.push_back(&sink_.lines[k]);
    }
    if (rec_.polled == polled) {
      if (!replies.empty()) fail("tick() wrote a reply", pending_);
      if (rec_.handled.size() != h) fail("handle() from tick()", pending_);
      if (session_.reply_pending() != was_pending) fail("a deferred reply vanished", pending_);
      return done;
    }
    if (!was_pending || rec_.polled != polled + 1) fail("a deferred reply polled wrongly", "");
    std::size_t r = 0;
    const auto next_reply = [&](const std::string& line) -> const std::string& {
      if (r == replies.size()) fail("a held line got no reply", line);
      return *replies[r++];
    };
    if (!same_reply(next_reply("(the deferred reply)"), rec_.last_polled)) {
      fail("the deferred reply is not the controller's", "");
    }
    bool pending = false;
    while (!pending && !held_.empty()) {
      const Held e = held_.front();
      held_.pop_front();
      const bool device = e.ref && !Oracle::by_session(*e.ref);
      if (!device) {
        next_reply(e.line);
        continue;
      }
      if (h == rec_.handled.size() || !Oracle::same(rec_.handled[h], *e.ref)) {
        fail("a held line was executed wrongly", e.line);
      }
      done.push_back(Executed{*e.ref, rec_.answers[h], rec_.deferred[h]});
      pending = rec_.deferred[h];
      const Status answer = rec_.answers[h++];
      if (!pending && !same_reply(next_reply(e.line), answer)) {
        fail("the final reply to a held line is not the controller's", e.line);
      }
    }
    for (; !pending && overflow_ > 0; --overflow_) {
      if (next_reply("(a line beyond the held ones)").rfind("error 403 ", 0) != 0) {
        fail("a line beyond the held ones not refused with 403", "");
      }
    }
    if (r != replies.size()) fail("more replies than held lines", pending_);
    if (h != rec_.handled.size()) fail("handle() called for no held line", pending_);
    if (session_.reply_pending() != pending) fail("a held line deferred wrongly", pending_);
    return done;
  }

  // The line received so far (not ended yet).
  const std::string& pending() const { return pending_; }
  const LineSink& sink() const { return sink_; }
  // True while a reply is outstanding.
  bool reply_pending() const { return session_.reply_pending(); }

 private:
  struct Held {
    std::string line;
    std::optional<Ref> ref;
  };

  static bool same_reply(const std::string& reply, Status answer) {
    return (reply.rfind("ok", 0) == 0) == (answer == Status::Ok);
  }

  const std::string& last_reply(std::size_t from) const {
    static const std::string none;
    for (std::size_t k = sink_.lines.size(); k > from; --k) {
      if (LineSink::is_reply(sink_.lines[k - 1])) return sink_.lines[k - 1];
    }
    return none;
  }

  Rec rec_;
  TraceSink sink_;
  protocol::Session<T, Rec, TraceSink, Grammar> session_{rec_, sink_};
  std::string pending_;
  std::size_t realtime_expected_ = 0;
  std::deque<Held> held_;  // the model of the session's held lines
  std::size_t overflow_ = 0;
};

}  // namespace tendril::fuzz
