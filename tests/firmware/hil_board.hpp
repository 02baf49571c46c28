// The simulated Mega for the firmware tests: the build's tendril-mega.elf on simavr, wired to
// the simulated plant, with the host's LineClient on its serial port, all in simulated time.
#pragma once

#include <chrono>
#include <string>

#include "tendril/hil/cycle_budget.hpp"
#include "tendril/hil/mega_arm.hpp"
#include "tendril/hil/mega_arm_stream.hpp"
#include "tendril/link/line_client.hpp"

namespace tendril::test {

using std::chrono::milliseconds;
using std::chrono::seconds;

struct HilBoard {
  explicit HilBoard(hil::MegaArmOptions options = {})
      : arm(std::move(options)), stream(arm), client(stream) {}

  // Waits for the power-up event and returns it.
  std::string boot() { return client.wait_event("boot", seconds(2)); }

  // What the motion tests use on the Mega as built today (docs/firmware.md): the loop at the
  // 100 Hz its cycle time allows, with the gains for it (hil::mega_gain_settings), and no link
  // timeout (the tests wait without talking). Then the arm is calibrated, and the settings
  // are in the EEPROM.
  void calibrate_for_motion() {
    client.request_ok("set loop_hz 100", seconds(2));
    for (const std::string& s : hil::mega_gain_settings())
      client.request_ok("set " + s, seconds(2));
    client.request_ok("set link_timeout_ms 0", seconds(2));
    arm.run_for(0.15);  // the encoders must have been still for 100 ms
    client.request_ok("calibrate", seconds(2));
    arm.wait_eeprom(2.0);
  }

  // Runs in steps of `step_s` until `done()` or `limit_s` of simulated time; the time it took,
  // or a negative number if it never happened.
  template <typename F>
  double time_until(F done, double limit_s, double step_s = 25e-6) {
    const double t0 = arm.now_s();
    while (arm.now_s() - t0 < limit_s) {
      if (done()) return arm.now_s() - t0;
      arm.run_for(step_s);
    }
    return done() ? arm.now_s() - t0 : -1;
  }

  hil::MegaArm arm;
  hil::MegaArmStream stream;
  link::LineClient client;
};

}  // namespace tendril::test
