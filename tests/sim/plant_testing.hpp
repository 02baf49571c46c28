// Helpers shared by the plant's tests.
#pragma once

#include <cmath>
#include <cstring>
#include <numbers>

#include "tendril/sim/plant.hpp"

namespace tendril::sim::test {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

// The paper's arm with the end stops off, so that axis 1 (which gravity does not load) can
// turn as far as a test needs.
inline PlantParams free_axis_params() {
  PlantParams p = paper_plant_params();
  p.stops.enabled = false;
  return p;
}

inline control::HBridgeCommand forward(u16 duty) { return control::HBridgeCommand{duty, true, false}; }
inline control::HBridgeCommand reverse(u16 duty) { return control::HBridgeCommand{duty, false, false}; }
inline control::HBridgeCommand brake() { return control::HBridgeCommand{799, false, true}; }
inline control::HBridgeCommand coast() { return control::HBridgeCommand{0, false, false}; }

// Whether two doubles have the same bits.
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace tendril::sim::test
