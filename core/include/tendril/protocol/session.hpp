// The line protocol end to end: received bytes in, the controller called, lines out.
//
// Session<T, Device, Sink, Grammar> owns the line reader and one outgoing line buffer; it holds
// references to the controller (Device) and to where lines go (Sink). Grammar is the arm's
// command language, chosen at compile time: its verbs, their arguments and parser, `help`, and
// the error and event lines (WormGrammar below, the default; the LingXtend arm's is in
// lingxtend_grammar.hpp). The line reader, checksums, numbers and the line formats are shared.
// Per received byte:
//   - a real-time byte acts at once: '?' sends a status line, the others go to
//     device.realtime(b, now_us);
//   - a completed line is checked (checksum.hpp), parsed (parser.hpp) and executed, and gets
//     exactly one final reply, `ok` or `error ...`, after its data lines if it has any.
//     help, info, params, get, status and report are answered here from the device's
//     accessors; every other command goes to device.handle() and its Reply becomes the final
//     line. Lines that cannot be used (too long, bad bytes, bad checksum, nothing before the
//     checksum, unknown command, bad arguments) get their error and never reach the device.
// tick(now_us) sends status lines at the `report` rate and drains the device's events to
// `event` lines (at most k_max_events_per_tick per call, so that a tick stays short).
//
// Device is the controller, a type with exactly these members:
//   protocol::Reply<T> handle(const Grammar::Request& r, u32 now_us);
//   void realtime(protocol::Realtime b, u32 now_us);
//   Grammar::Report status() const;                // StatusReport<T> for the worm arm
//   bool poll_event(protocol::Event<T>& e);        // true (and e filled) while events are pending
//   usize param_count() const;
//   protocol::ParamInfo<T> param(usize i) const;   // i < param_count()
//   bool find_param(const char* name, protocol::ParamInfo<T>& out) const;
//   const char* arm_name() const;                  // or FlashText (a string in program memory)
//   const char* version() const;                   // or FlashText, the same type as arm_name()
//   T loop_hz() const;
// A ParamInfo's name and unit point into program memory on the AVR (messages.hpp).
// Sink is any type with `void write(const char* s, usize n)`; each call is one whole line with
// its CR LF. Time (us since any origin, wrapping) is passed in, never read.
//
// Flow control is send-response: the host sends a line and waits for its ok/error before the
// next one (real-time bytes may be sent at any moment). The session assembles one line of at
// most k_max_line characters; a full motion queue is the device's QueueFull reply.
//
// Deferred replies (a Grammar with held_lines > 0): a request the device can only answer after
// some cycles (the LingXtend's `clear` waits for its drives) is left pending when the device's
// take_deferred() says so after handle(); tick() then asks poll_reply(reply) and sends it when
// it comes. Lines that arrive meanwhile are held (held_lines.hpp) and executed in order after
// it; an `estop` among them stops the arm at once (and is answered in its turn); lines beyond
// the held ones are refused with QueueFull, in their turn. Such a Device also has
//   bool take_deferred();                 // handle()'s reply is to come: true once
//   bool poll_reply(protocol::Reply<T>& r);  // the deferred reply, once it is ready
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/checksum.hpp"
#include "tendril/protocol/format.hpp"
#include "tendril/protocol/held_lines.hpp"
#include "tendril/protocol/line_reader.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/parser.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// Most events one tick() turns into lines.
constexpr usize k_max_events_per_tick = 8;
// Longest report period (us): rates below ~0.0005 Hz report this often. Keeps the wrapping
// time arithmetic valid.
constexpr u32 k_max_report_period_us = 0x7fffffffu;

// The worm arm's grammar (parser.hpp, commands.hpp): what a Grammar provides.
//   Request, Parsed, Report             the request, the parser's result, the status report
//   help, info, params, get, set, status, report   the verbs the session answers itself
//   estop                               the verb that acts at once even while lines are held
//   held_lines                          lines held while a reply is deferred (0: none deferred)
//   parse(text, n)                      one line (without checksum) to a Parsed
//   format_parse_error(b, parsed)       the error line of a line that did not parse
//   help_lines, format_help(b, i)       the lines of `help`
//   format_event(b, e, arm, version)    an `event` line
//   format_error(b, status, detail, context)   the `error` line of a refused request
//   format_status(b, report)            a `status` line (the Device's status() type)
template <typename T>
struct WormGrammar {
  using Request = protocol::Request<T>;
  using Parsed = ParseResult<T>;
  using Report = StatusReport<T>;
  static constexpr Verb help = Verb::Help;
  static constexpr Verb info = Verb::Info;
  static constexpr Verb params = Verb::Params;
  static constexpr Verb get = Verb::Get;
  static constexpr Verb set = Verb::Set;
  static constexpr Verb status = Verb::Status;
  static constexpr Verb report = Verb::Report;
  static constexpr Verb estop = Verb::Estop;
  static constexpr usize help_lines = k_help_lines;
  static constexpr usize held_lines = 0;  // every reply is immediate

  static Parsed parse(const char* text, usize n) { return parse_request<T>(text, n); }
  template <usize C>
  static void format_parse_error(LineBuffer<C>& b, const Parsed& r) {
    protocol::format_parse_error(b, r);
  }
  template <usize C>
  static void format_help(LineBuffer<C>& b, usize i) {
    protocol::format_help(b, i);
  }
  template <usize C, typename Str>
  static void format_event(LineBuffer<C>& b, const Event<T>& e, Str arm, Str version) {
    protocol::format_event(b, e, arm, version);
  }
  template <usize C>
  static void format_error(LineBuffer<C>& b, Status s, const Detail<T>& d,
                           const ErrorContext<T>& c) {
    protocol::format_error(b, s, d, c);
  }
  template <usize C>
  static void format_status(LineBuffer<C>& b, const StatusReport<T>& r) {
    protocol::format_status(b, r);
  }
};

template <typename T, typename Device, typename Sink, typename Grammar = WormGrammar<T>>
class Session {
 public:
  Session(Device& device, Sink& sink) : device_(device), sink_(sink) {}

  // Takes one received byte at time now_us.
  void receive(u8 byte, u32 now_us) {
    const ReaderOutput o = reader_.push(byte);
    switch (o.kind) {
      case ReaderEvent::None:
        return;
      case ReaderEvent::Realtime:
        if (o.realtime == Realtime::StatusQuery) {
          send_status();
        } else {
          device_.realtime(o.realtime, now_us);
        }
        return;
      case ReaderEvent::Error:
        if (pending_) return hold_error(o, Defers{});
        format_reader_error(out_, o);
        send();
        return;
      case ReaderEvent::Line:
        if (pending_) return hold_line(o.text, o.size, now_us, Defers{});
        on_line(o.text, o.size, now_us);
        return;
    }
  }

  // Takes n received bytes at time now_us.
  void receive(const u8* bytes, usize n, u32 now_us) {
    for (usize i = 0; i < n; ++i) receive(bytes[i], now_us);
  }

  // Periodic work: a deferred reply, pushed status reports and events. Call every control
  // cycle.
  void tick(u32 now_us) {
    if (pending_) resolve_pending(now_us, Defers{});
    Event<T> e{};
    for (usize k = 0; k < k_max_events_per_tick && device_.poll_event(e); ++k) {
      Grammar::format_event(out_, e, device_.arm_name(), device_.version());
      send();
    }
    if (report_period_us_ != 0 && static_cast<i32>(now_us - next_report_us_) >= 0) {
      send_status();
      next_report_us_ += report_period_us_;
      // Far behind (the ticks stopped): start again from now rather than catch up.
      if (static_cast<i32>(now_us - next_report_us_) >= 0) {
        next_report_us_ = now_us + report_period_us_;
      }
    }
  }

  // The `report` rate in force (Hz, 0 when off).
  T report_hz() const { return report_hz_; }
  // True while replies carry a checksum (the last line received had one).
  bool checksum_replies() const { return checksum_; }
  // Drops a partly received line (e.g. when the link is reopened).
  void reset_input() { reader_.reset(); }
  // True while a request's reply is deferred (lines that arrive meanwhile are held).
  bool reply_pending() const { return pending_; }

 private:
  using Request = typename Grammar::Request;

  // ---- deferred replies: only a Grammar with held_lines > 0 instantiates these -------------
  template <bool B>
  struct Deferring {};
  using Defers = Deferring<(Grammar::held_lines > 0)>;

  // handle() left its reply for later: remember the request and the checksum mode.
  bool defer(const Request&, Deferring<false>) { return false; }
  bool defer(const Request& r, Deferring<true>) {
    if (!device_.take_deferred()) return false;
    pending_ = true;
    deferred_.request = r;
    deferred_.checksum = checksum_;
    return true;
  }

  // A line while a reply is outstanding waits its turn; an emergency stop acts now. Once the
  // held entries are full, every later line is refused in its turn (overflow).
  void hold_line(const char*, usize, u32, Deferring<false>) {}
  void hold_line(const char* text, usize n, u32 now_us, Deferring<true>) {
    const ChecksumCheck ck = check_checksum(text, n);
    if (ck.status == Status::Ok) {
      const typename Grammar::Parsed pr = Grammar::parse(text, ck.text_len);
      if (pr.status == Status::Ok && pr.request.verb == Grammar::estop) {
        device_.realtime(Realtime::EmergencyStop, now_us);
      }
    }
    if (deferred_.overflow == 0 && held_.push_line(text, n)) return;
    if (deferred_.overflow < 255) ++deferred_.overflow;
  }
  void hold_error(const ReaderOutput&, Deferring<false>) {}
  void hold_error(const ReaderOutput& o, Deferring<true>) {
    if (deferred_.overflow == 0 && held_.push_error(o)) return;
    if (deferred_.overflow < 255) ++deferred_.overflow;
  }

  // The deferred reply, once the device has it; then the held entries and the overflow, in
  // order (a held line may defer again).
  void resolve_pending(u32, Deferring<false>) {}
  void resolve_pending(u32 now_us, Deferring<true>) {
    Reply<T> reply{Status::Ok, Detail<T>{0, 0, 0}};
    if (!device_.poll_reply(reply)) return;
    pending_ = false;
    checksum_ = deferred_.checksum;
    send_reply(reply, deferred_.request);
    HeldEntry e;
    while (!pending_ && held_.pop(e)) {
      if (e.error == Status::Ok) {
        on_line(e.text, e.size, now_us);
        continue;
      }
      const ReaderOutput o{ReaderEvent::Error, Realtime::StatusQuery, e.error, e.bad_byte,
                           e.bad_column, nullptr, 0};
      format_reader_error(out_, o);
      send();
    }
    for (; !pending_ && deferred_.overflow > 0; --deferred_.overflow) {
      ParamInfo<T> p{};
      send_error(Status::QueueFull,
                 Detail<T>{k_held_full, 0, static_cast<T>(Grammar::held_lines)}, Request{},
                 false, p);
    }
  }

  void send_reply(const Reply<T>& reply, const Request& r) {
    if (reply.status == Status::Ok) return send_ok();
    ParamInfo<T> p{};
    const bool has_param = r.verb == Grammar::set && device_.find_param(r.name, p);
    send_error(reply.status, reply.detail, r, has_param, p);
  }
  void on_line(const char* text, usize n, u32 now_us) {
    const ChecksumCheck ck = check_checksum(text, n);
    checksum_ = ck.present;
    if (ck.status != Status::Ok) {
      format_checksum_error(out_, ck);
      send();
      return;
    }
    const typename Grammar::Parsed pr = Grammar::parse(text, ck.text_len);
    if (pr.status != Status::Ok) {
      Grammar::format_parse_error(out_, pr);
      send();
      return;
    }
    execute(pr.request, now_us);
  }

  void execute(const Request& r, u32 now_us) {
    switch (r.verb) {
      case Grammar::help:
        for (usize i = 0; i < Grammar::help_lines; ++i) {
          Grammar::format_help(out_, i);
          send();
        }
        return send_ok();
      case Grammar::info:
        for (usize i = 0; i < k_info_lines; ++i) {
          format_info(out_, i, device_.arm_name(), device_.version(), device_.loop_hz());
          send();
        }
        return send_ok();
      case Grammar::params: {
        const usize n = device_.param_count();
        for (usize i = 0; i < n; ++i) {
          format_param(out_, device_.param(i));
          send();
        }
        return send_ok();
      }
      case Grammar::get: {
        ParamInfo<T> p{};
        if (!device_.find_param(r.name, p)) {
          return send_error(Status::UnknownParameter, Detail<T>{0, 0, 0}, r, false, p);
        }
        format_param(out_, p);
        send();
        return send_ok();
      }
      case Grammar::status:
        send_status();
        return send_ok();
      case Grammar::report:
        set_report_rate(r.arg[0], now_us);
        return send_ok();
      default: {
        const Reply<T> reply = device_.handle(r, now_us);
        if (defer(r, Defers{})) return;
        return send_reply(reply, r);
      }
    }
  }

  void set_report_rate(T hz, u32 now_us) {
    if (!(hz > 0)) {  // 0, or anything the parser should have refused
      report_hz_ = 0;
      report_period_us_ = 0;
      return;
    }
    if (hz > static_cast<T>(k_max_report_hz)) hz = static_cast<T>(k_max_report_hz);
    const T period = static_cast<T>(1e6) / hz;
    report_hz_ = hz;
    report_period_us_ = period < static_cast<T>(k_max_report_period_us)
                            ? static_cast<u32>(period + static_cast<T>(0.5))
                            : k_max_report_period_us;
    if (report_period_us_ == 0) report_period_us_ = 1;
    next_report_us_ = now_us;  // the first report at the next tick
  }

  void send_error(Status s, const Detail<T>& d, const Request& r, bool has_param,
                  const ParamInfo<T>& p) {
    const auto st = device_.status();
    ErrorContext<T, decltype(r.verb)> c{};
    c.has_request = true;
    c.verb = r.verb;
    c.name = r.name;
    c.has_param = has_param;
    c.param = p;
    c.value = r.arg[0];
    c.state = st.state;
    c.latched = st.fault;
    Grammar::format_error(out_, s, d, c);
    send();
  }

  void send_ok() {
    format_ok(out_);
    send();
  }

  void send_status() {
    Grammar::format_status(out_, device_.status());
    send();
  }

  void send() {
    const usize n = out_.finish(checksum_);
    sink_.write(out_.data(), n);
  }

  Device& device_;
  Sink& sink_;
  LineReader reader_;
  LineBuffer<> out_;
  // A deferred reply outstanding, its request, and what arrived meanwhile.
  template <usize N, typename R>
  struct DeferredState {
    R request{};
    bool checksum = false;
    u8 overflow = 0;  // lines beyond the held ones, refused in their turn
  };
  template <typename R>
  struct DeferredState<0, R> {};
  bool pending_ = false;
  DeferredState<Grammar::held_lines, Request> deferred_;
  HeldLines<Grammar::held_lines> held_;
  bool checksum_ = false;
  T report_hz_ = 0;
  u32 report_period_us_ = 0;
  u32 next_report_us_ = 0;
};

}  // namespace protocol
}  // namespace tendril
