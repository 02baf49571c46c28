// Loads on the axes: gravity of the links and payload against a hand calculation, endpoint
// forces through J^T, the links' dynamics (energy is conserved), obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant_testing.hpp"
#include "tendril/arms/worm3dof_drive.hpp"
#include "tendril/sim/arm_dynamics.hpp"
#include "tendril/sim/obstacle.hpp"

namespace tendril::sim {
namespace {

using test::deg;
constexpr double g = 9.81;

// theta = (20, 60, -100) deg: theta2 = 60 deg, forearm at A3 = -40 deg; gripper 0.16 kg and
// 1 kg payload at the endpoint. Moments of the masses of docs/simulation.md's table about the
// shoulder, written out by hand:
//   sum m a = 0.08 x 0.15 + 0.04 x 0.3 + 0.06 x 0.15 + 0.08 x 0.3 + 0.02 x 0.3 + 0.02 x 0.15
//           + 0.02 x 0.3 + 0.05 x 0.3 + 1.16 x 0.3                                = 0.435 kg m
//   sum m b = 0.06 x (-0.05) + 0.03 x (-0.025) + 0.08 x 0.15 + 0.02 x (-0.025) + 0.02 x 0.15
//           + 0.05 x 0.3 + 1.16 x 0.3                                             = 0.37375 kg m
//   Q2 = -g cos(60 deg) sum m a = -2.1337 N m,  Q3 = -g cos(-40 deg) sum m b = -2.8087 N m.
TEST(Loads, GravityAtAKnownPose) {
  Plant plant;
  plant.set_payload_kg(1.0);
  plant.power_up(Vec3<double>{{deg(20), deg(60), deg(-100)}});
  const PlantState& s = plant.state();
  EXPECT_NEAR(s.endpoint_mass_kg, 1.16, 1e-12);
  EXPECT_NEAR(s.axis[0].load_torque_nm, 0.0, 1e-12);
  EXPECT_NEAR(s.axis[1].load_torque_nm, -g * std::cos(deg(60)) * 0.435, 1e-9);
  EXPECT_NEAR(s.axis[2].load_torque_nm, -g * std::cos(deg(-40)) * 0.37375, 1e-9);
  EXPECT_NEAR(s.axis[1].load_torque_nm, -2.1337, 1e-4);
  EXPECT_NEAR(s.axis[2].load_torque_nm, -2.8087, 1e-4);
  // At rest the belts hold exactly that.
  for (usize i = 0; i < 3; ++i) EXPECT_NEAR(s.axis[i].belt_torque_nm, -s.axis[i].load_torque_nm, 1e-9);
}

// The endpoint masses' share equals the core's statics: axis_torques(J^T f) with f their weight.
TEST(Loads, EndpointMassMatchesTheCoreStatics) {
  const worm3dof::Model<double> m = worm3dof::default_model<double>();
  const ArmMasses bare{{}, 0.0, {0, 0, 0}};
  for (const Vec3<double>& th : {Vec3<double>{{0, deg(90), deg(-90)}}, Vec3<double>{{deg(-30), deg(120), deg(-50)}},
                                 Vec3<double>{{deg(10), deg(40), deg(-140)}}}) {
    const worm3dof::Joints<double> q = worm3dof::complete(m, th[0], th[1], th[2]);
    const Vec3<double> a = worm3dof::axis_from_control(worm3dof::control_angles(q));
    const AxisDynamics d = axis_dynamics(m, bare, a, Vec3<double>{}, 2.0, g);
    const Vec3<double> core = worm3dof::axis_torques(worm3dof::joint_torques(m, q, Vec3<double>{{0, 0, -2.0 * g}}));
    for (usize i = 0; i < 3; ++i) EXPECT_NEAR(d.gravity_nm[i], core[i], 1e-12) << i;
  }
}

// The paper's section 8.1 load (1 kg and 1 kgf in -x) in the calibration posture, through the
// plant: the same numbers as the core's J^T, plus the links' own weight.
TEST(Loads, ExternalForceThroughJacobianTranspose) {
  Plant plant;
  const Vec3<double> f{{-9.81, 0.0, 0.0}};
  const PlantState before = plant.state();
  plant.set_external_force_n(f);
  plant.power_up();
  const PlantState& s = plant.state();
  const worm3dof::Model<double>& m = plant.params().model;
  const Vec3<double> core = worm3dof::axis_torques(worm3dof::joint_torques(m, s.joints_rad, f));
  for (usize i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.axis[i].load_torque_nm - before.axis[i].load_torque_nm, core[i], 1e-9) << i;
  }
  // Pushing in -x on an arm whose endpoint is 0.3 m above the shoulder: axis 2 gets +2.94 N m.
  EXPECT_NEAR(core[1], 9.81 * 0.3, 1e-9);
}

// Free links without friction or belts: kinetic plus potential energy stays constant, which
// checks the mass matrix, the velocity terms and gravity together.
TEST(Loads, LinkDynamicsConserveEnergy) {
  const worm3dof::Model<double> m = worm3dof::default_model<double>();
  const ArmMasses arm = paper_arm_masses(m);
  auto accel = [&](const Vec3<double>& a, const Vec3<double>& w) {
    const AxisDynamics d = axis_dynamics(m, arm, a, w, 0.5, g);
    Vec3<double> rhs{};
    for (usize i = 0; i < 3; ++i) rhs[i] = d.gravity_nm[i] - d.bias_nm[i];
    Vec3<double> out{};
    EXPECT_TRUE(solve(d.mass, rhs, out, 1e-12));
    return out;
  };
  auto energy = [&](const Vec3<double>& a, const Vec3<double>& w) {
    const AxisDynamics d = axis_dynamics(m, arm, a, w, 0.5, g);
    double k = 0;
    for (usize r = 0; r < 3; ++r)
      for (usize c = 0; c < 3; ++c) k += 0.5 * w[r] * d.mass.m[r][c] * w[c];
    return k + gravity_energy_j(m, arm, a, 0.5, g);
  };
  Vec3<double> a{{0.2, 0.3, -0.4}}, w{{2.0, -1.5, 3.0}};
  const double e0 = energy(a, w);
  const double h = 1e-4;
  for (int k = 0; k < 5000; ++k) {  // RK4, 0.5 s of swinging
    const Vec3<double> k1a = w, k1w = accel(a, w);
    const Vec3<double> k2a = w + 0.5 * h * k1w, k2w = accel(a + 0.5 * h * k1a, k2a);
    const Vec3<double> k3a = w + 0.5 * h * k2w, k3w = accel(a + 0.5 * h * k2a, k3a);
    const Vec3<double> k4a = w + h * k3w, k4w = accel(a + h * k3a, k4a);
    a = a + (h / 6) * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
    w = w + (h / 6) * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
  }
  EXPECT_GT(std::fabs(a[1] - 0.3), 0.1);  // it did move
  EXPECT_NEAR(energy(a, w), e0, 1e-9 * std::fabs(e0) + 1e-9);
}

// The links' inertia as each motor feels it: M_ii over the square of 280 x 40/24.
TEST(Loads, ReflectedInertia) {
  Plant plant;
  plant.set_payload_kg(1.0);
  plant.power_up();
  const double n = 280.0 * 40.0 / 24.0;
  const worm3dof::Model<double>& m = plant.params().model;
  const AxisDynamics d = axis_dynamics(m, plant.params().masses, Vec3<double>{}, Vec3<double>{}, 1.16, g);
  for (usize i = 0; i < 3; ++i) {
    EXPECT_NEAR(plant.state().axis[i].reflected_inertia_kgm2, d.mass.m[i][i] / (n * n), 1e-18);
  }
  // Axis 3 carries the forearm, wrist and endpoint masses about the elbow: hand sum of m b^2.
  const double k = std::sqrt(3.0) / 6.0, l = 0.3, e = 0.05;
  auto rod_bb = [&](double mass, double b0, double b1) {
    const double p = b0 + (0.5 - k) * (b1 - b0), q = b0 + (0.5 + k) * (b1 - b0);
    return 0.5 * mass * (p * p + q * q);
  };
  const double m33 = 5e-5 + rod_bb(0.06, -e, -e) + rod_bb(0.03, 0, -e) + rod_bb(0.08, 0, l) +
                     rod_bb(0.02, 0, -e) + rod_bb(0.02, 0, l) + 0.05 * l * l + 1.16 * l * l;
  EXPECT_NEAR(d.mass.m[2][2], m33, 1e-12);
  EXPECT_NEAR(d.mass.m[2][2], 0.1121, 1e-4);
}

// A wall 25 mm ahead of the endpoint: axis 2 driven into it stalls, the current rises to the
// stall current and the wall pushes back with k x depth, which the belt balances.
TEST(Loads, ObstacleStallsTheArm) {
  Plant plant;
  const double wall_x = plant.state().endpoint_m[0] + 0.025;
  const double k = 2.0e4;
  plant.add_obstacle(half_space(Vec3<double>{{wall_x, 0, 0}}, Vec3<double>{{-1, 0, 0}}, k, 50.0));
  plant.set_bridge(1, test::reverse(799));  // theta2 decreasing: the arm leans forward
  plant.step(0.05);
  EXPECT_EQ(plant.state().contact_force_n[0], 0.0);
  EXPECT_LT(plant.state().axis[1].axis_rad_s, -1.0);
  plant.step(0.5);
  const PlantState& s = plant.state();
  const double depth = s.endpoint_m[0] - wall_x;
  EXPECT_GT(depth, 0.0);
  EXPECT_LT(depth, 0.01);
  EXPECT_NEAR(-s.contact_force_n[0], k * depth, 0.5);  // settled: the damping force is gone
  EXPECT_GT(-s.contact_force_n[0], 50.0);
  EXPECT_EQ(s.axis[1].motor_rad_s, 0.0);
  EXPECT_NEAR(s.axis[1].axis_rad_s, 0.0, 1e-6);
  EXPECT_GT(s.axis[1].mean_current_a, -3.8);
  EXPECT_LT(s.axis[1].mean_current_a, -3.5);  // stalled: (24 - 1.4) V over 6.07 ohm
  EXPECT_GT(s.axis[1].sense_ma, 3400);
  EXPECT_NEAR(s.axis[1].belt_torque_nm + s.axis[1].load_torque_nm, 0.0, 0.05);
}

TEST(Loads, SphereContactPushesRadially) {
  const Obstacle o = sphere(Vec3<double>{{0.5, 0, 0.6}}, 0.05, 1e4, 0.0);
  const Contact in = contact(o, Vec3<double>{{0.5, 0.024, 0.632}}, Vec3<double>{});  // 4 cm out
  ASSERT_TRUE(in.touching);
  EXPECT_NEAR(in.penetration_m, 0.01, 1e-12);
  EXPECT_NEAR(in.force_n[1], 100.0 * 0.6, 1e-9);
  EXPECT_NEAR(in.force_n[2], 100.0 * 0.8, 1e-9);
  // Damping never pulls the endpoint back in.
  const Obstacle damped = sphere(Vec3<double>{{0.5, 0, 0.6}}, 0.05, 1e4, 1e4);
  EXPECT_EQ(norm(contact(damped, Vec3<double>{{0.5, 0.024, 0.632}}, Vec3<double>{{0, 0.6, 0.8}}).force_n), 0.0);
  EXPECT_FALSE(contact(o, Vec3<double>{{0.5, 0.1, 0.6}}, Vec3<double>{}).touching);
  EXPECT_THROW((void)sphere(Vec3<double>{}, -1.0), std::invalid_argument);
  EXPECT_THROW((void)half_space(Vec3<double>{}, Vec3<double>{}), std::invalid_argument);
}

}  // namespace
}  // namespace tendril::sim
