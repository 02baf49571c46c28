// Parameters of the worm-drive 3-DOF arm: link lengths, joint ranges and the drive train.
//
// models/worm3dof.yaml is the single source of these numbers; the constants below mirror it in
// SI units for targets that cannot read a file (the Mega), and a test proves the two equal.
// Edit both together.
#pragma once

#include "tendril/math/vec.hpp"
#include "tendril/port/math.hpp"

namespace tendril {
namespace worm3dof {

template <typename T>
struct Range {
  T min;
  T max;
};

template <typename T>
struct DriveParams {
  T supply_v;                      // motor supply
  T max_current_a;                 // per motor, full load
  T gearmotor_no_load_speed_rad_s;  // unloaded speed at the worm gearbox's output shaft
  T gearmotor_rated_torque_nm;     // operating torque at the worm gearbox's output shaft
  T worm_ratio;                    // motor turns per gearbox output turn (not back-drivable)
  T motor_pulley_teeth;            // timing pulley on the gearbox output shaft
  T joint_pulley_teeth;            // timing pulley on the driven joint axis
  T encoder_pulses_per_motor_rev;  // Hall pulses per channel per turn of the motor shaft
  T encoder_edges_per_pulse;       // 1: one channel's rising edges; 4: every quadrature edge
};

// Motion limits the planners use. The paper gives only the motors' speed; accelerations and
// jerks are this project's conservative choices (docs/kinematics.md), to be tuned per arm.
template <typename T>
struct MotionParams {
  T axis_accel_rad_s2;   // largest drive-axis acceleration a planned motion may ask for
  T axis_jerk_rad_s3;    // largest drive-axis jerk
  T path_accel_m_s2;     // endpoint acceleration along Cartesian paths
  T path_jerk_m_s3;      // endpoint jerk along Cartesian paths
  T reduced_speed_m_s;   // endpoint speed limit in reduced-speed (collaborative) mode
};

template <typename T>
struct Model {
  T l1_m;  // base height: shoulder axis J2 above the base plane (DH d1)
  T l2_m;  // upper arm, J2 to J3 (DH a2)
  T l3_m;  // forearm, J3 to the wrist J4 (DH a3)
  T l4_m;  // end link, wrist to the endpoint (DH a4)
  T theta_end_rad;  // end link orientation theta2+theta3+theta4, held by the parallelogram
  Range<T> joint_rad[3];  // theta1..theta3; theta4's range follows from theta_end
  Vec<T, 3> canonical_rad;  // the calibration posture (encoders are reset there)
  DriveParams<T> drive;
  MotionParams<T> motion;
};

// The arm of the paper, as in models/worm3dof.yaml.
template <typename T>
constexpr Model<T> default_model() {
  return Model<T>{
      static_cast<T>(0.300),
      static_cast<T>(0.300),
      static_cast<T>(0.300),
      static_cast<T>(0.175),
      static_cast<T>(0),
      {{math::deg_to_rad<T>(-45), math::deg_to_rad<T>(45)},
       {math::deg_to_rad<T>(35), math::deg_to_rad<T>(145)},
       {math::deg_to_rad<T>(-145), math::deg_to_rad<T>(-35)}},
      {{static_cast<T>(0), math::deg_to_rad<T>(90), math::deg_to_rad<T>(-90)}},
      DriveParams<T>{
          static_cast<T>(24),
          static_cast<T>(1.0),
          static_cast<T>(28) * static_cast<T>(2) * math::pi<T>() / static_cast<T>(60),
          static_cast<T>(5),
          static_cast<T>(280),
          static_cast<T>(24),
          static_cast<T>(40),
          static_cast<T>(11),
          static_cast<T>(4),
      },
      MotionParams<T>{
          math::deg_to_rad<T>(600),
          math::deg_to_rad<T>(6000),
          static_cast<T>(2.0),
          static_cast<T>(20.0),
          static_cast<T>(0.250),
      },
  };
}

// Range of the passive end-link joint theta4 = theta_end - theta2 - theta3 (Table 1's derived
// row): the parallelogram sets it, no motor does.
template <typename T>
constexpr Range<T> theta4_range(const Model<T>& m) {
  return Range<T>{m.theta_end_rad - (m.joint_rad[1].max + m.joint_rad[2].max),
                  m.theta_end_rad - (m.joint_rad[1].min + m.joint_rad[2].min)};
}

// Range of joint i (0-based, 0..3) including the derived theta4.
template <typename T>
constexpr Range<T> joint_range(const Model<T>& m, usize i) {
  return i < 3 ? m.joint_rad[i] : theta4_range(m);
}

}  // namespace worm3dof
}  // namespace tendril
