// The control loop's time base: Timer5 ticks at the loop rate and keeps the microsecond clock.
//
// Timer5 counts at clock / 8 (0.5 us) in CTC mode with TOP = OCR5A = 2 period - 1: its
// compare interrupt is the control tick. The tick interrupt adds the period to the tick time
// (us since power-up, wrapping every 71.6 min as the controller expects), marks the tick
// pending for the main loop, starts the current-sense scan, and applies a new period (the
// counter has just restarted, so a shorter TOP cannot be missed). micros() adds the counter
// to the last tick's time.
//
// The deadman: the main loop takes the tick when it starts a cycle. When no cycle has started
// for k_deadman_us the loop has stopped cycling (hung, or busy with a long command): the
// interrupt turns every bridge off at once, so nothing stays driven without control. The next
// cycle, if there is one, writes the controller's outputs again. A cycle that merely runs
// late (longer than a period) does not trip it.
//
// The watchdog (watchdog.hpp) is fed here, by the tick, for as long as the main loop has
// started a cycle within k_stall_us: a loop stuck longer than the longest command resets the
// board, and so does anything that stops the tick itself (interrupts off, a hung interrupt
// routine), within the watchdog's timeout.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace clock {

// No cycle started for this long: the tick interrupt turns the outputs off (us). Twice the
// longest cycle measured on the simulated board (17.6 ms, a corner of `run square` at 100 Hz).
constexpr u32 k_deadman_us = 40000;
// No cycle started for this long: the tick stops feeding the watchdog (us). Longer than the
// longest command the loop may legitimately be busy with (docs/firmware.md).
constexpr u32 k_stall_us = 4000000;

// Starts Timer5 with the given period (us, 2 ... 32767).
void init(u32 period_us);

// The period from the next tick on (us).
void set_period_us(u32 period_us);
u32 period_us();

// True while a tick has come that the main loop has not taken.
bool tick_pending();

// Takes the pending ticks: returns the time of the latest (us); `missed` gets how many ticks
// came before it untaken (0 when the loop keeps up).
u32 take_tick(u8& missed);

// Microseconds since power-up (wraps), to 0.5 us.
u32 micros();

// Times the deadman turned the outputs off since power-up (once per stop of the loop).
u16 deadman_trips();

}  // namespace clock
}  // namespace firmware
}  // namespace tendril
