// The worm arm's side of the joint controllers: what each motor's PID compares, and where its
// output goes.
//
// Each of the three PIDs closes the loop on one drive axis (section 7.6): its setpoint is the
// axis angle the joint target needs, its measurement the axis angle the encoder counts give,
// both in rad at the joint pulley, zero in the calibration posture. Axes 1 and 2 follow the
// control angles Phi1 and Phi2; axis 3, the forearm's parallelogram drive, follows Phi2 + Phi3
// (worm3dof_drive.hpp holds that mapping; nothing here repeats it). Each PID's output is the
// motor voltage (V), turned into the PWM duty and direction of its L298N channel
// (hbridge.hpp). The joint-rate targets give the velocity feed-forward.
#pragma once

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/control/hbridge.hpp"
#include "tendril/control/pid.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace control {

// Axis setpoints (rad) for joint targets q (rad): A = axis_from_control(control_angles(q)).
template <typename T>
constexpr Vec3<T> worm_axis_targets(const worm3dof::Joints<T>& q) {
  return worm3dof::axis_from_control(worm3dof::control_angles(q));
}

// Axis setpoint velocities (rad/s) for joint rates qd (rad/s), for the feed-forward.
template <typename T>
constexpr Vec3<T> worm_axis_rate_targets(const worm3dof::Joints<T>& qd) {
  return worm3dof::axis_rates(qd);
}

// Axis measurements (rad) from the three encoders' counts.
template <typename T>
constexpr Vec3<T> worm_axis_measurements(const worm3dof::Model<T>& m, const i32 (&counts)[3]) {
  return Vec3<T>{{worm3dof::axis_angle_from_counts(m, counts[0]),
                  worm3dof::axis_angle_from_counts(m, counts[1]),
                  worm3dof::axis_angle_from_counts(m, counts[2])}};
}

// Velocity feed-forward gain (V s/rad) of an unloaded axis: the supply voltage over the axis
// speed it gives (eq. 1), i.e. the back-EMF constant seen at the joint pulley. Under load or
// with friction the motor needs more; the integral supplies the rest. A PD controller whose
// derivative acts on the measurement needs kd added to this for a zero ramp error, since its
// derivative term opposes every motion, wanted or not (docs/control.md).
template <typename T>
constexpr T worm_velocity_feedforward_v_s_per_rad(const worm3dof::Model<T>& m) {
  return m.drive.supply_v / worm3dof::max_axis_speed_rad_s(m);
}

// Sets the output limits of `g` to what the bridge can deliver, +-(supply - drop) (V).
template <typename T>
constexpr PidGains<T> with_bridge_limits(PidGains<T> g, const HBridgeParams<T>& p) {
  g.out_min = -max_motor_voltage(p);
  g.out_max = max_motor_voltage(p);
  return g;
}

// The three channels' commands for the three axis voltages (V). status is the first
// channel's failure, or Ok.
struct WormBridgeCommands {
  HBridgeResult channel[3];
  Status status;
};

template <typename T>
inline WormBridgeCommands worm_bridge_commands(const HBridgeParams<T> (&p)[3],
                                               const Vec3<T>& motor_v) {
  WormBridgeCommands out{};
  out.status = Status::Ok;
  for (usize i = 0; i < 3; ++i) {
    out.channel[i] = hbridge_command(p[i], motor_v[i]);
    if (out.status == Status::Ok) out.status = out.channel[i].status;
  }
  return out;
}

}  // namespace control
}  // namespace tendril
