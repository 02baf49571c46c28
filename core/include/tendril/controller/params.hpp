// The worm-arm controller's parameters: one table of name, unit, default and range.
//
// Every value a user may tune through `set NAME VALUE` is here, in protocol units (deg, mm,
// ms, V, %), because that is what `params` shows and `set` takes; the controller converts to
// SI when it applies them (worm_controller.hpp). The table is the single place where a
// parameter's range is stated: `set` validates against it, the stored image is checked
// against it when loaded (param_store.hpp), and docs/controller.md lists it.
//
// The joint soft limits are the one exception to a fixed table: their default and their range
// are the arm model's joint ranges, so a soft limit can be narrowed but never set wider than
// the mechanism allows.
//
// Gains are per degree of drive-axis angle: kp 3.5 V/deg = 200 V/rad. The PID's integral gain
// is per degree-second, its derivative and feed-forward gains per degree per second.
#pragma once

#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/text.hpp"

namespace tendril {
namespace controller {

// The parameters, in table order, which is also the order of the stored image: any change of
// the order or the count needs a new k_param_version (param_store.hpp).
enum class ParamId : u8 {
  Pid1Kp = 0,
  Pid1Ki,
  Pid1Kd,
  Pid1Kff,
  Pid1LimitV,
  Pid2Kp,
  Pid2Ki,
  Pid2Kd,
  Pid2Kff,
  Pid2LimitV,
  Pid3Kp,
  Pid3Ki,
  Pid3Kd,
  Pid3Kff,
  Pid3LimitV,
  PidTfMs,    // derivative filter time constant
  Structure,  // 0: Tendril PID + feed-forward, 1: the paper's PD (section 7.9)
  LoopHz,     // control-loop rate
  J1MinDeg,
  J1MaxDeg,
  J2MinDeg,
  J2MaxDeg,
  J3MinDeg,
  J3MaxDeg,         // joint soft limits
  SoftMarginDeg,    // how far a measured joint may pass its soft limit before the alarm
  SpeedMmS,         // default endpoint speed of `move`
  MaxSpeedMmS,      // endpoint speed limit (moves are capped at it; the monitor enforces it)
  ReducedSpeedMmS,  // endpoint speed limit in reduced-speed mode
  JointSpeedDegS,   // default drive-axis speed of `joints`
  PathAccelMmS2,
  PathJerkMmS3,
  AxisAccelDegS2,
  AxisJerkDegS3,
  FollowErrDeg,   // following-error limit per drive axis
  InPositionDeg,  // a motion is complete when every axis is this close to its target
  SettleMs,       // ... or this long after its trajectory ended, whichever comes first
  SpeedTolPct,    // speed monitor tolerance over the speed limits
  StallDutyPct,
  StallMs,
  CollisionV,     // collision residual threshold
  CollisionMs,    // collision residual filter time constant
  CurrentSense,   // 0: effort from voltage and speed, 1: from the measured current
  MotorROhm,      // motor winding resistance (for the current-based residual)
  MotorTauMs,     // motor mechanical time constant (the inertia part of the prediction)
  LinkTimeoutMs,  // link watchdog; 0 = off
  GripperOpenUs,
  GripperCloseUs,
  JogDutyPct,  // default jog duty
  Count
};

constexpr usize k_param_count = static_cast<usize>(ParamId::Count);

// Flags of a parameter.
constexpr u8 k_param_any_state = 1;  // settable while the arm moves (else: only at rest)
constexpr u8 k_param_integer = 2;    // the value must be a whole number

struct ParamDesc {
  const char* name;
  const char* unit;
  float def;
  float min;
  float max;
  u8 flags;
};

// The table. Joint-limit rows carry placeholders: param_bounds() takes them from the model.
// On the AVR the table is in program memory (833 bytes of RAM otherwise; the strings it
// points to stay in RAM) and an entry is copied out of it.
inline ParamDesc param_desc(ParamId id) {
  static const ParamDesc table[k_param_count]
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_params")))
#endif
      = {
      {"pid1_kp", "V/deg", 20.0f, 0.0f, 100.0f, k_param_any_state},
      {"pid1_ki", "V/deg/s", 100.0f, 0.0f, 1000.0f, k_param_any_state},
      {"pid1_kd", "V*s/deg", 0.1f, 0.0f, 10.0f, k_param_any_state},
      {"pid1_kff", "V*s/deg", 0.34f, 0.0f, 10.0f, k_param_any_state},
      {"pid1_limit_v", "V", 22.0f, 0.0f, 22.0f, k_param_any_state},
      {"pid2_kp", "V/deg", 20.0f, 0.0f, 100.0f, k_param_any_state},
      {"pid2_ki", "V/deg/s", 100.0f, 0.0f, 1000.0f, k_param_any_state},
      {"pid2_kd", "V*s/deg", 0.1f, 0.0f, 10.0f, k_param_any_state},
      {"pid2_kff", "V*s/deg", 0.34f, 0.0f, 10.0f, k_param_any_state},
      {"pid2_limit_v", "V", 22.0f, 0.0f, 22.0f, k_param_any_state},
      {"pid3_kp", "V/deg", 20.0f, 0.0f, 100.0f, k_param_any_state},
      {"pid3_ki", "V/deg/s", 100.0f, 0.0f, 1000.0f, k_param_any_state},
      {"pid3_kd", "V*s/deg", 0.1f, 0.0f, 10.0f, k_param_any_state},
      {"pid3_kff", "V*s/deg", 0.34f, 0.0f, 10.0f, k_param_any_state},
      {"pid3_limit_v", "V", 22.0f, 0.0f, 22.0f, k_param_any_state},
      {"pid_tf_ms", "ms", 2.0f, 0.0f, 100.0f, k_param_any_state},
      {"controller", "", 0.0f, 0.0f, 1.0f, k_param_integer},
      {"loop_hz", "Hz", 1000.0f, 50.0f, 2000.0f, k_param_integer},
      {"j1_min_deg", "deg", 0.0f, 0.0f, 0.0f, 0},
      {"j1_max_deg", "deg", 0.0f, 0.0f, 0.0f, 0},
      {"j2_min_deg", "deg", 0.0f, 0.0f, 0.0f, 0},
      {"j2_max_deg", "deg", 0.0f, 0.0f, 0.0f, 0},
      {"j3_min_deg", "deg", 0.0f, 0.0f, 0.0f, 0},
      {"j3_max_deg", "deg", 0.0f, 0.0f, 0.0f, 0},
      {"soft_margin_deg", "deg", 1.0f, 0.0f, 10.0f, k_param_any_state},
      {"speed_mm_s", "mm/s", 100.0f, 1.0f, 1500.0f, k_param_any_state},
      {"max_speed_mm_s", "mm/s", 1000.0f, 10.0f, 1500.0f, 0},
      {"reduced_speed_mm_s", "mm/s", 250.0f, 10.0f, 250.0f, 0},
      {"joint_speed_deg_s", "deg/s", 50.0f, 1.0f, 100.0f, k_param_any_state},
      {"path_accel_mm_s2", "mm/s^2", 2000.0f, 100.0f, 10000.0f, 0},
      {"path_jerk_mm_s3", "mm/s^3", 20000.0f, 1000.0f, 200000.0f, 0},
      {"axis_accel_deg_s2", "deg/s^2", 600.0f, 10.0f, 3000.0f, 0},
      {"axis_jerk_deg_s3", "deg/s^3", 6000.0f, 100.0f, 60000.0f, 0},
      {"follow_err_deg", "deg", 5.0f, 0.1f, 90.0f, k_param_any_state},
      {"in_position_deg", "deg", 0.05f, 0.01f, 5.0f, k_param_any_state},
      {"settle_ms", "ms", 1000.0f, 0.0f, 10000.0f, k_param_any_state},
      {"speed_tol_pct", "%", 10.0f, 0.0f, 100.0f, k_param_any_state},
      {"stall_duty_pct", "%", 50.0f, 5.0f, 100.0f, k_param_any_state},
      {"stall_ms", "ms", 250.0f, 10.0f, 5000.0f, k_param_any_state},
      {"collision_v", "V", 5.0f, 0.5f, 44.0f, k_param_any_state},
      {"collision_ms", "ms", 5.0f, 0.0f, 100.0f, k_param_any_state},
      {"current_sense", "", 0.0f, 0.0f, 1.0f, k_param_integer | k_param_any_state},
      {"motor_r_ohm", "ohm", 4.4f, 0.1f, 100.0f, k_param_any_state},
      {"motor_tau_ms", "ms", 9.0f, 0.0f, 1000.0f, k_param_any_state},
      {"link_timeout_ms", "ms", 1000.0f, 0.0f, 60000.0f, k_param_integer | k_param_any_state},
      {"gripper_open_us", "us", 2000.0f, 500.0f, 2500.0f, k_param_integer | k_param_any_state},
      {"gripper_close_us", "us", 1000.0f, 500.0f, 2500.0f, k_param_integer | k_param_any_state},
      {"jog_duty_pct", "%", 50.0f, 1.0f, 100.0f, k_param_any_state},
  };
#if defined(__AVR__)
  ParamDesc d;
  const char* src = reinterpret_cast<const char*>(&table[static_cast<usize>(id)]);
  char* dst = reinterpret_cast<char*>(&d);
  for (usize i = 0; i < sizeof(ParamDesc); ++i) dst[i] = protocol::flash_char(src + i);
  return d;
#else
  return table[static_cast<usize>(id)];
#endif
}

// Name comparison without the standard library.
inline bool same_name(const char* a, const char* b) {
  while (*a != 0 && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

// The id of a parameter name; false if there is none.
inline bool find_param_id(const char* name, ParamId& out) {
  for (usize i = 0; i < k_param_count; ++i) {
    if (same_name(param_desc(static_cast<ParamId>(i)).name, name)) {
      out = static_cast<ParamId>(i);
      return true;
    }
  }
  return false;
}

// Default and range of a parameter (protocol units).
template <typename T>
struct ParamBounds {
  T def;
  T min;
  T max;
};

// Rounds a model-derived bound (deg) to 1e-3 deg so that the printed range reads as typed.
template <typename T>
inline T round_millideg(T deg) {
  const T k = static_cast<T>(1000);
  const T x = deg * k;
  const long r = static_cast<long>(x < 0 ? x - static_cast<T>(0.5) : x + static_cast<T>(0.5));
  return static_cast<T>(r) / k;
}

template <typename T>
inline ParamBounds<T> param_bounds(ParamId id, const worm3dof::Model<T>& m) {
  const usize i = static_cast<usize>(id);
  const usize first = static_cast<usize>(ParamId::J1MinDeg);
  if (i >= first && i < first + 6) {
    const usize joint = (i - first) / 2;
    const T lo = round_millideg(math::rad_to_deg(m.joint_rad[joint].min));
    const T hi = round_millideg(math::rad_to_deg(m.joint_rad[joint].max));
    return ParamBounds<T>{(i - first) % 2 == 0 ? lo : hi, lo, hi};
  }
  const ParamDesc& d = param_desc(id);
  return ParamBounds<T>{static_cast<T>(d.def), static_cast<T>(d.min), static_cast<T>(d.max)};
}

// The parameter values, in table order and protocol units.
template <typename T>
struct Params {
  T v[k_param_count];

  T operator[](ParamId id) const { return v[static_cast<usize>(id)]; }
  T& operator[](ParamId id) { return v[static_cast<usize>(id)]; }
};

template <typename T>
inline Params<T> default_params(const worm3dof::Model<T>& m) {
  Params<T> p{};
  for (usize i = 0; i < k_param_count; ++i) p.v[i] = param_bounds(static_cast<ParamId>(i), m).def;
  return p;
}

// Why a value is refused, and the bound it passes.
template <typename T>
struct ParamCheck {
  bool ok;
  T limit;  // the bound passed (protocol units), when !ok
};

// Whether `value` may be given to `id` with the other values as in `p`: finite, within the
// range (a rounding's worth of slack), whole for integer parameters, and a soft limit's
// minimum below its maximum.
template <typename T>
inline ParamCheck<T> check_param(ParamId id, T value, const Params<T>& p,
                                 const worm3dof::Model<T>& m) {
  const ParamBounds<T> b = param_bounds(id, m);
  if (!math::isfinite(value)) return ParamCheck<T>{false, b.max};
  const T slack = static_cast<T>(1e-5f) * (math::fabs(b.min) + math::fabs(b.max) + 1);
  if (value < b.min - slack) return ParamCheck<T>{false, b.min};
  if (value > b.max + slack) return ParamCheck<T>{false, b.max};
  if ((param_desc(id).flags & k_param_integer) != 0 &&
      value != static_cast<T>(static_cast<long>(value))) {
    return ParamCheck<T>{false, static_cast<T>(static_cast<long>(value))};
  }
  const usize i = static_cast<usize>(id);
  const usize first = static_cast<usize>(ParamId::J1MinDeg);
  if (i >= first && i < first + 6) {
    const bool is_min = (i - first) % 2 == 0;
    const T other = p.v[is_min ? i + 1 : i - 1];
    if (is_min && !(value < other)) return ParamCheck<T>{false, other};
    if (!is_min && !(value > other)) return ParamCheck<T>{false, other};
  }
  return ParamCheck<T>{true, 0};
}

// The value as stored after validation: clamped onto the range (the slack above).
template <typename T>
inline T clamp_param(ParamId id, T value, const worm3dof::Model<T>& m) {
  const ParamBounds<T> b = param_bounds(id, m);
  return math::clamp(value, b.min, b.max);
}

}  // namespace controller
}  // namespace tendril
