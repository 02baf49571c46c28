// The LingXtend controller's parameters: one table of name, unit, default and range.
//
// In protocol units (mm, deg, ms, Hz, %), as `params` shows them and `set` takes them; the
// controller converts to SI when it applies them (lingxtend_controller.hpp). The servo HAL
// has no parameter storage, so values last until the controller restarts: the host keeps a
// tuned set and sends it after `boot`. docs/controller.md ("LingXtend") explains each one.
//
// The slider gains are those of the paper's segmented PID (section III.C): one kp, ki, kd per
// range of rail distance, [0, 10], [10, 500] and [500, 1212] mm (control/gain_schedule.hpp).
// The paper gives no values; the defaults are the schedule's placeholders.
#pragma once

#include "tendril/control/gain_schedule.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/text.hpp"

namespace tendril {
namespace controller {
namespace lx {

enum class ParamId : u8 {
  LoopHz = 0,     // control-loop rate: 60 (the paper) or 1000 (ours), anything between
  MoveSpeedMmS,   // tool-tip speed of `move` along its line
  PathAccelMmS2,  // ... its acceleration and jerk
  PathJerkMmS3,
  SpeedPct,         // the inputs' rate limits of the model, scaled (joints, linear10, duck,
                    // rotate, stops)
  FollowSliderMm,   // following-error limit of a slider
  FollowJointDeg,   // ... of a joint
  MarginMm,         // how far a measured slider or the gap may pass its limit before the alarm
  MarginDeg,        // ... a joint
  DuckClearanceMm,  // kept between the arm and a bar's underside when ducking
  BaseTimeoutMs,    // `hold`: the longest wait between two `base` updates
  IkPolicy,         // posture of `move`: 0 nearest, 1 least slider travel, 2 most clearance
  StopMs,           // controlled stop: time to ramp the motion's speed to zero
  Seg1Kp,           // slider PID, rail [0, 10] mm: kp (1/s), ki (1/s^2), kd (-)
  Seg1Ki,
  Seg1Kd,
  Seg2Kp,  // [10, 500] mm
  Seg2Ki,
  Seg2Kd,
  Seg3Kp,  // [500, 1212] mm
  Seg3Ki,
  Seg3Kd,
  ServoDelayMs,  // from write() to a drive following the setpoints (CANopen: two sync periods)
  SliderLagMs,   // the slider drives' velocity loop, as a first-order time constant
  Count
};

constexpr usize k_param_count = static_cast<usize>(ParamId::Count);

template <typename T>
struct ParamSpec {
  const char* name;
  const char* unit;
  T value;  // default
  T min;
  T max;
};

// The table, in ParamId order.
template <typename T>
inline ParamSpec<T> param_spec(ParamId id) {
  const control::GainSchedule<T, 3> g = control::lingxtend_rail_schedule<T>();
  switch (id) {
    case ParamId::LoopHz:
      return ParamSpec<T>{"loop_hz", "Hz", 1000, 20, 2000};
    case ParamId::MoveSpeedMmS:
      return ParamSpec<T>{"move_speed_mm_s", "mm/s", 200, 1, 1500};
    case ParamId::PathAccelMmS2:
      return ParamSpec<T>{"path_accel_mm_s2", "mm/s^2", 1000, 10, 20000};
    case ParamId::PathJerkMmS3:
      return ParamSpec<T>{"path_jerk_mm_s3", "mm/s^3", 10000, 100, 1000000};
    case ParamId::SpeedPct:
      return ParamSpec<T>{"speed_pct", "%", 50, 1, 100};
    case ParamId::FollowSliderMm:
      return ParamSpec<T>{"follow_slider_mm", "mm", 10, static_cast<T>(0.1), 200};
    case ParamId::FollowJointDeg:
      return ParamSpec<T>{"follow_joint_deg", "deg", 5, static_cast<T>(0.1), 90};
    case ParamId::MarginMm:
      return ParamSpec<T>{"limit_margin_mm", "mm", 2, 0, 50};
    case ParamId::MarginDeg:
      return ParamSpec<T>{"limit_margin_deg", "deg", 2, 0, 20};
    case ParamId::DuckClearanceMm:
      return ParamSpec<T>{"duck_clearance_mm", "mm", 20, 0, 200};
    case ParamId::BaseTimeoutMs:
      return ParamSpec<T>{"base_timeout_ms", "ms", 500, 10, 10000};
    case ParamId::IkPolicy:
      return ParamSpec<T>{"ik_policy", "", 0, 0, 2};
    case ParamId::StopMs:
      return ParamSpec<T>{"stop_ms", "ms", 300, 10, 5000};
    case ParamId::Seg1Kp:
    case ParamId::Seg2Kp:
    case ParamId::Seg3Kp: {
      const usize k = (static_cast<usize>(id) - static_cast<usize>(ParamId::Seg1Kp)) / 3;
      const char* names[3] = {"seg1_kp", "seg2_kp", "seg3_kp"};
      return ParamSpec<T>{names[k], "1/s", g.gains[k].kp, 0, 200};
    }
    case ParamId::Seg1Ki:
    case ParamId::Seg2Ki:
    case ParamId::Seg3Ki: {
      const usize k = (static_cast<usize>(id) - static_cast<usize>(ParamId::Seg1Ki)) / 3;
      const char* names[3] = {"seg1_ki", "seg2_ki", "seg3_ki"};
      return ParamSpec<T>{names[k], "1/s^2", g.gains[k].ki, 0, 2000};
    }
    case ParamId::Seg1Kd:
    case ParamId::Seg2Kd:
    case ParamId::Seg3Kd: {
      const usize k = (static_cast<usize>(id) - static_cast<usize>(ParamId::Seg1Kd)) / 3;
      const char* names[3] = {"seg1_kd", "seg2_kd", "seg3_kd"};
      return ParamSpec<T>{names[k], "", g.gains[k].kd, 0, 10};
    }
    case ParamId::ServoDelayMs:
      return ParamSpec<T>{"servo_delay_ms", "ms", 10, 0, 100};
    case ParamId::SliderLagMs:
      return ParamSpec<T>{"slider_lag_ms", "ms", 2, 0, 100};
    case ParamId::Count:
      break;
  }
  return ParamSpec<T>{"", "", 0, 0, 0};
}

template <typename T>
struct Params {
  T v[k_param_count];
  T operator[](ParamId id) const { return v[static_cast<usize>(id)]; }
  T& operator[](ParamId id) { return v[static_cast<usize>(id)]; }
};

template <typename T>
inline Params<T> default_params() {
  Params<T> p{};
  for (usize i = 0; i < k_param_count; ++i) p.v[i] = param_spec<T>(static_cast<ParamId>(i)).value;
  return p;
}

// The parameter called `name` (lower case, NUL-terminated).
template <typename T>
inline bool find_param_id(const char* name, ParamId& out) {
  for (usize i = 0; i < k_param_count; ++i) {
    const ParamSpec<T> s = param_spec<T>(static_cast<ParamId>(i));
    usize k = 0;
    while (s.name[k] != '\0' && s.name[k] == name[k]) ++k;
    if (s.name[k] == '\0' && name[k] == '\0') {
      out = static_cast<ParamId>(i);
      return true;
    }
  }
  return false;
}

}  // namespace lx
}  // namespace controller
}  // namespace tendril
