// The line protocol end to end: received bytes in, the controller called, lines out.
//
// Session<T, Device, Sink> owns the line reader and one outgoing line buffer; it holds
// references to the controller (Device) and to where lines go (Sink). Per received byte:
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
//   protocol::Reply<T> handle(const protocol::Request<T>& r, u32 now_us);
//   void realtime(protocol::Realtime b, u32 now_us);
//   protocol::StatusReport<T> status() const;
//   bool poll_event(protocol::Event<T>& e);        // true (and e filled) while events are pending
//   usize param_count() const;
//   protocol::ParamInfo<T> param(usize i) const;   // i < param_count()
//   bool find_param(const char* name, protocol::ParamInfo<T>& out) const;
//   const char* arm_name() const;
//   const char* version() const;
//   T loop_hz() const;
// Sink is any type with `void write(const char* s, usize n)`; each call is one whole line with
// its CR LF. Time (us since any origin, wrapping) is passed in, never read.
//
// Flow control is send-response: the host sends a line and waits for its ok/error before the
// next one (real-time bytes may be sent at any moment). The session holds one line of at most
// k_max_line characters; a full motion queue is the device's QueueFull reply.
#pragma once

#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/checksum.hpp"
#include "tendril/protocol/format.hpp"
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

template <typename T, typename Device, typename Sink>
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
        format_reader_error(out_, o);
        send();
        return;
      case ReaderEvent::Line:
        on_line(o.text, o.size, now_us);
        return;
    }
  }

  // Takes n received bytes at time now_us.
  void receive(const u8* bytes, usize n, u32 now_us) {
    for (usize i = 0; i < n; ++i) receive(bytes[i], now_us);
  }

  // Periodic work: pushed status reports and events. Call every control cycle.
  void tick(u32 now_us) {
    Event<T> e{};
    for (usize k = 0; k < k_max_events_per_tick && device_.poll_event(e); ++k) {
      format_event(out_, e, device_.arm_name(), device_.version());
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

 private:
  void on_line(const char* text, usize n, u32 now_us) {
    const ChecksumCheck ck = check_checksum(text, n);
    checksum_ = ck.present;
    if (ck.status != Status::Ok) {
      format_checksum_error(out_, ck);
      send();
      return;
    }
    const ParseResult<T> pr = parse_request<T>(text, ck.text_len);
    if (pr.status != Status::Ok) {
      format_parse_error(out_, pr);
      send();
      return;
    }
    execute(pr.request, now_us);
  }

  void execute(const Request<T>& r, u32 now_us) {
    switch (r.verb) {
      case Verb::Help:
        for (usize i = 0; i < k_help_lines; ++i) {
          format_help(out_, i);
          send();
        }
        return send_ok();
      case Verb::Info:
        for (usize i = 0; i < k_info_lines; ++i) {
          format_info(out_, i, device_.arm_name(), device_.version(), device_.loop_hz());
          send();
        }
        return send_ok();
      case Verb::Params: {
        const usize n = device_.param_count();
        for (usize i = 0; i < n; ++i) {
          format_param(out_, device_.param(i));
          send();
        }
        return send_ok();
      }
      case Verb::Get: {
        ParamInfo<T> p{};
        if (!device_.find_param(r.name, p)) {
          return send_error(Status::UnknownParameter, Detail<T>{0, 0, 0}, r, false, p);
        }
        format_param(out_, p);
        send();
        return send_ok();
      }
      case Verb::Status:
        send_status();
        return send_ok();
      case Verb::Report:
        set_report_rate(r.arg[0], now_us);
        return send_ok();
      default: {
        const Reply<T> reply = device_.handle(r, now_us);
        if (reply.status == Status::Ok) return send_ok();
        ParamInfo<T> p{};
        const bool has_param = r.verb == Verb::Set && device_.find_param(r.name, p);
        return send_error(reply.status, reply.detail, r, has_param, p);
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

  void send_error(Status s, const Detail<T>& d, const Request<T>& r, bool has_param,
                  const ParamInfo<T>& p) {
    const StatusReport<T> st = device_.status();
    ErrorContext<T> c{};
    c.has_request = true;
    c.verb = r.verb;
    c.name = r.name;
    c.has_param = has_param;
    c.param = p;
    c.value = r.arg[0];
    c.state = st.state;
    c.latched = st.fault;
    format_error(out_, s, d, c);
    send();
  }

  void send_ok() {
    format_ok(out_);
    send();
  }

  void send_status() {
    format_status(out_, device_.status());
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
  bool checksum_ = false;
  T report_hz_ = 0;
  u32 report_period_us_ = 0;
  u32 next_report_us_ = 0;
};

}  // namespace protocol
}  // namespace tendril
