// The worm-drive arm (`worm3dof`) behind the analysis interface of arm.hpp.
//
// Every answer comes from the portable core (arms/worm3dof*.hpp): forward kinematics, inverse
// kinematics, the Jacobian and its determinant, statics, the drive train and the trajectory
// check. The workspace samples (theta1, theta2, theta3) over their ranges; theta4 is set by the
// parallelogram. Its hot loop runs the core's float instantiation (the one the Mega runs) for
// speed: 1e-7 relative, far below any statistic it feeds, which are accumulated in double.
#pragma once

#include <memory>

#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/host/analysis/arm.hpp"

namespace tendril::host::analysis {

// The arm with this model (from models/worm3dof.yaml or a --model file).
std::unique_ptr<Arm> make_worm3dof_arm(const worm3dof::Model<double>& model);

}  // namespace tendril::host::analysis
