// The simulated arm's parameters: the paper's figures and docs/simulation.md's assumptions.
#include "tendril/sim/plant_params.hpp"

#include <limits>

namespace tendril::sim {

PlantParams paper_plant_params() {
  PlantParams p{};
  p.model = worm3dof::default_model<double>();
  const Gearmotor g = fit_gearmotor(paper_gearmotor_spec());
  p.motors = {g, g, g};
  p.bridge = l298n_params();
  // HTD 5M x 15 mm, 345 mm long: about 3000 N m/rad at the 40-tooth pulley (docs/simulation.md).
  const BeltParams belt{3000.0, 4.0, 0.0, std::numeric_limits<double>::infinity(),
                        p.model.drive.joint_pulley_teeth};
  p.belts = {belt, belt, belt};
  // Axis 1 turns in the 50 mm deep-groove bearing; axes 2 and 3 on 8 mm ball races.
  p.bearings = {BearingParams{0.01, 0.05}, BearingParams{0.01, 0.02}, BearingParams{0.01, 0.02}};
  p.stops = EndStopParams{true, 5.0, 2000.0, 10.0};
  p.masses = paper_arm_masses(p.model);
  p.gripper = paper_gripper_params();
  p.encoder_phase_cycles = 0.125;
  p.motor_reversed = {false, false, false};
  p.substep_s = 25.0e-6;
  p.gravity_m_s2 = 9.81;
  return p;
}

}  // namespace tendril::sim
