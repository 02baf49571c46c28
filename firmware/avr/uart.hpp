// The host link: USART0 at 115200 baud 8N1 with interrupt-driven receive and transmit rings.
//
// The receive interrupt takes the protocol's real-time bytes ('?', '!', '~', 0x18) out of
// the stream into a queue of their own, so that a line being typed, a full line buffer or a
// busy main loop can never delay them; an emergency stop (0x18) also turns the bridges off
// in the interrupt itself, before the controller has even seen it. Every other byte goes to
// the receive ring; a byte that finds the ring full is dropped and counted (the host's
// send-and-wait flow control keeps the ring far from full: one line is at most 96 characters).
//
// 115200 baud from 16 MHz is UBRR = 16 with double speed: 117 647 baud, 2.1 % fast, as every
// Arduino sketch at 115200 (the Mega's USB bridge uses the same setting).
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace uart {

constexpr usize k_rx_capacity = 128;  // bytes; powers of two
constexpr usize k_tx_capacity = 128;  // a reply waits for room (running the cycles)
constexpr usize k_rt_capacity = 8;

void init();

// The next received line byte; false when none is waiting.
bool read(u8& b);
// The next real-time byte, in arrival order; false when none is waiting.
bool read_realtime(u8& b);
bool has_input();

// Queues one byte for sending; false when the transmit ring is full (nothing queued).
bool write(u8 b);
// Free room in the transmit ring (bytes).
usize tx_space();

// Received bytes dropped because the receive ring was full, since power-up.
u16 rx_overruns();

}  // namespace uart
}  // namespace firmware
}  // namespace tendril
