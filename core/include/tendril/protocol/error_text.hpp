// The MESSAGE of `error CODE NAME: MESSAGE` and `event alarm CODE NAME: MESSAGE`.
//
// The controller reports a failure as a Status and a Detail {index, value, limit} in protocol
// units; this file turns the pair into a sentence that names the joint, motor or axis, the value
// and the limit with their units. What index, value and limit mean is fixed per code here and
// in docs/protocol.md ("Error messages"): the controller fills Detail to match.
//   code                 index        value / limit                 example
//   100 invalid_argument argument no. value / limit (0: none)      move argument 4: 0.5 not
//   accepted 101 constraint       joint        deg / required deg            J4 12.00 deg,
//   required 10.00 deg 200 out_of_reach     -            mm needed / mm the links span target
//   812.30 mm from the shoulder, links reach 760.00 mm 201 joint_limit      joint        deg / the
//   bound passed, deg   J3 -33.70 deg above its upper limit -35.00 deg 202 singular         joint
//   (0: endpoint)  distance deg (mm) / least deg (mm) 300 infeasible       axis (0: endpoint) deg/s
//   (mm/s) needed / allowed (both 0: unknown) 403 queue_full       -            - / queue capacity
//   queue holds 8 motions 510 soft_limit       joint        deg / the bound passed, deg 511
//   speed_limit      axis (0: endpoint)   deg/s (mm/s) / limit 512 following_error  axis lag deg /
//   limit deg 513 stall            motor        drive duty % / threshold % 514 collision motor
//   effort departure V / limit V 515 link_timeout     -            silence ms / limit ms 517
//   params_version   -            stored version / expected version (integers) 518 encoder_impl.
//   motor        jump counts / most possible counts 519 loop_overrun     -            cycle ms /
//   deadline ms 600 servo_timeout    servo        silence ms / limit ms 601 servo_fault      servo
//   fault flags (integer) / - 602 bus_overload     -            frames/s / frames/s the bus carries
//   603 malformed_frame  servo        - / -
// The request's context (its command, a parameter's name and range, the controller's state,
// the latched alarm) completes the codes whose Detail carries nothing (100 on set, 404, 405,
// 406, 500).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/commands.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/protocol/texts.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// Decimals of every measured quantity in a message or a report (mm, deg, V, ...).
constexpr u8 k_value_decimals = 2;

// What a reply's message may draw on besides the Detail. V is the grammar's verb type (Verb
// for the worm arm); verb_word(V) and is_set_verb(V) name and classify it.
template <typename T, typename V = Verb>
struct ErrorContext {
  bool has_request;  // the failure answers a parsed request (not an alarm event)
  V verb;            // its command
  const char* name;  // get/set: the parameter's name as sent, in RAM ("" otherwise)
  bool has_param;    // set: `param` holds the parameter's unit and range (messages.hpp)
  ParamInfo<T> param;
  T value;         // set: the value sent
  State state;     // the controller's state when it answered
  Status latched;  // the latched alarm, Ok if none
};

// The lower-case word of a state, as status reports show it ("uncalibrated", "idle", ...).
inline const Word& state_word(State s) {
  const usize i = static_cast<usize>(s);
  return texts().states[i < 7 ? i : 0];
}

// The name of a code (status.hpp) as the text in program memory it is on the AVR: what the
// printers put, never status_name() itself.
inline FlashText status_text(Status s) {
  return FlashText{status_name(s)};
}

// `error CODE NAME: ` (or the same after `event alarm `).
template <usize C>
void put_code_head(LineBuffer<C>& b, Status s) {
  b.put_uint(status_code(s));
  b.put(' ');
  b.put(status_text(s));
  b.put(':');
  b.put(' ');
}

// "J3 ", "axis 2 ", "motor 1 ", "servo 4 " for index > 0, nothing for 0.
template <usize C, usize N>
void put_index(LineBuffer<C>& b, const FlashChars<N>& prefix, i8 index) {
  if (index <= 0) return;
  b.put(prefix);
  b.put_uint(static_cast<u32>(index));
  b.put(' ');
}

template <typename T, usize C, usize N>
void put_quantity(LineBuffer<C>& b, T v, const FlashChars<N>& unit) {
  b.put_fixed(v, k_value_decimals);
  b.put(' ');
  b.put(unit);
}

template <typename T, usize C>
void put_number(LineBuffer<C>& b, T v) {
  b.put_significant(v, 6);
}

// "axis N " for index > 0, "endpoint " for 0.
template <usize C>
void put_axis(LineBuffer<C>& b, i8 index) {
  if (index > 0) {
    put_index(b, texts().axis, index);
  } else {
    b.put(texts().endpoint);
  }
}

// Whether a worm-arm verb is `set` (the LingXtend grammar overloads this for its verbs).
inline bool is_set_verb(Verb v) {
  return v == Verb::Set;
}

// The request's command word, or "request" when the failure answers none.
template <typename T, usize C, typename V>
void put_command(LineBuffer<C>& b, const ErrorContext<T, V>& c) {
  if (c.has_request) {
    b.put(verb_word(c.verb));
  } else {
    b.put(texts().request);
  }
}

// "VALUE MIDDLE LIMIT" for codes that give both in one unit.
template <typename T, usize C, usize N, usize M>
void put_value_limit(LineBuffer<C>& b, const Detail<T>& d, const FlashChars<N>& middle,
                     const FlashChars<M>& unit) {
  put_quantity(b, d.value, unit);
  b.put(middle);
  put_quantity(b, d.limit, unit);
}

// Appends the message for status s with detail d (see the table at the top of this file).
template <typename T, usize C, typename V>
void put_detail_message(LineBuffer<C>& b, Status s, const Detail<T>& d,
                        const ErrorContext<T, V>& c) {
  const Texts& x = texts();
  switch (s) {
    case Status::InvalidArgument:
      if (c.has_request && is_set_verb(c.verb)) {
        b.put(c.name);
        b.put(' ');
        put_number(b, c.value);
        if (!c.has_param) {
          b.put(x.not_accepted);
          return;
        }
        b.put(x.outside);
        put_number(b, c.param.min);
        b.put(x.comma);
        put_number(b, c.param.max);
        b.put(']');
        if (c.param.unit != nullptr && !is_empty(FlashText{c.param.unit})) {
          b.put(' ');
          b.put(FlashText{c.param.unit});
        }
        return;
      }
      put_command(b, c);
      if (d.index > 0) {
        b.put(x.argument);
        b.put_uint(static_cast<u32>(d.index));
      }
      b.put(':');
      b.put(' ');
      put_number(b, d.value);
      b.put(x.not_accepted);
      if (d.limit != 0) {
        b.put(x.limit_open);
        put_number(b, d.limit);
        b.put(')');
      }
      return;
    case Status::ConstraintViolated:
      put_index(b, x.joint, d.index);
      put_value_limit(b, d, x.required, x.deg);
      return;
    case Status::OutOfReach:
      b.put(x.target);
      put_value_limit(b, d, x.links_reach, x.mm);
      return;
    case Status::JointLimit:
    case Status::SoftLimit:
      put_index(b, x.joint, d.index);
      put_value_limit(b, d, d.value > d.limit ? x.above_upper : x.below_lower, x.deg);
      return;
    case Status::Singular:
      if (d.index > 0) {
        put_index(b, x.joint, d.index);
        put_value_limit(b, d, x.from_singular, x.deg);
      } else {
        b.put(x.endpoint);
        put_value_limit(b, d, x.from_base_axis, x.mm);
      }
      b.put(x.needed);
      return;
    case Status::Infeasible:
      if (d.value == 0 && d.limit == 0) {  // the planner names only the axis
        put_axis(b, static_cast<i8>(d.index % 10));
        b.put(x.cannot_meet);
        return;
      }
      // A drive axis's speed (index 1..3), acceleration (11..13) or jerk (21..23).
      put_axis(b, static_cast<i8>(d.index % 10));
      put_value_limit(b, d, x.needed_comma,
                      d.index <= 0    ? x.mm_s
                      : d.index > 20  ? x.deg_s3
                      : d.index > 10  ? x.deg_s2
                                      : x.deg_s);
      b.put(x.allowed);
      return;
    case Status::UnknownCommand:
      b.put(x.not_a_command);
      return;
    case Status::QueueFull:
      if (d.index == k_held_full) {
        b.put_uint(d.limit > 0 ? static_cast<u32>(d.limit) : 0u);
        b.put(x.lines_wait);
        return;
      }
      b.put(x.queue_holds);
      b.put_uint(d.limit > 0 ? static_cast<u32>(d.limit) : 0u);
      b.put(x.retry_after);
      return;
    case Status::NotAllowed:
      put_command(b, c);
      if (d.index > 0) {  // calibrate: a motor still turning, when and how long it must rest
        b.put(x.refused_motor);
        put_index(b, x.motor, d.index);
        b.put(x.turned);
        put_quantity(b, d.value, x.ms);
        b.put(x.still_for);
        put_quantity(b, d.limit, x.ms);
        return;
      }
      b.put(x.not_allowed_while);
      b.put(state_word(c.state));
      return;
    case Status::NotCalibrated:
      put_command(b, c);
      b.put(x.needs_calibrate);
      return;
    case Status::UnknownParameter:
      b.put('\'');
      b.put(c.name);
      b.put('\'');
      b.put(x.is_not_a_parameter);
      return;
    case Status::AlarmLatched:
      put_command(b, c);
      b.put(x.refused_alarm);
      b.put_uint(status_code(c.latched));
      b.put(' ');
      b.put(status_text(c.latched));
      b.put(x.latched_clear);
      return;
    case Status::EmergencyStop:
      b.put(x.outputs_off);
      return;
    case Status::SpeedLimit:
      put_axis(b, d.index);
      put_value_limit(b, d, x.over_its_limit, d.index > 0 ? x.deg_s : x.mm_s);
      return;
    case Status::FollowingError:
      put_index(b, x.axis, d.index);
      b.put(x.lags);
      put_value_limit(b, d, x.comma_limit, x.deg);
      return;
    case Status::Stall:
      put_index(b, x.motor, d.index);
      b.put(x.driven_at);
      put_value_limit(b, d, x.duty_still, x.percent);
      b.put(')');
      return;
    case Status::Collision:
      put_index(b, x.motor, d.index);
      b.put(x.effort_off);
      put_value_limit(b, d, x.comma_limit, x.volt);
      return;
    case Status::LinkTimeout:
      b.put(x.host_silent);
      put_value_limit(b, d, x.comma_limit, x.ms);
      return;
    case Status::ParamsCorrupt:
      b.put(c.has_request ? x.not_stored : x.params_corrupt);  // a set that could not be written
      return;
    case Status::ParamsVersion:
      b.put(x.params_version);
      put_number(b, d.value);
      b.put(x.expected);
      put_number(b, d.limit);
      b.put(x.defaults_loaded);
      return;
    case Status::EncoderImplausible:
      put_index(b, x.motor, d.index);
      b.put(x.encoder_jumped);
      put_number(b, d.value);
      b.put(x.counts_at_most);
      put_number(b, d.limit);
      b.put(x.possible);
      return;
    case Status::LoopOverrun:
      b.put(x.cycle_took);
      put_value_limit(b, d, x.deadline, x.ms);
      return;
    case Status::WatchdogReset:
      b.put(x.watchdog);
      return;
    case Status::ServoTimeout:
      put_index(b, x.servo, d.index);
      b.put(x.silent_for);
      put_value_limit(b, d, x.comma_limit, x.ms);
      return;
    case Status::ServoFault:
      put_index(b, x.servo, d.index);
      b.put(x.fault_flags);
      put_number(b, d.value);
      return;
    case Status::BusOverload:
      put_number(b, d.value);
      b.put(x.frames_bus);
      put_number(b, d.limit);
      return;
    case Status::MalformedFrame:
      put_index(b, x.servo, d.index);
      b.put(x.bad_frame);
      return;
    default:  // Ok, and the framing codes (format.hpp writes those)
      break;
  }
  // Any other code: the detail as it is.
  put_index(b, x.index, d.index);
  b.put(x.value);
  put_number(b, d.value);
  b.put(x.comma_limit);
  put_number(b, d.limit);
}

}  // namespace protocol
}  // namespace tendril
