// Every parameter of the simulated worm arm's drive train, in one struct.
//
// paper_plant_params() fills it from the paper's figures and the assumptions derived in
// docs/simulation.md; each field says its unit. Tests and experiments copy it and change what
// they study (a back-drivable worm, an ideal bridge, no end stops, ...).
#pragma once

#include <array>

#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/sim/arm_dynamics.hpp"
#include "tendril/sim/gearmotor.hpp"
#include "tendril/sim/gripper.hpp"
#include "tendril/sim/l298n.hpp"

namespace tendril::sim {

// The 24:40 HTD 5M timing belt between the gearbox's shaft and the joint pulley, seen at the
// joint: a stiff spring-damper with an optional dead band (backlash).
struct BeltParams {
  double stiffness_nm_rad;  // torsional stiffness at the joint pulley (N m/rad)
  double damping_nm_s_rad;  // (N m s/rad)
  double backlash_deg;      // total dead band at the joint (deg), 0 = none
  double slip_torque_nm;    // belt torque above which it jumps a tooth (N m); infinity = never
  double joint_teeth;       // teeth on the joint pulley: one tooth jump turns it 360/teeth deg
};

// The joint's own bearings, at the drive axis.
struct BearingParams {
  double viscous_nm_s_rad;
  double coulomb_nm;
};

// Hard stops a little beyond each joint's range (Table 1): stiff spring-dampers on theta1,
// theta2 and theta3.
struct EndStopParams {
  bool enabled;
  double margin_deg;        // beyond the joint range
  double stiffness_nm_rad;
  double damping_nm_s_rad;
};

struct PlantParams {
  worm3dof::Model<double> model;     // geometry, ranges, ratios, encoder resolution
  std::array<Gearmotor, 3> motors;   // per drive axis
  L298nParams bridge;                // both L298N boards, all three channels
  std::array<BeltParams, 3> belts;
  std::array<BearingParams, 3> bearings;
  EndStopParams stops;
  ArmMasses masses;                  // the upper arm up to the end link
  GripperParams gripper;             // its mass rides at the endpoint
  double encoder_phase_cycles;       // Hall sensor phase at angle 0 (cycles, 0..1)
  std::array<bool, 3> motor_reversed;  // motor leads swapped on the bridge
  double substep_s;                  // longest internal step (s)
  double gravity_m_s2;
};

// The arm of the paper: fit_gearmotor(paper_gearmotor_spec()) on every axis, the L298N at
// 20 kHz, belts without backlash, end stops 5 deg beyond the ranges, 25 us sub-steps.
PlantParams paper_plant_params();

}  // namespace tendril::sim
