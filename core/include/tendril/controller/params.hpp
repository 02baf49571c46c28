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
#include "tendril/protocol/flash.hpp"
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

// The names of the parameters, in table order, and their units, each once: the characters of
// two tables in program memory on the AVR. Every field is exactly its text and NUL
// (tests/controller/param_names_test.cpp checks it), so the tables cost no more flash than the
// literals they replace.
struct ParamNames {
  char pid1_kp[8];
  char pid1_ki[8];
  char pid1_kd[8];
  char pid1_kff[9];
  char pid1_limit_v[13];
  char pid2_kp[8];
  char pid2_ki[8];
  char pid2_kd[8];
  char pid2_kff[9];
  char pid2_limit_v[13];
  char pid3_kp[8];
  char pid3_ki[8];
  char pid3_kd[8];
  char pid3_kff[9];
  char pid3_limit_v[13];
  char pid_tf_ms[10];
  char controller[11];
  char loop_hz[8];
  char j1_min_deg[11];
  char j1_max_deg[11];
  char j2_min_deg[11];
  char j2_max_deg[11];
  char j3_min_deg[11];
  char j3_max_deg[11];
  char soft_margin_deg[16];
  char speed_mm_s[11];
  char max_speed_mm_s[15];
  char reduced_speed_mm_s[19];
  char joint_speed_deg_s[18];
  char path_accel_mm_s2[17];
  char path_jerk_mm_s3[16];
  char axis_accel_deg_s2[18];
  char axis_jerk_deg_s3[17];
  char follow_err_deg[15];
  char in_position_deg[16];
  char settle_ms[10];
  char speed_tol_pct[14];
  char stall_duty_pct[15];
  char stall_ms[9];
  char collision_v[12];
  char collision_ms[13];
  char current_sense[14];
  char motor_r_ohm[12];
  char motor_tau_ms[13];
  char link_timeout_ms[16];
  char gripper_open_us[16];
  char gripper_close_us[17];
  char jog_duty_pct[13];
};

struct ParamUnits {
  char v_per_deg[6];    // "V/deg"
  char v_per_deg_s[8];  // "V/deg/s"
  char v_s_per_deg[8];  // "V*s/deg"
  char volt[2];         // "V"
  char ms[3];           // "ms"
  char none[1];         // ""
  char hz[3];           // "Hz"
  char deg[4];          // "deg"
  char mm_s[5];         // "mm/s"
  char deg_s[6];        // "deg/s"
  char mm_s2[7];        // "mm/s^2"
  char mm_s3[7];        // "mm/s^3"
  char deg_s2[8];       // "deg/s^2"
  char deg_s3[8];       // "deg/s^3"
  char percent[2];      // "%"
  char ohm[4];          // "ohm"
  char us[3];           // "us"
};

// A parameter: its name and unit are pointers into the tables above.
//
// On the AVR those tables are in program memory (8 KiB of RAM would otherwise hold their 670
// bytes of names and units): name and unit are read only through protocol::flash_char() (as
// protocol::FlashText, which the protocol's printers take, text.hpp; find_param_id() below
// compares with them so). On the host they are ordinary strings, and host code uses them as
// `const char*` as before; that is why they are not typed FlashText.
struct ParamDesc {
  const char* name;
  const char* unit;
  float def;
  float min;
  float max;
  u8 flags;
};

// The table. Joint-limit rows carry placeholders: param_bounds() takes them from the model.
// On the AVR the table is in program memory (833 bytes of RAM otherwise) and an entry is
// copied out of it.
inline ParamDesc param_desc(ParamId id) {
  static const ParamNames n
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_param_names")))
#endif
      = {
          "pid1_kp",           "pid1_ki",          "pid1_kd",          "pid1_kff",
          "pid1_limit_v",      "pid2_kp",          "pid2_ki",          "pid2_kd",
          "pid2_kff",          "pid2_limit_v",     "pid3_kp",          "pid3_ki",
          "pid3_kd",           "pid3_kff",         "pid3_limit_v",     "pid_tf_ms",
          "controller",        "loop_hz",          "j1_min_deg",       "j1_max_deg",
          "j2_min_deg",        "j2_max_deg",       "j3_min_deg",       "j3_max_deg",
          "soft_margin_deg",   "speed_mm_s",       "max_speed_mm_s",   "reduced_speed_mm_s",
          "joint_speed_deg_s", "path_accel_mm_s2", "path_jerk_mm_s3",  "axis_accel_deg_s2",
          "axis_jerk_deg_s3",  "follow_err_deg",   "in_position_deg",  "settle_ms",
          "speed_tol_pct",     "stall_duty_pct",   "stall_ms",         "collision_v",
          "collision_ms",      "current_sense",    "motor_r_ohm",      "motor_tau_ms",
          "link_timeout_ms",   "gripper_open_us",  "gripper_close_us", "jog_duty_pct",
      };
  static const ParamUnits u
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_param_units")))
#endif
      = {
          "V/deg", "V/deg/s", "V*s/deg", "V",       "ms",      "",  "Hz",  "deg", "mm/s",
          "deg/s", "mm/s^2",  "mm/s^3",  "deg/s^2", "deg/s^3", "%", "ohm", "us",
      };
  static const ParamDesc table[k_param_count]
#if defined(__AVR__)
      __attribute__((section(".progmem.data.tendril_params")))
#endif
      = {
          {n.pid1_kp, u.v_per_deg, 20.0f, 0.0f, 100.0f, k_param_any_state},
          {n.pid1_ki, u.v_per_deg_s, 100.0f, 0.0f, 1000.0f, k_param_any_state},
          {n.pid1_kd, u.v_s_per_deg, 0.1f, 0.0f, 10.0f, k_param_any_state},
          {n.pid1_kff, u.v_s_per_deg, 0.34f, 0.0f, 10.0f, k_param_any_state},
          {n.pid1_limit_v, u.volt, 22.0f, 0.0f, 22.0f, k_param_any_state},
          {n.pid2_kp, u.v_per_deg, 20.0f, 0.0f, 100.0f, k_param_any_state},
          {n.pid2_ki, u.v_per_deg_s, 100.0f, 0.0f, 1000.0f, k_param_any_state},
          {n.pid2_kd, u.v_s_per_deg, 0.1f, 0.0f, 10.0f, k_param_any_state},
          {n.pid2_kff, u.v_s_per_deg, 0.34f, 0.0f, 10.0f, k_param_any_state},
          {n.pid2_limit_v, u.volt, 22.0f, 0.0f, 22.0f, k_param_any_state},
          {n.pid3_kp, u.v_per_deg, 20.0f, 0.0f, 100.0f, k_param_any_state},
          {n.pid3_ki, u.v_per_deg_s, 100.0f, 0.0f, 1000.0f, k_param_any_state},
          {n.pid3_kd, u.v_s_per_deg, 0.1f, 0.0f, 10.0f, k_param_any_state},
          {n.pid3_kff, u.v_s_per_deg, 0.34f, 0.0f, 10.0f, k_param_any_state},
          {n.pid3_limit_v, u.volt, 22.0f, 0.0f, 22.0f, k_param_any_state},
          {n.pid_tf_ms, u.ms, 2.0f, 0.0f, 100.0f, k_param_any_state},
          {n.controller, u.none, 0.0f, 0.0f, 1.0f, k_param_integer},
          {n.loop_hz, u.hz, 1000.0f, 50.0f, 2000.0f, k_param_integer},
          {n.j1_min_deg, u.deg, 0.0f, 0.0f, 0.0f, 0},
          {n.j1_max_deg, u.deg, 0.0f, 0.0f, 0.0f, 0},
          {n.j2_min_deg, u.deg, 0.0f, 0.0f, 0.0f, 0},
          {n.j2_max_deg, u.deg, 0.0f, 0.0f, 0.0f, 0},
          {n.j3_min_deg, u.deg, 0.0f, 0.0f, 0.0f, 0},
          {n.j3_max_deg, u.deg, 0.0f, 0.0f, 0.0f, 0},
          {n.soft_margin_deg, u.deg, 1.0f, 0.0f, 10.0f, k_param_any_state},
          {n.speed_mm_s, u.mm_s, 100.0f, 1.0f, 1500.0f, k_param_any_state},
          {n.max_speed_mm_s, u.mm_s, 1000.0f, 10.0f, 1500.0f, 0},
          {n.reduced_speed_mm_s, u.mm_s, 250.0f, 10.0f, 250.0f, 0},
          {n.joint_speed_deg_s, u.deg_s, 50.0f, 1.0f, 100.0f, k_param_any_state},
          {n.path_accel_mm_s2, u.mm_s2, 2000.0f, 100.0f, 10000.0f, 0},
          {n.path_jerk_mm_s3, u.mm_s3, 20000.0f, 1000.0f, 200000.0f, 0},
          {n.axis_accel_deg_s2, u.deg_s2, 600.0f, 10.0f, 3000.0f, 0},
          {n.axis_jerk_deg_s3, u.deg_s3, 6000.0f, 100.0f, 60000.0f, 0},
          {n.follow_err_deg, u.deg, 5.0f, 0.1f, 90.0f, k_param_any_state},
          {n.in_position_deg, u.deg, 0.05f, 0.01f, 5.0f, k_param_any_state},
          {n.settle_ms, u.ms, 1000.0f, 0.0f, 10000.0f, k_param_any_state},
          {n.speed_tol_pct, u.percent, 10.0f, 0.0f, 100.0f, k_param_any_state},
          {n.stall_duty_pct, u.percent, 50.0f, 5.0f, 100.0f, k_param_any_state},
          {n.stall_ms, u.ms, 250.0f, 10.0f, 5000.0f, k_param_any_state},
          {n.collision_v, u.volt, 5.0f, 0.5f, 44.0f, k_param_any_state},
          {n.collision_ms, u.ms, 5.0f, 0.0f, 100.0f, k_param_any_state},
          {n.current_sense, u.none, 0.0f, 0.0f, 1.0f, k_param_integer | k_param_any_state},
          {n.motor_r_ohm, u.ohm, 4.4f, 0.1f, 100.0f, k_param_any_state},
          {n.motor_tau_ms, u.ms, 9.0f, 0.0f, 1000.0f, k_param_any_state},
          {n.link_timeout_ms, u.ms, 1000.0f, 0.0f, 60000.0f, k_param_integer | k_param_any_state},
          {n.gripper_open_us, u.us, 2000.0f, 500.0f, 2500.0f, k_param_integer | k_param_any_state},
          {n.gripper_close_us, u.us, 1000.0f, 500.0f, 2500.0f, k_param_integer | k_param_any_state},
          {n.jog_duty_pct, u.percent, 50.0f, 1.0f, 100.0f, k_param_any_state},
      };
  return protocol::flash_copy(table[static_cast<usize>(id)]);
}

// The id of a parameter name (NUL-terminated, in RAM); false if there is none.
inline bool find_param_id(const char* name, ParamId& out) {
  for (usize i = 0; i < k_param_count; ++i) {
    if (protocol::same_text(name, protocol::FlashText{param_desc(static_cast<ParamId>(i)).name})) {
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
