// What every fuzz target checks of the protocol session, whichever grammar and device: the
// input is the byte stream a host sends, fed one byte at a time to a Session whose device is
// wrapped in a Recorder, and StreamCheck aborts (fail()) when
//   - a line that ends (CR or LF) does not get exactly one final reply (ok/error), unless it is
//     empty or blank once its real-time bytes are taken out; or anything else writes one;
//   - handle() is not called exactly for the lines the grammar's reference parser accepts as a
//     command for the controller, once, with the same verb, selector and numbers;
//   - a real-time byte other than '?' does not reach realtime() once, or '?' does not write
//     one status line;
//   - the reply to an executed line is not the controller's (ok exactly when it answered Ok);
//   - a written line is not one line of printable ASCII ending in CR LF, no longer than the
//     line buffer, with a correct checksum when it carries one.
// With TENDRIL_FUZZ_TRACE set, every line received and written is printed to stderr ("> ",
// "< "): how a failing input is read when it is replayed. fuzz/README.md describes the targets.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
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

// The worm grammar's oracle (tests/protocol/reference_parser.hpp).
struct WormOracle {
  using Ref = protocol::test::ReferenceRequest;
  template <typename T>
  static std::optional<Ref> parse(const std::string& line) {
    return protocol::test::reference_parse<T>(line);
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
    return protocol::lx::test::reference_parse<T>(line);
  }
  static bool by_session(const Ref& r) { return protocol::lx::test::answered_by_session(r.verb); }
  static bool is_estop(const Ref& r) { return r.verb == protocol::lx::Verb::Estop; }
  template <typename T>
  static bool same(const protocol::lx::Request<T>& q, const Ref& r) {
    return q.verb == r.verb && q.selector == r.selector && same_args(q, r);
  }
};

// The session's Device: forwards every call to `device` and records the requests, the answers
// and the real-time bytes.
template <typename T, typename Device, typename Grammar>
struct Recorder {
  Device& device;
  std::vector<typename Grammar::Request> handled;
  Status last_answer = Status::Ok;
  std::size_t realtime_calls = 0;

  protocol::Reply<T> handle(const typename Grammar::Request& r, u32 now_us) {
    handled.push_back(r);
    const protocol::Reply<T> reply = device.handle(r, now_us);
    last_answer = reply.status;
    return reply;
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

// A session on `device` and the checks above, byte by byte.
template <typename T, typename Device, typename Grammar, typename Oracle>
class StreamCheck {
 public:
  using Rec = Recorder<T, Device, Grammar>;

  // What one received byte ended.
  struct Outcome {
    bool line_ended = false;  // a CR or LF ended a line (maybe empty or blank)
    bool blank = false;       // ... with nothing but blanks in it: no reply
    bool executed = false;    // the line reached the controller's handle()
    Status answer = Status::Ok;      // handle()'s answer when executed
    std::optional<typename Oracle::Ref> ref;  // the reference's reading of the line
    std::string line;
  };

  explicit StreamCheck(Device& d) : rec_{d, {}, Status::Ok, 0} {}

  Outcome receive(std::uint8_t b, u32 now_us) {
    Outcome out;
    const int replies = sink_.replies();
    const std::size_t handled = rec_.handled.size();
    const std::size_t lines = sink_.lines.size();
    if (tracing() && (b == '\r' || b == '\n' || protocol::is_realtime(b))) {
      if (b == '\r' || b == '\n') {
        std::fprintf(stderr, "> %s%s\n", pending_.c_str(), b == '\r' ? " (CR)" : "");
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
    if (sink_.replies() != replies + (out.blank ? 0 : 1)) fail("not exactly one reply", line);
    if (out.blank) return out;
    out.ref = Oracle::template parse<T>(line);
    const bool device = out.ref && !Oracle::by_session(*out.ref);
    if (rec_.handled.size() != handled + (device ? 1 : 0)) fail("handle() called wrongly", line);
    if (!device) return out;
    if (!Oracle::same(rec_.handled.back(), *out.ref)) {
      fail("the request differs from the reference", line);
    }
    out.executed = true;
    out.answer = rec_.last_answer;
    const std::string& reply = last_reply(lines);
    if ((reply.rfind("ok", 0) == 0) != (out.answer == Status::Ok)) {
      fail("the final reply is not the controller's", line);
    }
    return out;
  }

  // The session's periodic work: pushed lines, never a reply.
  void tick(u32 now_us) {
    const int before = sink_.replies();
    const std::size_t first = sink_.lines.size();
    session_.tick(now_us);
    if (sink_.replies() != before) fail("tick() wrote a reply", pending_);
    check_written(sink_, first, pending_);
  }

  // The line received so far (not ended yet).
  const std::string& pending() const { return pending_; }
  const LineSink& sink() const { return sink_; }

 private:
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
};

}  // namespace tendril::fuzz
