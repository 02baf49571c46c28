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
#include "tendril/protocol/flash.hpp"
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
  LinkTimeoutMs,  // host silence while the arm moves before a controlled stop (0 = off)
  Count
};

constexpr usize k_param_count = static_cast<usize>(ParamId::Count);

// The names, in ParamId order, and the units, each once: the characters of two tables in
// program memory on the AVR, as the worm arm's (params.hpp, which explains why); every field is
// exactly its text and NUL.
struct ParamNames {
  char loop_hz[8];
  char move_speed_mm_s[16];
  char path_accel_mm_s2[17];
  char path_jerk_mm_s3[16];
  char speed_pct[10];
  char follow_slider_mm[17];
  char follow_joint_deg[17];
  char limit_margin_mm[16];
  char limit_margin_deg[17];
  char duck_clearance_mm[18];
  char base_timeout_ms[16];
  char ik_policy[10];
  char stop_ms[8];
  char seg1_kp[8];
  char seg1_ki[8];
  char seg1_kd[8];
  char seg2_kp[8];
  char seg2_ki[8];
  char seg2_kd[8];
  char seg3_kp[8];
  char seg3_ki[8];
  char seg3_kd[8];
  char servo_delay_ms[15];
  char slider_lag_ms[14];
  char link_timeout_ms[16];
};

struct ParamUnits {
  char hz[3];       // "Hz"
  char mm_s[5];     // "mm/s"
  char mm_s2[7];    // "mm/s^2"
  char mm_s3[7];    // "mm/s^3"
  char percent[2];  // "%"
  char mm[3];       // "mm"
  char deg[4];      // "deg"
  char ms[3];       // "ms"
  char none[1];     // ""
  char per_s[4];    // "1/s"
  char per_s2[6];   // "1/s^2"
};

inline const ParamNames& param_names() {
  static const ParamNames n
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_lx_param_names")))
#endif
      = {
          "loop_hz",          "move_speed_mm_s",   "path_accel_mm_s2", "path_jerk_mm_s3",
          "speed_pct",        "follow_slider_mm",  "follow_joint_deg", "limit_margin_mm",
          "limit_margin_deg", "duck_clearance_mm", "base_timeout_ms",  "ik_policy",
          "stop_ms",          "seg1_kp",           "seg1_ki",          "seg1_kd",
          "seg2_kp",          "seg2_ki",           "seg2_kd",          "seg3_kp",
          "seg3_ki",          "seg3_kd",           "servo_delay_ms",   "slider_lag_ms",
          "link_timeout_ms",
      };
  return n;
}

inline const ParamUnits& param_units() {
  static const ParamUnits u
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_lx_param_units")))
#endif
      = {
          "Hz", "mm/s", "mm/s^2", "mm/s^3", "%", "mm", "deg", "ms", "", "1/s", "1/s^2",
      };
  return u;
}

// name and unit point into the tables above: on the AVR read them only through
// protocol::flash_char() (as the protocol's printers do); on the host they are ordinary strings.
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
  const ParamNames& n = param_names();
  const ParamUnits& u = param_units();
  switch (id) {
    case ParamId::LoopHz:
      return ParamSpec<T>{n.loop_hz, u.hz, 1000, 20, 2000};
    case ParamId::MoveSpeedMmS:
      return ParamSpec<T>{n.move_speed_mm_s, u.mm_s, 200, 1, 1500};
    case ParamId::PathAccelMmS2:
      return ParamSpec<T>{n.path_accel_mm_s2, u.mm_s2, 1000, 10, 20000};
    case ParamId::PathJerkMmS3:
      return ParamSpec<T>{n.path_jerk_mm_s3, u.mm_s3, 10000, 100, 1000000};
    case ParamId::SpeedPct:
      return ParamSpec<T>{n.speed_pct, u.percent, 50, 1, 100};
    case ParamId::FollowSliderMm:
      return ParamSpec<T>{n.follow_slider_mm, u.mm, 10, static_cast<T>(0.1), 200};
    case ParamId::FollowJointDeg:
      return ParamSpec<T>{n.follow_joint_deg, u.deg, 5, static_cast<T>(0.1), 90};
    case ParamId::MarginMm:
      return ParamSpec<T>{n.limit_margin_mm, u.mm, 2, 0, 50};
    case ParamId::MarginDeg:
      return ParamSpec<T>{n.limit_margin_deg, u.deg, 2, 0, 20};
    case ParamId::DuckClearanceMm:
      return ParamSpec<T>{n.duck_clearance_mm, u.mm, 20, 0, 200};
    case ParamId::BaseTimeoutMs:
      return ParamSpec<T>{n.base_timeout_ms, u.ms, 500, 10, 10000};
    case ParamId::IkPolicy:
      return ParamSpec<T>{n.ik_policy, u.none, 0, 0, 2};
    case ParamId::StopMs:
      return ParamSpec<T>{n.stop_ms, u.ms, 300, 10, 5000};
    case ParamId::Seg1Kp:
    case ParamId::Seg2Kp:
    case ParamId::Seg3Kp: {
      const usize k = (static_cast<usize>(id) - static_cast<usize>(ParamId::Seg1Kp)) / 3;
      const char* names[3] = {n.seg1_kp, n.seg2_kp, n.seg3_kp};
      return ParamSpec<T>{names[k], u.per_s, g.gains[k].kp, 0, 200};
    }
    case ParamId::Seg1Ki:
    case ParamId::Seg2Ki:
    case ParamId::Seg3Ki: {
      const usize k = (static_cast<usize>(id) - static_cast<usize>(ParamId::Seg1Ki)) / 3;
      const char* names[3] = {n.seg1_ki, n.seg2_ki, n.seg3_ki};
      return ParamSpec<T>{names[k], u.per_s2, g.gains[k].ki, 0, 2000};
    }
    case ParamId::Seg1Kd:
    case ParamId::Seg2Kd:
    case ParamId::Seg3Kd: {
      const usize k = (static_cast<usize>(id) - static_cast<usize>(ParamId::Seg1Kd)) / 3;
      const char* names[3] = {n.seg1_kd, n.seg2_kd, n.seg3_kd};
      return ParamSpec<T>{names[k], u.none, g.gains[k].kd, 0, 10};
    }
    case ParamId::ServoDelayMs:
      return ParamSpec<T>{n.servo_delay_ms, u.ms, 10, 0, 100};
    case ParamId::SliderLagMs:
      return ParamSpec<T>{n.slider_lag_ms, u.ms, 2, 0, 100};
    case ParamId::LinkTimeoutMs:
      return ParamSpec<T>{n.link_timeout_ms, u.ms, 1000, 0, 60000};
    case ParamId::Count:
      break;
  }
  return ParamSpec<T>{u.none, u.none, 0, 0, 0};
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
    if (protocol::same_text(name,
                            protocol::FlashText{param_spec<T>(static_cast<ParamId>(i)).name})) {
      out = static_cast<ParamId>(i);
      return true;
    }
  }
  return false;
}

}  // namespace lx
}  // namespace controller
}  // namespace tendril
