// A hung main loop ends with the bridges off and the board reset, within stated bounds.
//
// The hang is injected into the exact image: the first instruction of the main loop's control
// cycle becomes a jump to itself (optionally preceded by `cli`), patched into the simulated
// flash while the arm jogs with a motor driven. The bounds (clock.hpp, watchdog.hpp):
//   interrupts on:  the tick's deadman turns the bridges off when no cycle has started for
//                   40 ms; the watchdog resets the board once the loop has been stuck 4 s;
//   interrupts off: nothing runs; the watchdog resets the board after its 120 ms timeout, and
//                   the reset leaves every pin an input (the ENABLE pull-downs stop the motor).
// After the reset the firmware starts again from power-up (the hang is removed at the reset).
#include <gtest/gtest.h>

#include "hil_board.hpp"

namespace tendril {
namespace {

using test::HilBoard;
using test::seconds;

void start_jog(HilBoard& b) {
  b.boot();
  b.client.request_ok("jog 1 + 40", seconds(1));
  ASSERT_GE(b.time_until([&] { return !b.arm.outputs_off(); }, 0.1), 0) << "the jog never drove";
  b.arm.run_for(0.05);
}

TEST(FirmwareWatchdog, HangWithInterruptsOnStopsTheMotorsThenResets) {
  HilBoard b;
  start_jog(b);
  b.arm.inject_hang(hil::Hang::InterruptsOn);
  const double off = b.time_until([&] { return b.arm.outputs_off(); }, 0.1, 100e-6);
  ASSERT_GE(off, 0) << "the bridges were still driven 100 ms into the hang";
  EXPECT_LE(off, 0.042) << "deadman: 40 ms without a cycle start, plus a tick";
  EXPECT_EQ(b.arm.board().resets(), 0u) << "the deadman acts first; the watchdog waits";
  // Still hung: the outputs stay off, and the watchdog resets the board after 4 s.
  b.arm.run_for(3.5);
  EXPECT_TRUE(b.arm.outputs_off());
  EXPECT_EQ(b.arm.board().resets(), 0u);
  const double reset = b.time_until([&] { return b.arm.board().resets() > 0; }, 1.0, 1e-3);
  ASSERT_GE(reset, 0) << "no watchdog reset 4.5 s into the hang";
  b.arm.clear_hang();
  EXPECT_EQ(b.boot(), "event boot worm3dof 0.1.0");
  EXPECT_TRUE(b.arm.outputs_off());
  EXPECT_EQ(b.client.query_status(seconds(1)).text("state"), "uncalibrated");
}

TEST(FirmwareWatchdog, HangWithInterruptsOffIsResetWithinTheTimeout) {
  HilBoard b;
  start_jog(b);
  const double t0 = b.arm.now_s();
  b.arm.inject_hang(hil::Hang::InterruptsOff);
  // The timers keep the PWM going with nothing to stop them but the watchdog.
  b.arm.run_for(0.1);
  EXPECT_FALSE(b.arm.outputs_off()) << "no deadman runs with interrupts off";
  const double reset = b.time_until([&] { return b.arm.board().resets() > 0; }, 0.1, 100e-6);
  ASSERT_GE(reset, 0) << "no watchdog reset 200 ms into the hang";
  b.arm.clear_hang();
  const double off_at = b.arm.now_s() - t0;
  EXPECT_LE(off_at, 0.14) << "watchdog timeout 120 ms (128 ms nominal)";
  b.arm.run_for(100e-6);
  EXPECT_TRUE(b.arm.outputs_off()) << "every pin is an input after the reset";
  EXPECT_EQ(b.boot(), "event boot worm3dof 0.1.0");
  EXPECT_TRUE(b.arm.outputs_off());
}

}  // namespace
}  // namespace tendril
