// The first instructions after any reset: every output off before anything else runs.
//
// At reset every pin is an input, and the wiring's pull-downs hold the L298N ENABLE inputs
// low. This code, in the .init3 section, runs about a microsecond after the reset vector —
// after the stack pointer and the zero register are set up (.init2) and before the RAM is
// initialised and any constructor runs — and makes the ENABLE, direction and servo pins
// outputs driven low, so that nothing the C++ start-up does can leave a motor driven. It also
// keeps the reset cause and switches off the watchdog, which stays armed with its shortest
// timeout after a watchdog reset and would otherwise reset the board again during start-up.
#include <avr/io.h>
#include <avr/wdt.h>

#include "pins.hpp"
#include "watchdog.hpp"

namespace {

using namespace tendril::firmware::pins;

static_assert(enable(0).port == 'H' && enable(1).port == 'H' && enable(2).port == 'H',
              "the ENABLE pins are switched off as one PORTH write");
static_assert(servo().port == 'B' && loop_busy().port == 'B', "servo and marker on PORTB");

constexpr tendril::u8 k_enable_mask =
    static_cast<tendril::u8>(mask(enable(0)) | mask(enable(1)) | mask(enable(2)));
constexpr tendril::u8 k_portb_mask = static_cast<tendril::u8>(mask(servo()) | mask(loop_busy()));

}  // namespace

// Not cleared by the C start-up: it survives until main() reads it.
tendril::u8 g_reset_flags __attribute__((section(".noinit")));

extern "C" void tendril_outputs_off_at_reset() __attribute__((naked, used, section(".init3")));

void tendril_outputs_off_at_reset() {
  PORTH &= static_cast<tendril::u8>(~k_enable_mask);
  DDRH |= k_enable_mask;
  PORTA &= static_cast<tendril::u8>(~k_direction_mask);
  DDRA |= k_direction_mask;
  PORTB &= static_cast<tendril::u8>(~k_portb_mask);
  DDRB |= k_portb_mask;
  g_reset_flags = MCUSR;
  MCUSR = 0;
  wdt_disable();
}

tendril::u8 tendril::firmware::watchdog::reset_flags() {
  return g_reset_flags;
}
