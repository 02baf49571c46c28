// The MESSAGE of `error CODE NAME: MESSAGE` and `event alarm CODE NAME: MESSAGE`.
//
// The controller reports a failure as a Status and a Detail {index, value, limit} in protocol
// units; this file turns the pair into a sentence that names the joint, motor or axis, the value
// and the limit with their units. What index, value and limit mean is fixed per code here and
// in docs/protocol.md ("Error messages"): the controller fills Detail to match.
//   code                 index        value / limit                 example
//   100 invalid_argument argument no. value / limit (0: none)      move argument 4: 0.5 not accepted
//   101 constraint       joint        deg / required deg            J4 12.00 deg, required 10.00 deg
//   200 out_of_reach     -            mm needed / mm the links span target 812.30 mm from the shoulder, links reach 760.00 mm
//   201 joint_limit      joint        deg / the bound passed, deg   J3 -33.70 deg above its upper limit -35.00 deg
//   202 singular         joint (0: endpoint)  distance deg (mm) / least deg (mm)
//   300 infeasible       axis (0: endpoint)   deg/s (mm/s) needed / allowed (both 0: unknown)
//   403 queue_full       -            - / queue capacity            queue holds 8 motions
//   510 soft_limit       joint        deg / the bound passed, deg
//   511 speed_limit      axis (0: endpoint)   deg/s (mm/s) / limit
//   512 following_error  axis         lag deg / limit deg
//   513 stall            motor        drive duty % / threshold %
//   514 collision        motor        effort departure V / limit V
//   515 link_timeout     -            silence ms / limit ms
//   517 params_version   -            stored version / expected version (integers)
//   518 encoder_impl.    motor        jump counts / most possible counts
//   519 loop_overrun     -            cycle ms / deadline ms
//   600 servo_timeout    servo        silence ms / limit ms
//   601 servo_fault      servo        fault flags (integer) / -
//   602 bus_overload     -            frames/s / frames/s the bus carries
//   603 malformed_frame  servo        - / -
// The request's context (its command, a parameter's name and range, the controller's state,
// the latched alarm) completes the codes whose Detail carries nothing (100 on set, 404, 405,
// 406, 500).
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/commands.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace protocol {

// Decimals of every measured quantity in a message or a report (mm, deg, V, ...).
constexpr u8 k_value_decimals = 2;

// What a reply's message may draw on besides the Detail.
template <typename T>
struct ErrorContext {
  bool has_request;          // the failure answers a parsed request (not an alarm event)
  Verb verb;                 // its command
  const char* name;          // get/set: the parameter's name ("" otherwise)
  bool has_param;            // set: `param` holds the parameter's unit and range
  ParamInfo<T> param;
  T value;                   // set: the value sent
  State state;               // the controller's state when it answered
  Status latched;            // the latched alarm, Ok if none
};

// The lower-case word of a state, as status reports show it.
inline const char* state_word(State s) {
  switch (s) {
    case State::Uncalibrated: return "uncalibrated";
    case State::Idle: return "idle";
    case State::Moving: return "moving";
    case State::Jogging: return "jogging";
    case State::Tracking: return "tracking";
    case State::Holding: return "holding";
    case State::Alarm: return "alarm";
  }
  return "unknown";
}

// `error CODE NAME: ` (or the same after `event alarm `).
template <usize C>
void put_code_head(LineBuffer<C>& b, Status s) {
  b.put_uint(status_code(s));
  b.put(' ');
  b.put(status_name(s));
  b.put(": ");
}

// "J3 ", "axis 2 ", "motor 1 ", "servo 4 " for index > 0, nothing for 0.
template <usize C>
void put_index(LineBuffer<C>& b, const char* prefix, i8 index) {
  if (index <= 0) return;
  b.put(prefix);
  b.put_uint(static_cast<u32>(index));
  b.put(' ');
}

template <typename T, usize C>
void put_quantity(LineBuffer<C>& b, T v, const char* unit) {
  b.put_fixed(v, k_value_decimals);
  if (unit[0] != '\0') {
    b.put(' ');
    b.put(unit);
  }
}

// Value and limit of the speed-like codes: per axis in deg/s, for the endpoint in mm/s.
template <typename T, usize C>
void put_axis_rate(LineBuffer<C>& b, const Detail<T>& d, const char* middle, const char* end) {
  const char* unit = d.index > 0 ? "deg/s" : "mm/s";
  if (d.index > 0) {
    put_index(b, "axis ", d.index);
  } else {
    b.put("endpoint ");
  }
  put_quantity(b, d.value, unit);
  b.put(middle);
  put_quantity(b, d.limit, unit);
  b.put(end);
}

// The request's command word, or "request" when the failure answers none.
template <typename T, usize C>
void put_command(LineBuffer<C>& b, const ErrorContext<T>& c) {
  if (c.has_request) {
    b.put(verb_word(c.verb));
  } else {
    b.put("request");
  }
}

// Appends the message for status s with detail d (see the table at the top of this file).
template <typename T, usize C>
void put_detail_message(LineBuffer<C>& b, Status s, const Detail<T>& d, const ErrorContext<T>& c) {
  switch (s) {
    case Status::InvalidArgument:
      if (c.has_request && c.verb == Verb::Set) {
        b.put(c.name);
        b.put(' ');
        b.put_significant(c.value, 6);
        if (c.has_param) {
          b.put(" outside [");
          b.put_significant(c.param.min, 6);
          b.put(", ");
          b.put_significant(c.param.max, 6);
          b.put("]");
          if (c.param.unit != nullptr && c.param.unit[0] != '\0') {
            b.put(' ');
            b.put(c.param.unit);
          }
        } else {
          b.put(" not accepted");
        }
        return;
      }
      put_command(b, c);
      if (d.index > 0) {
        b.put(" argument ");
        b.put_uint(static_cast<u32>(d.index));
      }
      b.put(": ");
      b.put_significant(d.value, 6);
      b.put(" not accepted");
      if (d.limit != 0) {
        b.put(" (limit ");
        b.put_significant(d.limit, 6);
        b.put(')');
      }
      return;
    case Status::ConstraintViolated:
      put_index(b, "J", d.index);
      put_quantity(b, d.value, "deg");
      b.put(", required ");
      put_quantity(b, d.limit, "deg");
      return;
    case Status::OutOfReach:
      b.put("target ");
      put_quantity(b, d.value, "mm");
      b.put(" from the shoulder, links reach ");
      put_quantity(b, d.limit, "mm");
      return;
    case Status::JointLimit:
    case Status::SoftLimit:
      put_index(b, "J", d.index);
      put_quantity(b, d.value, "deg");
      b.put(d.value > d.limit ? " above its upper limit " : " below its lower limit ");
      put_quantity(b, d.limit, "deg");
      return;
    case Status::Singular: {
      const char* unit = d.index > 0 ? "deg" : "mm";
      if (d.index > 0) {
        put_index(b, "J", d.index);
      } else {
        b.put("endpoint ");
      }
      put_quantity(b, d.value, unit);
      b.put(d.index > 0 ? " from its singular angle, " : " from the base axis, ");
      put_quantity(b, d.limit, unit);
      b.put(" needed");
      return;
    }
    case Status::Infeasible:
      if (d.value == 0 && d.limit == 0) {  // the planner names only the axis
        if (d.index > 0) {
          put_index(b, "axis ", d.index);
        } else {
          b.put("endpoint ");
        }
        b.put("cannot meet its limits");
        return;
      }
      put_axis_rate(b, d, " needed, ", " allowed");
      return;
    case Status::UnknownCommand:
      b.put("not a command (help lists them)");
      return;
    case Status::QueueFull:
      b.put("queue holds ");
      b.put_uint(d.limit > 0 ? static_cast<u32>(d.limit) : 0u);
      b.put(" motions, retry after motion_complete");
      return;
    case Status::NotAllowed:
      put_command(b, c);
      b.put(" not allowed while ");
      b.put(state_word(c.state));
      return;
    case Status::NotCalibrated:
      put_command(b, c);
      b.put(" needs calibrate first (arm at the calibration posture)");
      return;
    case Status::UnknownParameter:
      b.put('\'');
      b.put(c.name);
      b.put("' is not a parameter (params lists them)");
      return;
    case Status::AlarmLatched:
      put_command(b, c);
      b.put(" refused: alarm ");
      b.put_uint(status_code(c.latched));
      b.put(' ');
      b.put(status_name(c.latched));
      b.put(" latched, send clear");
      return;
    case Status::EmergencyStop:
      b.put("outputs off, send clear");
      return;
    case Status::SpeedLimit:
      put_axis_rate(b, d, " over its limit ", "");
      return;
    case Status::FollowingError:
      put_index(b, "axis ", d.index);
      b.put("lags ");
      put_quantity(b, d.value, "deg");
      b.put(", limit ");
      put_quantity(b, d.limit, "deg");
      return;
    case Status::Stall:
      put_index(b, "motor ", d.index);
      b.put("driven at ");
      put_quantity(b, d.value, "%");
      b.put(" duty, encoder still (threshold ");
      put_quantity(b, d.limit, "%");
      b.put(')');
      return;
    case Status::Collision:
      put_index(b, "motor ", d.index);
      b.put("effort off by ");
      put_quantity(b, d.value, "V");
      b.put(", limit ");
      put_quantity(b, d.limit, "V");
      return;
    case Status::LinkTimeout:
      b.put("host silent for ");
      put_quantity(b, d.value, "ms");
      b.put(", limit ");
      put_quantity(b, d.limit, "ms");
      return;
    case Status::ParamsCorrupt:
      if (c.has_request) {  // a set whose value could not be written
        b.put("the parameters could not be stored");
        return;
      }
      b.put("stored parameters failed their checksum, defaults loaded");
      return;
    case Status::ParamsVersion:
      b.put("stored parameters are version ");
      b.put_significant(d.value, 6);
      b.put(", expected ");
      b.put_significant(d.limit, 6);
      b.put(", defaults loaded");
      return;
    case Status::EncoderImplausible:
      put_index(b, "motor ", d.index);
      b.put("encoder jumped ");
      b.put_significant(d.value, 6);
      b.put(" counts, at most ");
      b.put_significant(d.limit, 6);
      b.put(" possible");
      return;
    case Status::LoopOverrun:
      b.put("cycle took ");
      put_quantity(b, d.value, "ms");
      b.put(", deadline ");
      put_quantity(b, d.limit, "ms");
      return;
    case Status::WatchdogReset:
      b.put("the watchdog restarted the controller");
      return;
    case Status::ServoTimeout:
      put_index(b, "servo ", d.index);
      b.put("silent for ");
      put_quantity(b, d.value, "ms");
      b.put(", limit ");
      put_quantity(b, d.limit, "ms");
      return;
    case Status::ServoFault:
      put_index(b, "servo ", d.index);
      b.put("reports fault flags ");
      b.put_significant(d.value, 6);
      return;
    case Status::BusOverload:
      b.put_significant(d.value, 6);
      b.put(" frames/s, the bus carries ");
      b.put_significant(d.limit, 6);
      return;
    case Status::MalformedFrame:
      put_index(b, "servo ", d.index);
      b.put("sent a frame that does not parse");
      return;
    default:  // Ok, and the framing codes (format.hpp writes those)
      break;
  }
  // Any other code: the detail as it is.
  put_index(b, "index ", d.index);
  b.put("value ");
  b.put_significant(d.value, 6);
  b.put(", limit ");
  b.put_significant(d.limit, 6);
}

}  // namespace protocol
}  // namespace tendril
