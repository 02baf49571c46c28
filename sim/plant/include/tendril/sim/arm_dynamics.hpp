// The moving masses of the worm arm and their rigid-body dynamics in drive-axis coordinates.
//
// The drive axes A = (A1, A2, A3) of worm3dof_drive.hpp are the base rotation, the upper
// arm's elevation theta2 = A2 + 90 deg and the forearm's elevation A3 = theta2 + theta3: the
// parallelogram drives the forearm by its absolute angle. Every point of the upper arm then
// lies, in the arm's vertical plane, at
//
//   r = r0 + a cos(theta2) + b cos(A3)           (horizontal, from the base axis)
//   z = l1 + z0 + a sin(theta2) + b sin(A3)      (height above the base plane)
//
// for constants (a, b, r0, z0): a along the upper arm, b along the forearm, (r0, z0) along the
// end link, which the second parallelogram keeps at theta_end. The mass model is a list of
// such points; a uniform rod is two points at the Gauss positions 1/2 -+ 1/(2 sqrt 3) of its
// length, which gives its kinetic and potential energy exactly. With this form the mass
// matrix, gravity and velocity terms of Lagrange's equations
//
//   M(A) A'' + h(A, A') = Q
//
// are short sums (docs/simulation.md writes them out). The masses are estimates from the
// paper's bill of materials (docs/simulation.md, "Link masses"); the paper weighs only the
// grippers.
#pragma once

#include <string>
#include <vector>

#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/math/vec.hpp"

namespace tendril::sim {

using Vec3d = Vec3<double>;
using Mat3d = Mat<double, 3, 3>;

struct PointMass {
  std::string name;
  double mass_kg;
  double a_m;   // along the upper arm
  double b_m;   // along the forearm
  double r0_m;  // constant horizontal offset (end link)
  double z0_m;  // constant vertical offset (end link)
};

struct ArmMasses {
  std::vector<PointMass> points;
  double column_inertia_kgm2;     // axis 1: rotating platform, pillars, motors 2 and 3
  double pulley_inertia_kgm2[3];  // each axis's own pulley and hub about its shaft
};

// A uniform rod between two points of the (a, b, r0, z0) form, as two point masses.
void add_rod(ArmMasses& arm, const std::string& name, double mass_kg, const PointMass& from,
             const PointMass& to);

// The arm of the paper up to the end link's dovetail. The gripper, the payload and a held
// object are point masses at the endpoint, passed to axis_dynamics() as `endpoint_kg`.
ArmMasses paper_arm_masses(const worm3dof::Model<double>& m);

// Total moving mass of the upper arm (kg), without what the endpoint carries.
double moving_mass_kg(const ArmMasses& arm);

// The moments of the point masses that the dynamics need (kg, kg m, kg m^2); constant, so
// computed once: r = r0 + a c2 + b c3 makes every pose-dependent sum a combination of them.
struct MassMoments {
  double m_a, m_b, m_aa, m_bb, m_ab;  // sum m a, m b, m a^2, m b^2, m a b
  double m_r0, m_r0a, m_r0b, m_r0r0;  // sum m r0, m r0 a, m r0 b, m r0^2
  double inertia[3];                  // column and pulleys: added to M's diagonal
};

// The moments of `arm`, plus `endpoint_kg` at the endpoint of model m.
MassMoments mass_moments(const worm3dof::Model<double>& m, const ArmMasses& arm,
                         double endpoint_kg);

struct AxisDynamics {
  Mat3d mass;        // M(A) (kg m^2)
  Vec3d gravity_nm;  // generalized force of gravity on each axis (N m, + along +A)
  Vec3d bias_nm;     // Coriolis and centrifugal terms h(A, A') (N m), on the left-hand side
};

// M, the gravity force and h at axis angles A (rad) and rates (rad/s), with `endpoint_kg`
// (gripper, payload and held object) at the endpoint and gravity g (m/s^2).
AxisDynamics axis_dynamics(const worm3dof::Model<double>& m, const ArmMasses& arm,
                           const Vec3d& axis_rad, const Vec3d& axis_rad_s, double endpoint_kg,
                           double g_m_s2);

// The same from precomputed moments (the simulation's inner loop).
AxisDynamics axis_dynamics(const MassMoments& mm, const Vec3d& axis_rad, const Vec3d& axis_rad_s,
                           double g_m_s2);

// Potential energy of gravity (J) at A, zero on the base plane: for checks of the dynamics.
double gravity_energy_j(const worm3dof::Model<double>& m, const ArmMasses& arm,
                        const Vec3d& axis_rad, double endpoint_kg, double g_m_s2);

}  // namespace tendril::sim
