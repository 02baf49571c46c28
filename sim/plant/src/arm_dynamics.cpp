// Mass model of the worm arm and its Lagrangian dynamics in drive-axis coordinates
// (docs/simulation.md, "Link masses" and "Dynamics of the links").
#include "tendril/sim/arm_dynamics.hpp"

#include <cmath>
#include <numbers>

namespace tendril::sim {
namespace {

PointMass at(double a, double b, double r0 = 0, double z0 = 0) {
  return PointMass{"", 0.0, a, b, r0, z0};
}

void add_moments(MassMoments& s, double mass, double a, double b, double r0) {
  s.m_a += mass * a;
  s.m_b += mass * b;
  s.m_aa += mass * a * a;
  s.m_bb += mass * b * b;
  s.m_ab += mass * a * b;
  s.m_r0 += mass * r0;
  s.m_r0a += mass * r0 * a;
  s.m_r0b += mass * r0 * b;
  s.m_r0r0 += mass * r0 * r0;
}

}  // namespace

void add_rod(ArmMasses& arm, const std::string& name, double mass_kg, const PointMass& from,
             const PointMass& to) {
  const double k = std::sqrt(3.0) / 6.0;  // Gauss points at 1/2 -+ sqrt(3)/6
  for (double s : {0.5 - k, 0.5 + k}) {
    arm.points.push_back(PointMass{name, mass_kg / 2.0, from.a_m + s * (to.a_m - from.a_m),
                                   from.b_m + s * (to.b_m - from.b_m),
                                   from.r0_m + s * (to.r0_m - from.r0_m),
                                   from.z0_m + s * (to.z0_m - from.z0_m)});
  }
}

ArmMasses paper_arm_masses(const worm3dof::Model<double>& m) {
  const double l2 = m.l2_m, l3 = m.l3_m, l4 = m.l4_m;
  const double ce = std::cos(m.theta_end_rad), se = std::sin(m.theta_end_rad);
  const double crank = 0.05;  // drive crank of the forearm parallelogram (m), assumed
  ArmMasses arm{};
  arm.column_inertia_kgm2 = 5.0e-3;
  arm.pulley_inertia_kgm2[0] = 0.0;  // axis 1's pulley is part of the column
  arm.pulley_inertia_kgm2[1] = 5.0e-5;
  arm.pulley_inertia_kgm2[2] = 5.0e-5;
  add_rod(arm, "upper arm L2", 0.08, at(0, 0), at(l2, 0));
  arm.points.push_back(PointMass{"elbow joint", 0.04, l2, 0, 0, 0});
  add_rod(arm, "secondary drive link", 0.06, at(0, -crank), at(l2, -crank));
  add_rod(arm, "drive crank", 0.03, at(0, 0), at(0, -crank));
  add_rod(arm, "forearm L3", 0.08, at(l2, 0), at(l2, l3));
  add_rod(arm, "forearm extension", 0.02, at(l2, 0), at(l2, -crank));
  add_rod(arm, "orientation rod, upper", 0.02, at(0, 0), at(l2, 0));
  add_rod(arm, "orientation rod, lower", 0.02, at(l2, 0), at(l2, l3));
  arm.points.push_back(PointMass{"wrist and end link", 0.05, l2, l3, 0.5 * l4 * ce, 0.5 * l4 * se});
  return arm;
}

double moving_mass_kg(const ArmMasses& arm) {
  double s = 0;
  for (const PointMass& p : arm.points) s += p.mass_kg;
  return s;
}

MassMoments mass_moments(const worm3dof::Model<double>& m, const ArmMasses& arm,
                         double endpoint_kg) {
  MassMoments s{};
  for (const PointMass& p : arm.points) add_moments(s, p.mass_kg, p.a_m, p.b_m, p.r0_m);
  if (endpoint_kg > 0) {
    add_moments(s, endpoint_kg, m.l2_m, m.l3_m, m.l4_m * std::cos(m.theta_end_rad));
  }
  s.inertia[0] = arm.column_inertia_kgm2 + arm.pulley_inertia_kgm2[0];
  s.inertia[1] = arm.pulley_inertia_kgm2[1];
  s.inertia[2] = arm.pulley_inertia_kgm2[2];
  return s;
}

AxisDynamics axis_dynamics(const MassMoments& s, const Vec3d& axis_rad, const Vec3d& axis_rad_s,
                           double g_m_s2) {
  const double th2 = axis_rad[1] + std::numbers::pi / 2.0, a3 = axis_rad[2];
  const double c2 = std::cos(th2), s2 = std::sin(th2), c3 = std::cos(a3), s3 = std::sin(a3);
  const double w1 = axis_rad_s[0], w2 = axis_rad_s[1], w3 = axis_rad_s[2];
  // With r = r0 + a c2 + b c3 for every point:
  const double m_ra = s.m_r0a + s.m_aa * c2 + s.m_ab * c3;   // sum m r a
  const double m_rb = s.m_r0b + s.m_ab * c2 + s.m_bb * c3;   // sum m r b
  const double m_rr = s.m_r0r0 + s.m_aa * c2 * c2 + s.m_bb * c3 * c3 +
                      2.0 * (s.m_r0a * c2 + s.m_r0b * c3 + s.m_ab * c2 * c3);  // sum m r^2
  const double m_rrdot = -w2 * s2 * m_ra - w3 * s3 * m_rb;  // sum m r r'
  const double cos23 = c2 * c3 + s2 * s3;  // cos(theta2 - A3)
  const double sin23 = s2 * c3 - c2 * s3;  // sin(theta2 - A3)
  AxisDynamics d{};
  d.mass.m[0][0] = s.inertia[0] + m_rr;
  d.mass.m[1][1] = s.inertia[1] + s.m_aa;
  d.mass.m[2][2] = s.inertia[2] + s.m_bb;
  d.mass.m[1][2] = d.mass.m[2][1] = cos23 * s.m_ab;
  d.gravity_nm = Vec3d{{0.0, -g_m_s2 * c2 * s.m_a, -g_m_s2 * c3 * s.m_b}};
  d.bias_nm = Vec3d{{2.0 * w1 * m_rrdot, s.m_ab * sin23 * w3 * w3 + w1 * w1 * s2 * m_ra,
                     -s.m_ab * sin23 * w2 * w2 + w1 * w1 * s3 * m_rb}};
  return d;
}

AxisDynamics axis_dynamics(const worm3dof::Model<double>& m, const ArmMasses& arm,
                           const Vec3d& axis_rad, const Vec3d& axis_rad_s, double endpoint_kg,
                           double g_m_s2) {
  return axis_dynamics(mass_moments(m, arm, endpoint_kg), axis_rad, axis_rad_s, g_m_s2);
}

double gravity_energy_j(const worm3dof::Model<double>& m, const ArmMasses& arm,
                        const Vec3d& axis_rad, double endpoint_kg, double g_m_s2) {
  const double th2 = axis_rad[1] + std::numbers::pi / 2.0, a3 = axis_rad[2];
  const double s2 = std::sin(th2), s3 = std::sin(a3);
  double e = 0;
  for (const PointMass& p : arm.points) e += p.mass_kg * (m.l1_m + p.z0_m + p.a_m * s2 + p.b_m * s3);
  e += endpoint_kg * (m.l1_m + m.l4_m * std::sin(m.theta_end_rad) + m.l2_m * s2 + m.l3_m * s3);
  return g_m_s2 * e;
}

}  // namespace tendril::sim
