// Timer5: the control tick, the microsecond clock and the deadman (clock.hpp).
#include "clock.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "bridges.hpp"
#include "current_sense.hpp"
#include "io.hpp"
#include "watchdog.hpp"

namespace tendril {
namespace firmware {
namespace clock {

namespace {

volatile u32 g_tick_us = 0;    // time of the last tick
volatile u32 g_period = 1000;  // us
volatile u32 g_next_period = 1000;
volatile u8 g_pending = 0;
volatile u32 g_since_cycle_us = 0;  // since the main loop last took a tick
volatile u16 g_trips = 0;

inline u16 top_for(u32 period_us) {
  return static_cast<u16>(2 * period_us - 1);
}

}  // namespace

void init(u32 period_us) {
  g_period = period_us;
  g_next_period = period_us;
  TCCR5A = 0;
  TCCR5B = _BV(WGM52);  // CTC, TOP = OCR5A, stopped
  TCNT5 = 0;
  OCR5A = top_for(period_us);
  TIFR5 = _BV(OCF5A);
  TIMSK5 = _BV(OCIE5A);
  TCCR5B = _BV(WGM52) | _BV(CS51);  // clock / 8
}

void set_period_us(u32 period_us) {
  Atomic atomic;
  g_next_period = period_us;
}

u32 period_us() {
  Atomic atomic;
  return g_period;
}

bool tick_pending() {
  return g_pending != 0;
}

u32 take_tick(u8& missed) {
  Atomic atomic;
  const u8 n = g_pending;
  missed = n > 1 ? static_cast<u8>(n - 1) : 0;
  g_pending = 0;
  g_since_cycle_us = 0;
  return g_tick_us;
}

u32 micros() {
  Atomic atomic;
  u32 t = g_tick_us;
  const u16 c = TCNT5;
  // A compare match the interrupt has not served yet, and the counter has restarted since (a
  // count still near TOP was read before the match).
  if ((TIFR5 & _BV(OCF5A)) != 0 && c < (OCR5A >> 1)) t += g_period;
  return t + (c >> 1);
}

u16 deadman_trips() {
  Atomic atomic;
  return g_trips;
}

void on_tick() {
  g_tick_us = g_tick_us + g_period;
  const u32 next = g_next_period;
  if (next != g_period) {
    g_period = next;
    OCR5A = top_for(next);
  }
  const u32 since = g_since_cycle_us + g_period;
  if (since >= k_deadman_us) {
    if (g_since_cycle_us < k_deadman_us) g_trips = static_cast<u16>(g_trips + 1);
    bridges::off();
  }
  if (since < k_stall_us) {
    g_since_cycle_us = since;
    watchdog::feed();
  }
  if (g_pending < 255) g_pending = static_cast<u8>(g_pending + 1);
  current_sense::start_scan();
}

}  // namespace clock
}  // namespace firmware
}  // namespace tendril

ISR(TIMER5_COMPA_vect) {
  tendril::firmware::clock::on_tick();
}
