// The worm-arm controller's safety monitors. Each one measures one thing, compares it with
// its threshold and, when passed, returns a Fault naming its code, the joint or motor, the
// value and the limit (protocol units: deg, deg/s, mm/s, V, %, counts, ms). The controller
// latches the first fault into the alarm and turns the outputs off (worm_controller.hpp);
// docs/controller.md explains each threshold and how to tune it.
//
//   check_soft_limits      SoftLimit 510: a measured joint beyond its soft range + margin
//   SpeedMonitor           SpeedLimit 511: measured endpoint or drive-axis speed over the limit
//   check_following_error  FollowingError 512: |axis setpoint - axis measurement| over the limit
//   StallMonitor           Stall 513: driven above a duty for a time with no encoder count
//   CollisionMonitor       Collision 514: drive effort departs from what the motion predicts
//   LinkWatchdog           LinkTimeout 515: the host silent for longer than the timeout
//   check_encoder_jumps    EncoderImplausible 518: more counts in a cycle than the motor can turn
#pragma once

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/controller/fault.hpp"
#include "tendril/controller/link_watchdog.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

// The soft joint ranges (theta1..theta4; theta4's follows from theta2's and theta3's) and the
// bounds that trip, `margin_rad` outside them: derived once per parameter change, so that a
// cycle only compares.
template <typename T>
struct SoftBounds {
  worm3dof::Range<T> range[4];  // the soft ranges (rad), named in the fault
  worm3dof::Range<T> trip[4];   // range widened by the margin on both sides (rad)
};

template <typename T>
inline SoftBounds<T> make_soft_bounds(const worm3dof::Model<T>& soft, T margin_rad) {
  SoftBounds<T> b{};
  for (usize i = 0; i < 4; ++i) {
    const worm3dof::Range<T> r = i < 3 ? soft.joint_rad[i] : worm3dof::theta4_range(soft);
    b.range[i] = r;
    b.trip[i] = worm3dof::Range<T>{r.min - margin_rad, r.max + margin_rad};
  }
  return b;
}

// SoftLimit: the first joint (theta1..theta4) measured outside its trip bounds (or not
// finite). Detail: the joint, its angle and the soft bound it passed (deg).
template <typename T>
inline Fault<T> check_soft_limits(const SoftBounds<T>& b, const worm3dof::Joints<T>& q) {
  for (usize i = 0; i < 4; ++i) {
    if (q[i] < b.trip[i].min || q[i] > b.trip[i].max || !math::isfinite(q[i])) {
      const T bound = q[i] < b.range[i].min ? b.range[i].min : b.range[i].max;
      return make_fault(Status::SoftLimit, static_cast<i8>(i + 1), math::rad_to_deg(q[i]),
                        math::rad_to_deg(bound));
    }
  }
  return no_fault<T>();
}

// The same against the soft ranges of `soft` and `margin_rad`.
template <typename T>
inline Fault<T> check_soft_limits(const worm3dof::Model<T>& soft, const worm3dof::Joints<T>& q,
                                  T margin_rad) {
  return check_soft_limits(make_soft_bounds(soft, margin_rad), q);
}

// FollowingError: the first drive axis whose setpoint and measurement differ by more than
// `limit_rad`. Detail: the axis, the signed error setpoint - measurement and the limit (deg).
template <typename T>
inline Fault<T> check_following_error(const Vec3<T>& setpoint, const Vec3<T>& measured,
                                      T limit_rad) {
  for (usize i = 0; i < 3; ++i) {
    const T e = setpoint[i] - measured[i];
    if (math::fabs(e) > limit_rad) {
      return make_fault(Status::FollowingError, static_cast<i8>(i + 1), math::rad_to_deg(e),
                        math::rad_to_deg(limit_rad));
    }
  }
  return no_fault<T>();
}

// Most encoder counts a motor can make in dt_s: twice its unloaded speed (a motor cannot
// turn faster than that on the supply; the factor 2 covers overspeed when back-driven and a
// late cycle's rounding) plus 4 counts of edge jitter.
template <typename T>
inline T max_plausible_counts(const worm3dof::Model<T>& m, T dt_s) {
  const T per_s = worm3dof::counts_per_gearmotor_rev(m) * m.drive.gearmotor_no_load_speed_rad_s /
                  (static_cast<T>(2) * math::pi<T>());
  return static_cast<T>(2) * per_s * dt_s + static_cast<T>(4);
}

// EncoderImplausible: the first motor whose count moved by more than `max_counts` since the
// last cycle. Detail: the motor, the jump and the limit (counts).
template <typename T>
inline Fault<T> check_encoder_jumps(const i32 (&prev)[3], const i32 (&now)[3], T max_counts) {
  for (usize i = 0; i < 3; ++i) {
    const i32 d = static_cast<i32>(static_cast<u32>(now[i]) - static_cast<u32>(prev[i]));
    const T jump = static_cast<T>(d < 0 ? -d : d);
    if (jump > max_counts) {
      return make_fault(Status::EncoderImplausible, static_cast<i8>(i + 1), static_cast<T>(d),
                        max_counts);
    }
  }
  return no_fault<T>();
}

// SpeedLimit: endpoint speed (from the FK of the measured joints) and drive-axis speeds
// (from the encoders), each a difference over one sampling window (the controller samples
// about every 10 ms, so one encoder count is worth ~0.03 rad/s, well under the tolerance).
template <typename T>
class SpeedMonitor {
 public:
  void reset() { have_ = false; }

  // One window of dt_s ending with endpoint p_m (m) and axis angles a_rad (rad). Limits in
  // m/s and rad/s; tol the fraction they may be passed by. Detail: index 0 for the endpoint
  // (mm/s), the axis 1..3 otherwise (deg/s).
  Fault<T> update(const Vec3<T>& p_m, const Vec3<T>& a_rad, T dt_s, T endpoint_limit_m_s,
                  T axis_limit_rad_s, T tol) {
    Fault<T> f = no_fault<T>();
    if (have_ && dt_s > 0) {
      const T inv_dt = static_cast<T>(1) / dt_s;  // one division for the four speeds
      endpoint_m_s_ = norm(p_m - p_) * inv_dt;
      const T k = static_cast<T>(1) + tol;
      for (usize i = 0; i < 3 && !f.raised(); ++i) {
        axis_rad_s_[i] = (a_rad[i] - a_[i]) * inv_dt;
        if (math::fabs(axis_rad_s_[i]) > k * axis_limit_rad_s) {
          f = make_fault(Status::SpeedLimit, static_cast<i8>(i + 1),
                         math::rad_to_deg(axis_rad_s_[i]), math::rad_to_deg(axis_limit_rad_s));
        }
      }
      if (!f.raised() && endpoint_m_s_ > k * endpoint_limit_m_s) {
        f = make_fault(Status::SpeedLimit, 0, endpoint_m_s_ * static_cast<T>(1000),
                       endpoint_limit_m_s * static_cast<T>(1000));
      }
    }
    p_ = p_m;
    a_ = a_rad;
    have_ = true;
    return f;
  }

  T endpoint_speed_m_s() const { return endpoint_m_s_; }
  T axis_speed_rad_s(usize i) const { return axis_rad_s_[i]; }

 private:
  Vec3<T> p_{};
  Vec3<T> a_{};
  Vec3<T> axis_rad_s_{};
  T endpoint_m_s_ = 0;
  bool have_ = false;
};

// Stall: a motor driven at |duty| >= threshold whose encoder count has not changed for longer
// than the time limit. Detail: the motor, its duty and the threshold (%).
template <typename T>
class StallMonitor {
 public:
  void reset(const i32 (&counts)[3]) {
    for (usize i = 0; i < 3; ++i) {
      last_[i] = counts[i];
      stalled_us_[i] = 0;
    }
  }

  // duty: |duty| as a fraction of full (0..1) applied during the cycle of dt_us that ended
  // with `counts`.
  Fault<T> update(const T (&duty)[3], const i32 (&counts)[3], u32 dt_us, T duty_threshold,
                  u32 time_limit_us) {
    Fault<T> f = no_fault<T>();
    for (usize i = 0; i < 3; ++i) {
      if (duty[i] >= duty_threshold && counts[i] == last_[i]) {
        if (stalled_us_[i] < 0x80000000u) stalled_us_[i] += dt_us;
        if (stalled_us_[i] > time_limit_us && !f.raised()) {
          f = make_fault(Status::Stall, static_cast<i8>(i + 1), duty[i] * static_cast<T>(100),
                         duty_threshold * static_cast<T>(100));
        }
      } else {
        stalled_us_[i] = 0;
        last_[i] = counts[i];
      }
    }
    return f;
  }

  u32 stalled_us(usize i) const { return stalled_us_[i]; }

 private:
  i32 last_[3] = {0, 0, 0};
  u32 stalled_us_[3] = {0, 0, 0};
};

template <typename T>
struct CollisionParams {
  T threshold_v;     // |filtered residual| above this trips (V)
  T filter_s;        // first-order low-pass of the residual (s)
  T k_emf_v_s;       // back-EMF constant at the axis (V s/rad): supply / unloaded axis speed
  T tau_s;           // motor mechanical time constant (s): effort for the planned acceleration
  bool use_current;  // effort from the measured current instead of voltage and speed
  T r_ohm;           // winding resistance, for use_current
};

// Collision (section 9.5 of the paper: compare the motor effort with what the task predicts).
// The effort is the part of the motor voltage that makes torque, R i = V - K_e w: from the
// applied voltage and the measured axis speed, or from the measured current. The motion
// predicts the effort of its planned acceleration, K_e tau_m alpha (a DC motor on an inertia:
// V = K_e (w + tau_m w')); gravity is held by the worm gears and free motion needs little
// more. The residual effort - prediction, low-passed, trips past the threshold. An obstacle
// stops the axis at once, so the K_e w term alone makes the residual jump by K_e w (13.6 V
// per rad/s on the paper's motors) and the position error ramps the PID's output on top.
template <typename T>
class CollisionMonitor {
 public:
  void reset(const Vec3<T>& axes_rad) {
    a_ = axes_rad;
    for (usize i = 0; i < 3; ++i) r_[i] = 0;
    have_ = true;
  }

  // One cycle of dt_s: v the applied motor voltages (V), axes the measured angles (rad),
  // alpha the planned axis accelerations (rad/s^2), ma the measured currents (mA, magnitude).
  // Detail: the motor, the filtered residual and the threshold (V).
  Fault<T> update(const Vec3<T>& v, const Vec3<T>& axes, const Vec3<T>& alpha, const i16 (&ma)[3],
                  const CollisionParams<T>& p, T dt_s) {
    Fault<T> f = no_fault<T>();
    if (!(dt_s > 0)) return f;
    if (!have_) reset(axes);
    // The filter's gain and 1 / dt, kept for the last dt and filter (a fixed-rate loop
    // divides only when either changes).
    if (!(dt_s == dt_s_) || !(p.filter_s == filter_s_)) {
      dt_s_ = dt_s;
      filter_s_ = p.filter_s;
      k_ = dt_s / (p.filter_s + dt_s);
      inv_dt_ = static_cast<T>(1) / dt_s;
    }
    const T k = k_;
    for (usize i = 0; i < 3; ++i) {
      const T w = (axes[i] - a_[i]) * inv_dt_;
      T effort = v[i] - p.k_emf_v_s * w;
      if (p.use_current) {
        // The sense resistor gives the magnitude; the sign is that of V - K_e w (a motor
        // braking against its own back-EMF draws current the other way).
        const T amps = static_cast<T>(ma[i] < 0 ? -ma[i] : ma[i]) / static_cast<T>(1000);
        effort = (effort < 0 ? -amps : amps) * p.r_ohm;
      }
      const T predicted = p.k_emf_v_s * p.tau_s * alpha[i];
      r_[i] += k * ((effort - predicted) - r_[i]);
      if (!f.raised() && math::fabs(r_[i]) > p.threshold_v) {
        f = make_fault(Status::Collision, static_cast<i8>(i + 1), r_[i], p.threshold_v);
      }
    }
    a_ = axes;
    return f;
  }

  T residual_v(usize i) const { return r_[i]; }

 private:
  Vec3<T> a_{};
  T r_[3] = {0, 0, 0};
  bool have_ = false;
  T dt_s_ = 0;       // the time step k_ and inv_dt_ are for (s); 0 = none yet
  T filter_s_ = 0;   // the filter time constant k_ is for (s)
  T k_ = 0;          // dt / (filter + dt)
  T inv_dt_ = 0;     // 1 / dt (1/s)
};

}  // namespace controller
}  // namespace tendril
