// Tendril on the Arduino Mega 2560: the worm-arm controller and its line protocol on the
// board's peripherals. This file is the main loop; the controller is the portable core's
// WormController<float, FirmwareHal> and the protocol its Session, both unchanged.
//
//   Timer5 tick (loop_hz) --> cycle: real-time bytes, controller step (encoders, target, IK,
//                             PIDs, monitors, bridges), then the session's tick (events,
//                             pushed status reports)
//   remaining time        --> received bytes to the session: lines parsed and executed,
//                             replies queued for the UART; then the next byte of a pending
//                             parameter write; nothing to do: the CPU sleeps
//
// Everything that touches the controller runs here, in the main context, one thing at a
// time, so the controller needs no locks. A cycle starts as soon as the loop sees the tick:
// between two cycles the loop handles one received byte at a time, so a cycle waits for the
// byte in hand (a complete line's command included) and no longer. When cycles overrun their
// period the loop still takes up to a line of input after each one, so the host is heard.
// Sending never stalls the control loop: a reply that finds the transmit ring full waits for
// room while running every control cycle that falls due (the controller is between calls
// whenever the session writes). Around this loop run the interrupts: the encoders, the UART,
// the ADC scan and the tick, whose deadman turns the bridges off when the loop stops cycling
// and which feeds the watchdog while it does not (clock.hpp, watchdog.hpp).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "bridges.hpp"
#include "clock.hpp"
#include "current_sense.hpp"
#include "encoders.hpp"
#include "firmware_hal.hpp"
#include "io.hpp"
#include "param_eeprom.hpp"
#include "pins.hpp"
#include "servo.hpp"
#include "tendril/controller/worm_controller.hpp"
#include "tendril/protocol/session.hpp"
#include "uart.hpp"
#include "watchdog.hpp"

namespace tendril {
namespace firmware {

namespace {

using Controller = controller::WormController<float, FirmwareHal>;

class MainLoop;

// The session's output: whole lines into the UART's transmit ring.
struct UartSink {
  MainLoop* loop;
  void write(const char* s, usize n);
};

// Received bytes handled between two cycles when the loop is behind (a line is at most 96).
constexpr u8 k_bytes_when_late = 100;

class MainLoop {
 public:
  MainLoop() : ctl_(hal_), sink_{this}, session_(ctl_, sink_) {}

  // Power-up of the controller: outputs off, parameters from the EEPROM, the boot event.
  void begin() {
    ctl_.begin(clock::micros());
    clock::set_period_us(ctl_.loop_period_us());
  }

  [[noreturn]] void run() {
    for (;;) {
      if (clock::tick_pending()) {
        cycle(true);
        // A cycle that overran its period finds the next tick already pending: take some of
        // the host's input first, or a loop that never keeps up would never hear a command.
        if (clock::tick_pending()) {
          serve_input(k_bytes_when_late);
          store_step();
        }
        continue;
      }
      u8 b;
      if (uart::read_realtime(b)) {
        realtime(b, clock::micros(), true);
        continue;
      }
      if (uart::read(b)) {
        receive(b);
        continue;
      }
      idle();
    }
  }

  // One control cycle; `outer` is false inside a wait for transmit room (the session is in the
  // middle of a reply then and must not be entered).
  __attribute__((noinline)) void cycle(bool outer) {
    u8 missed = 0;
    clock::take_tick(missed);
    set_high(pins::loop_busy());
    // The cycle's time is when it starts, not when its tick came: a command handled between
    // the two has already given the controller a later time, and time must not go back.
    const u32 t = clock::micros();
    u8 b;
    // Status queries are only counted here and answered after the step: an answer may wait
    // for room in the transmit ring and run the cycles that fall due meanwhile, which would
    // step the controller past t before this cycle's step(t).
    while (uart::read_realtime(b)) realtime(b, t, false);
    ctl_.step(t);
    set_low(pins::loop_busy());
    clock::set_period_us(ctl_.loop_period_us());
    if (outer) {
      send_status_requests(t);
      session_.tick(t);
    }
  }

  // The control cycles due while a command runs (a motion's check takes up to 1.5 s): the
  // controller calls this between the check's samples (hal.hpp, run_due_cycles). The session
  // is inside the command then and is not entered; its events and status replies wait.
  void run_due_cycles() {
    if (clock::tick_pending()) cycle(false);
  }

  // Waits until the transmit ring has room, running the control cycles that fall due.
  void wait_for_tx_space() {
    if (clock::tick_pending()) {
      cycle(false);
      return;
    }
    sleep_until_interrupt();
  }

 private:
  // Up to `max` received bytes, stopping after a line's end (its command has then run).
  void serve_input(u8 max) {
    u8 b;
    for (u8 i = 0; i < max && uart::read(b); ++i) {
      receive(b);
      if (b == '\n' || b == '\r') return;
    }
  }

  __attribute__((noinline)) void receive(u8 b) {
    const u32 now = clock::micros();
    ctl_.link_activity(now);
    session_.receive(b, now);
    // A command may take long (a motion is checked whole before it is queued); the host was
    // waiting for its reply meanwhile, not silent.
    ctl_.link_activity(clock::micros());
  }

  // A real-time byte: the controller acts on it at once; a status query is answered by the
  // session as soon as it may write.
  void realtime(u8 b, u32 now, bool outer) {
    if (b == static_cast<u8>(protocol::Realtime::StatusQuery)) {
      ctl_.link_activity(now);
      if (status_requests_ < 255) ++status_requests_;
      if (outer) send_status_requests(now);
      return;
    }
    ctl_.realtime(static_cast<protocol::Realtime>(b), now);
  }

  void send_status_requests(u32 now) {
    while (status_requests_ != 0) {
      --status_requests_;
      session_.receive(static_cast<u8>(protocol::Realtime::StatusQuery), now);
    }
  }

  void idle() {
    store_step();
    sleep_until_interrupt();
  }

  // The next byte of a pending parameter store, when the EEPROM can take it: the image is
  // the controller's parameters as they are now (param_eeprom.hpp).
  void store_step() {
    if (!param_eeprom::ready()) return;
    u8 image[controller::k_param_image_size];
    controller::serialize_params(ctl_.params(), image);
    param_eeprom::write_next(image, controller::k_param_image_size);
  }

  // Sleeps (idle mode: timers and UART run) unless work arrived; the `sei; sleep` pair makes
  // the check and the sleep atomic, so a wake-up cannot slip in between and be missed.
  static void sleep_until_interrupt() {
    cli();
    if (!clock::tick_pending() && !uart::has_input()) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }

  FirmwareHal hal_;
  Controller ctl_;
  UartSink sink_;
  protocol::Session<float, Controller, UartSink> session_;
  u8 status_requests_ = 0;
};

void UartSink::write(const char* s, usize n) {
  for (usize i = 0; i < n; ++i) {
    while (!uart::write(static_cast<u8>(s[i]))) loop->wait_for_tx_space();
  }
}

MainLoop g_loop;

}  // namespace

void FirmwareHal::run_due_cycles() {
  g_loop.run_due_cycles();
}

}  // namespace firmware
}  // namespace tendril

int main() {
  using namespace tendril::firmware;
  bridges::init();
  servo::init();
  encoders::init();
  current_sense::init();
  uart::init();
  output_low(pins::loop_busy());
  clock::init(1000);
  set_sleep_mode(SLEEP_MODE_IDLE);
  sei();
  g_loop.begin();
  watchdog::start();
  g_loop.run();
}
