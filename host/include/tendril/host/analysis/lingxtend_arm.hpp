// The LingXtend hybrid arm (`lingxtend`) behind the analysis interface of arm.hpp: its
// workspace only.
//
// The workspace samples slider 1's position s1, the pivot span s2 - s1 and theta1..theta4
// uniformly over their ranges; a sample the mechanism's limits refuse (slider 2 past the rail's
// end for that span) is marked invalid. Every endpoint is the core's forward kinematics
// (arms/lingxtend.hpp). The position map is redundant (the sliders and the yaw joints both move
// the tip along the rail), so there is no change of variables: the volume and the area of the
// vertical section (the plane y = e4 through C's line) come from hit or miss, each point tested
// by the core's inverse kinematics (arms/lingxtend_ik.hpp), with the voxels and pixels of the
// samples as a check. The horizontal reach is measured from the rail's line (|y|). The circle
// and square studies are not supported: the tracking members of Arm refuse with
// std::invalid_argument.
#pragma once

#include <memory>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/host/analysis/arm.hpp"

namespace tendril::host::analysis {

// Pitches tried between the lowest and the highest that C's height range allows, both ends
// included, when deciding whether a point is reachable (docs/analysis.md).
inline constexpr int k_lingxtend_pitch_steps = 128;

// Whether some configuration within every limit puts the tool tip at p (m): the core's
// lingxtend::solve() at pitch_steps + 1 pitches spread evenly over the pitches C's height range
// allows (any roll). A point reachable only within a pitch interval narrower than the step is
// missed; docs/analysis.md measures how rare that is.
bool lingxtend_reachable(const lingxtend::Model<double>& model, const Point& p_m,
                         int pitch_steps = k_lingxtend_pitch_steps);

// The arm with this model (from models/lingxtend.yaml or a --model file).
std::unique_ptr<Arm> make_lingxtend_arm(const lingxtend::Model<double>& model);

// The model of an arm made by make_lingxtend_arm(), or null for any other arm.
const lingxtend::Model<double>* lingxtend_model_of(const Arm& arm);

}  // namespace tendril::host::analysis
