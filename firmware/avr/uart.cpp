// USART0 rings and the real-time byte queue (uart.hpp).
#include "uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "bridges.hpp"
#include "io.hpp"
#include "pins.hpp"
#include "tendril/protocol/line_reader.hpp"

namespace tendril {
namespace firmware {
namespace uart {

namespace {

static_assert((k_rx_capacity & (k_rx_capacity - 1)) == 0, "power of two");
static_assert((k_tx_capacity & (k_tx_capacity - 1)) == 0, "power of two");
static_assert((k_rt_capacity & (k_rt_capacity - 1)) == 0, "power of two");
static_assert(k_tx_capacity <= 256 && k_rx_capacity <= 256, "u8 indices");
static_assert(pins::k_baud == 115200, "UBRR below is for 115200 baud");

constexpr u16 k_ubrr = 16;  // 16 MHz / (8 * (16 + 1)) = 117 647 baud with U2X0

// A single-producer, single-consumer ring; head is written by the producer only, tail by the
// consumer only, so neither needs the other's lock for a byte.
template <usize N>
struct Ring {
  u8 data[N];
  volatile u8 head;  // next write
  volatile u8 tail;  // next read
  bool empty() const { return head == tail; }
  usize count() const { return static_cast<u8>(head - tail) & (N - 1); }
  bool push(u8 b) {
    const u8 h = head;
    const u8 next = static_cast<u8>((h + 1) & (N - 1));
    if (next == tail) return false;
    data[h] = b;
    __asm__ __volatile__("" ::: "memory");  // the byte is stored before the index says so
    head = next;
    return true;
  }
  bool pop(u8& b) {
    const u8 t = tail;
    if (t == head) return false;
    b = data[t];
    __asm__ __volatile__("" ::: "memory");
    tail = static_cast<u8>((t + 1) & (N - 1));
    return true;
  }
};

Ring<k_rx_capacity> g_rx;
Ring<k_tx_capacity> g_tx;
Ring<k_rt_capacity> g_rt;
volatile u16 g_overruns = 0;

}  // namespace

void init() {
  UBRR0 = k_ubrr;
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

bool read(u8& b) {
  return g_rx.pop(b);
}
bool read_realtime(u8& b) {
  return g_rt.pop(b);
}
bool has_input() {
  return !g_rx.empty() || !g_rt.empty();
}

bool write(u8 b) {
  if (!g_tx.push(b)) return false;
  UCSR0B |= _BV(UDRIE0);  // the data-register-empty interrupt sends it
  return true;
}

usize tx_space() {
  return k_tx_capacity - 1 - g_tx.count();
}

u16 rx_overruns() {
  Atomic atomic;
  return g_overruns;
}

void on_receive() {
  const u8 status = UCSR0A;
  const u8 b = UDR0;
  if ((status & _BV(FE0)) != 0) return;  // a framing error: noise, not a byte
  if (protocol::is_realtime(b)) {
    if (b == static_cast<u8>(protocol::Realtime::EmergencyStop)) bridges::off();
    if (!g_rt.push(b) && b == static_cast<u8>(protocol::Realtime::EmergencyStop)) {
      // The queue is full of other real-time bytes: the stop must not be lost.
      g_rt.data[(g_rt.head - 1) & (k_rt_capacity - 1)] = b;
    }
    return;
  }
  if (!g_rx.push(b)) g_overruns = static_cast<u16>(g_overruns + 1);
}

void on_data_register_empty() {
  u8 b;
  if (g_tx.pop(b)) {
    UDR0 = b;
  } else {
    UCSR0B &= static_cast<u8>(~_BV(UDRIE0));
  }
}

}  // namespace uart
}  // namespace firmware
}  // namespace tendril

ISR(USART0_RX_vect) {
  tendril::firmware::uart::on_receive();
}
ISR(USART0_UDRE_vect) {
  tendril::firmware::uart::on_data_register_empty();
}
