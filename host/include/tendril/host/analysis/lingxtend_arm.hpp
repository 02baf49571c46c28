// The LingXtend hybrid arm (`lingxtend`) behind the analysis interface of arm.hpp: its
// workspace only.
//
// The workspace samples slider 1's position s1, the pivot span s2 - s1 and theta1..theta4
// uniformly over their ranges; a sample the mechanism's limits refuse (slider 2 past the rail's
// end for that span) is marked invalid. Every endpoint is the core's forward kinematics
// (arms/lingxtend.hpp). The position map is redundant (the sliders and the yaw joints both move
// the tip along the rail), so the volume is the voxel estimate alone. The circle and square
// studies are not supported: the tracking members of Arm refuse with std::invalid_argument.
#pragma once

#include <memory>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/host/analysis/arm.hpp"

namespace tendril::host::analysis {

// The arm with this model (from models/lingxtend.yaml or a --model file).
std::unique_ptr<Arm> make_lingxtend_arm(const lingxtend::Model<double>& model);

// The model of an arm made by make_lingxtend_arm(), or null for any other arm.
const lingxtend::Model<double>* lingxtend_model_of(const Arm& arm);

}  // namespace tendril::host::analysis
