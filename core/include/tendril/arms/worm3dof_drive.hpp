// The worm arm's drive train: joint angles <-> control angles <-> drive-axis angles <->
// encoder counts, and the speed and torque limits the motors and belts impose.
//
// Three motors, each a 280:1 worm gearmotor with a Hall encoder on the motor shaft, drive
// their axes through 24:40 timing belts (sections 2.5, 4.3, 7.6 of the paper):
//   axis 1 turns the base:              A1 = Phi1 = theta1
//   axis 2 turns the main upper link:   A2 = Phi2 = theta2 - 90 deg
//   axis 3 turns the secondary link:    A3 = Phi2 + Phi3 = theta2 + theta3
// so every drive angle is zero in the canonical posture (0, 90, -90) deg, where the encoders
// are reset. theta4 is passive.
#pragma once

#include "tendril/arms/worm3dof.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"

namespace tendril {
namespace worm3dof {

// Control angles Phi (eqs. 8-10): offsets of theta1..theta3 from the canonical posture.
template <typename T>
constexpr Vec3<T> control_angles(const Joints<T>& q) {
  return Vec3<T>{{q[0], q[1] - math::pi<T>() / 2, q[2] + math::pi<T>() / 2}};
}

// Joint angles from control angles, with the passive theta4.
template <typename T>
constexpr Joints<T> joints_from_control(const Model<T>& m, const Vec3<T>& phi) {
  return complete(m, phi[0], phi[1] + math::pi<T>() / 2, phi[2] - math::pi<T>() / 2);
}

// Drive-axis angles (rad at the joint pulley) from control angles: motor 3 follows Phi2+Phi3.
template <typename T>
constexpr Vec3<T> axis_from_control(const Vec3<T>& phi) {
  return Vec3<T>{{phi[0], phi[1], phi[1] + phi[2]}};
}

template <typename T>
constexpr Vec3<T> control_from_axis(const Vec3<T>& a) {
  return Vec3<T>{{a[0], a[1], a[2] - a[1]}};
}

// Which way joint `joint` (0..3, theta4 the passive one) turns when drive axis `axis` (0..2)
// turns forward, the others held: +1, -1 or 0 (theta2 = a1 + 90 deg, theta3 = a2 - a1 -
// 90 deg, theta4 = theta_end - a2).
constexpr i8 joint_sign_of_axis(usize joint, usize axis) {
  return joint == 0   ? (axis == 0 ? 1 : 0)
         : joint == 1 ? (axis == 1 ? 1 : 0)
         : joint == 2 ? (axis == 1 ? -1 : axis == 2 ? 1 : 0)
                      : (axis == 2 ? -1 : 0);
}

// Drive-axis rates from joint rates (rad/s): the same linear map as the angles.
template <typename T>
constexpr Vec3<T> axis_rates(const Joints<T>& qd) {
  return Vec3<T>{{qd[0], qd[1], qd[1] + qd[2]}};
}

// Gearmotor output turns per joint-axis turn (40/24 for the paper's belts).
template <typename T>
constexpr T belt_ratio(const Model<T>& m) {
  return m.drive.joint_pulley_teeth / m.drive.motor_pulley_teeth;
}

// Encoder counts per gearmotor output turn: 11 pulses x 280 = 3080 on one channel's rising
// edges, 12320 on every quadrature edge.
template <typename T>
constexpr T counts_per_gearmotor_rev(const Model<T>& m) {
  return m.drive.encoder_pulses_per_motor_rev * m.drive.worm_ratio *
         m.drive.encoder_edges_per_pulse;
}

// Encoder counts per joint-axis turn.
template <typename T>
constexpr T counts_per_axis_rev(const Model<T>& m) {
  return counts_per_gearmotor_rev(m) * belt_ratio(m);
}

// Drive-axis angle (rad) of an encoder count, zero at the calibration posture.
template <typename T>
constexpr T axis_angle_from_counts(const Model<T>& m, i32 counts) {
  return static_cast<T>(counts) * (static_cast<T>(2) * math::pi<T>() / counts_per_axis_rev(m));
}

// Encoder count (not rounded) of a drive-axis angle.
template <typename T>
constexpr T counts_from_axis_angle(const Model<T>& m, T axis_rad) {
  return axis_rad * (counts_per_axis_rev(m) / (static_cast<T>(2) * math::pi<T>()));
}

// Fastest a joint axis can turn: the unloaded gearmotor speed through the belt (eq. 1).
template <typename T>
constexpr T max_axis_speed_rad_s(const Model<T>& m) {
  return m.drive.gearmotor_no_load_speed_rad_s / belt_ratio(m);
}

// Largest continuous axis torque: the gearmotor's operating torque through the belt (eq. 2).
template <typename T>
constexpr T max_axis_torque_nm(const Model<T>& m) {
  return m.drive.gearmotor_rated_torque_nm * belt_ratio(m);
}

// Torques the three drive axes must supply to hold the joint torques tau (N m), by virtual
// work over the constrained motion (theta4 = theta_end - A3):
//   T1 = tau1,  T2 = tau2 - tau3,  T3 = tau3 - tau4.
template <typename T>
constexpr Vec3<T> axis_torques(const Vec4<T>& tau) {
  return Vec3<T>{{tau[0], tau[1] - tau[2], tau[2] - tau[3]}};
}

}  // namespace worm3dof
}  // namespace tendril
