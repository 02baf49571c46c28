// A byte stream straight into the simulated Mega's USB serial port, in simulated time
// (link/simulated_time_stream.hpp).
//
// The host's LineClient talks through it to the firmware running on the simulated ATmega2560
// exactly as through /dev/ttyACM0 to the board: writes go to UART0 at the arm's current time
// (the UART takes them at 115 200 baud). Tests and benchmarks use it; tendril-hil puts the arm
// on a pty instead.
#pragma once

#include <string>

#include "tendril/hil/mega_arm.hpp"
#include "tendril/link/simulated_time_stream.hpp"

namespace tendril::hil {

class MegaArmStream : public link::SimulatedTimeStream<MegaArm> {
 public:
  explicit MegaArmStream(MegaArm& arm, std::string name = "simulated Arduino Mega (simavr)")
      : SimulatedTimeStream(arm, std::move(name)) {}
};

}  // namespace tendril::hil
