// A byte stream straight into a VirtualArm, in the arm's simulated time
// (link/simulated_time_stream.hpp).
//
// `tendril` commands given no serial port talk to an in-process simulated arm through this
// stream with the same LineClient they use for a real board.
#pragma once

#include <string>

#include "tendril/link/simulated_time_stream.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::sim {

class InProcessStream : public link::SimulatedTimeStream<VirtualArm> {
 public:
  explicit InProcessStream(VirtualArm& arm, std::string name = "simulated worm3dof (in-process)")
      : SimulatedTimeStream(arm, std::move(name)) {}
};

}  // namespace tendril::sim
