// Quadrature decoding of the three motor Hall encoders on the Mega's external interrupts.
//
// Each channel's pin interrupts on both edges (pins.hpp: encoder 1 on INT4/INT5, 2 on
// INT3/INT2, 3 on INT1/INT0). The interrupt reads both channels of its encoder and steps a
// 16-entry table indexed by the previous and the new (A, B) pair: +1 for a forward
// transition (A leads B: 10 -> 11 -> 01 -> 00 -> 10), -1 for a backward one, 0 for none or an
// illegal one (both pins changed between two interrupts). That is 4 counts per pulse, 44 per
// motor turn; at the motor's 7840 rpm an edge comes every 170 us, far slower than the
// interrupt. The counts are 32-bit and count from power-up, as the HAL wants them.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace encoders {

// Pull-ups on, both-edge interrupts enabled; counts start at zero.
void init();

// The three counts, read together with interrupts off.
void read(i32 (&counts)[3]);

// Illegal transitions seen since power-up (both channels changed between two interrupts).
u16 illegal_transitions();

}  // namespace encoders
}  // namespace firmware
}  // namespace tendril
