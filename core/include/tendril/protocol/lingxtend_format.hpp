// The text of the LingXtend lines that differ from the worm arm's: error messages that name
// the slider or joint, status reports of six inputs, events, parse errors and `help`.
//
//   error CODE NAME: MESSAGE       e.g. 510 soft_limit: slider 2 at 1030.00 mm beyond its
//                                  limit 1016.00 mm; 601 servo_fault: theta3 servo reports a
//                                  fault, error code 0x2310
//   status state=... cal=0|1 q=S1,S2,T1,T2,T3,T4 p=X,Y,Z tq=... tp=... fault=... hold=0|1
//          base=X,Y,YAW t=...
// Every other code (the request's context: 100 on set, 404, 405, 406, 500; 501, 515, ...) is
// written by the shared messages of error_text.hpp. The Detail each code carries is listed in
// docs/protocol.md ("LingXtend"); the axis numbers in lingxtend_commands.hpp.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/error_text.hpp"
#include "tendril/protocol/format.hpp"
#include "tendril/protocol/lingxtend_commands.hpp"
#include "tendril/protocol/lingxtend_parser.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/protocol/texts.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {
namespace lx {

template <typename T, usize C>
void put_axis_value(LineBuffer<C>& b, i8 axis, T v) {
  const LxTexts& x = lx_texts();
  put_quantity(b, v, axis_in_mm(axis) ? x.unit_mm : x.unit_deg);
}

// "slider 2 at 1030.00 mm beyond its limit 1016.00 mm"
template <typename T, usize C>
void put_limit(LineBuffer<C>& b, const Detail<T>& d) {
  const LxTexts& x = lx_texts();
  b.put(axis_name(d.index));
  b.put(x.at);
  put_axis_value(b, d.index, d.value);
  b.put(d.value < d.limit ? x.below_limit : x.beyond_limit);
  put_axis_value(b, d.index, d.limit);
}

template <usize C>
void put_hex4(LineBuffer<C>& b, u16 v) {
  b.put_hex2(static_cast<u8>(v >> 8));
  b.put_hex2(static_cast<u8>(v & 0xff));
}

// The message of a LingXtend reply or alarm; false when the shared messages write it.
template <typename T, usize C>
bool put_lx_message(LineBuffer<C>& b, Status s, const Detail<T>& d, bool has_request) {
  const LxTexts& x = lx_texts();
  const Texts& w = texts();
  const bool servo = d.index >= 1 && d.index <= 6;
  switch (s) {
    case Status::JointLimit:
    case Status::SoftLimit:
      put_limit(b, d);
      return true;
    case Status::OutOfReach:
      if (d.index == 1) {  // the height the linkage's apex would need
        b.put(x.apex_at);
        put_quantity(b, d.value, x.unit_mm);
        b.put(x.apex_high);
        b.put(d.value < d.limit ? x.apex_lowest : x.apex_highest);
        put_quantity(b, d.limit, x.unit_mm);
        return true;
      }
      b.put(x.needs);  // how far across the rail the tip lies
      put_quantity(b, d.value, x.unit_mm);
      b.put(x.across);
      b.put(x.reaches);
      put_quantity(b, d.limit, x.unit_mm);
      return true;
    case Status::FollowingError:
      b.put(axis_name(d.index));
      b.put(x.lags);
      put_axis_value(b, d.index, d.value);
      b.put(x.comma_limit);
      put_axis_value(b, d.index, d.limit);
      return true;
    case Status::Infeasible: {
      const i8 axis = static_cast<i8>(d.index > 10 ? d.index - 10 : d.index);
      if (axis == 9 || axis == 10) {  // ducking: the arm's top; a motion's drift
        b.put(axis_name(axis));
        b.put(axis == 9 ? x.at : x.drifts);
        put_quantity(b, d.value, x.unit_mm);
        b.put(axis == 9 ? x.top_above : x.comma_limit);
        put_quantity(b, d.limit, x.unit_mm);
        return true;
      }
      if (axis <= 0 || axis > 6 || (d.value == 0 && d.limit == 0)) {
        b.put(axis > 0 ? axis_name(axis) : w.endpoint);
        b.put(x.cannot_meet);
        return true;
      }
      b.put(axis_name(axis));
      b.put(x.needs);
      put_axis_value(b, axis, d.value);
      b.put(d.index > 10 ? x.per_s2 : x.per_s);
      b.put(x.allowed);
      put_axis_value(b, axis, d.limit);
      b.put(d.index > 10 ? x.per_s2 : x.per_s);
      return true;
    }
    case Status::NotAllowed:
      if (!servo) return false;  // the state refuses it: the shared message
      b.put(axis_name(d.index));
      b.put(x.not_enabled);
      return true;
    case Status::EncoderImplausible:
      b.put(axis_name(d.index));
      b.put(x.not_finite);
      return true;
    case Status::ServoTimeout:
    case Status::ServoFault:
    case Status::BusOverload:
    case Status::MalformedFrame:
      if (has_request) b.put(x.clear_refused);
      if (servo) {
        b.put(axis_name(d.index));
        b.put(s == Status::ServoTimeout  ? x.servo_silent
              : s == Status::ServoFault  ? x.servo_fault
              : s == Status::BusOverload ? x.storm
                                         : x.bad_frame);
      } else {  // the bus as a whole: a storm from a foreign node, a garbled adapter line
        b.put(x.bus);
        b.put(s == Status::ServoTimeout  ? x.bus_silent
              : s == Status::ServoFault  ? x.bus_fault
              : s == Status::BusOverload ? x.storm
                                         : x.bus_bad_frame);
      }
      if (s == Status::ServoFault) {
        b.put(x.error_code);
        put_hex4(b, static_cast<u16>(d.value));
      }
      return true;
    default:
      return false;
  }
}

// error CODE NAME: MESSAGE for a LingXtend reply.
template <typename T, usize C>
void format_error(LineBuffer<C>& b, Status s, const Detail<T>& d, const ErrorContext<T, Verb>& c) {
  put_error_head(b, s);
  if (!put_lx_message(b, s, d, c.has_request)) put_detail_message(b, s, d, c);
}

template <typename T, usize C>
void format_status(LineBuffer<C>& b, const StatusReport<T>& s) {
  const Texts& x = texts();
  put_status_head(b, s.state, s.calibrated, s.joints, s.position_mm, s.target_joints, s.target_mm,
                  s.fault);
  put_flag(b, x.key_hold, s.holding_pose);
  put_vector(b, lx_texts().key_base, s.base);
  b.put(x.key_t);
  b.put_fixed(s.time_s, k_time_decimals);
}

// event motion_complete | event alarm CODE NAME: MESSAGE | event boot ARM VERSION [...]
// `Str` as for protocol::format_event (format.hpp).
template <typename T, usize C, typename Str>
void format_event(LineBuffer<C>& b, const Event<T>& e, Str arm, Str version) {
  const Texts& x = texts();
  b.clear();
  b.put(x.event);
  ErrorContext<T, Verb> none{};
  switch (e.kind) {
    case EventKind::MotionComplete:
      b.put(x.motion_complete);
      if (e.status != Status::Ok) {  // ended early: why
        b.put(' ');
        put_code_head(b, e.status);
        if (!put_lx_message(b, e.status, e.detail, false))
          put_detail_message(b, e.status, e.detail, none);
      }
      return;
    case EventKind::AlarmRaised:
      b.put(x.alarm);
      put_code_head(b, e.status);
      if (!put_lx_message(b, e.status, e.detail, false))
        put_detail_message(b, e.status, e.detail, none);
      return;
    case EventKind::Boot:
      b.put(x.boot);
      b.put_word(arm);
      b.put(' ');
      b.put_word(version);
      return;
  }
  b.put(x.unknown);
}

// The LingXtend arm's command words (lingxtend_commands.hpp), for put_parse_error (format.hpp).
struct LxWords {
  static FlashText word(usize i) { return command_word(i); }
  static FlashText args(usize i) { return command_args(i); }
};

// error ... for a line that did not parse.
template <typename T, usize C>
void format_parse_error(LineBuffer<C>& b, const ParseResult<T>& r) {
  protocol::put_parse_error<LxWords>(b, r);
}

// Lines `help` sends: one per command, then one per real-time byte.
constexpr usize k_help_lines = k_command_count + k_realtime_help_count;

template <usize C>
void format_help(LineBuffer<C>& b, usize i) {
  const CommandSpec& c = i < k_command_count ? command_spec(i) : realtime_help(i - k_command_count);
  b.clear();
  b.put(texts().help);
  b.put(FlashText{c.word});
  if (!is_empty(FlashText{c.args})) {
    b.put(' ');
    b.put(FlashText{c.args});
  }
  b.put(':');
  b.put(' ');
  b.put(FlashText{c.text});
}

}  // namespace lx
}  // namespace protocol
}  // namespace tendril
