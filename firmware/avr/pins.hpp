// The Arduino Mega 2560's pin map for the worm-drive arm: the one place that says which pin
// carries which signal. The firmware drives its registers from it and the simulated board
// (sim/hil) connects the simulated plant to the same pins, so the two cannot disagree.
//
// Wiring (docs/firmware.md has the same table with the L298N modules' terminal names):
//
//   signal                       Mega pin   port  hardware function
//   motor 1 ENABLE (L298N #1 ENA)  D6        PH3   OC4A, Timer4 PWM
//   motor 1 IN1 / IN2              D22 / D23 PA0 / PA1
//   motor 2 ENABLE (L298N #1 ENB)  D7        PH4   OC4B
//   motor 2 IN3 / IN4              D24 / D25 PA2 / PA3
//   motor 3 ENABLE (L298N #2 ENA)  D8        PH5   OC4C
//   motor 3 IN1 / IN2              D26 / D27 PA4 / PA5
//   encoder 1 A / B                D2 / D3   PE4 / PE5  INT4 / INT5
//   encoder 2 A / B                D18 / D19 PD3 / PD2  INT3 / INT2
//   encoder 3 A / B                D20 / D21 PD1 / PD0  INT1 / INT0
//   gripper servo signal           D11       PB5   OC1A, Timer1 (50 Hz pulses)
//   sense 1 / 2 / 3 (L298N SENSE)  A0 / A1 / A2 PF0..PF2  ADC0..ADC2
//   loop-busy marker (LED)         D13       PB7   high while a control cycle runs
//   host serial                    D0 / D1   PE0 / PE1  USART0 (USB, 115200 8N1)
//
// The six encoder channels take all six external-interrupt pins the Mega brings out, so
// every edge interrupts on its own pin (INT6/INT7 are not on the headers). The three ENABLE
// pins are the three compare outputs of one 16-bit timer, so the PWM of all motors shares one
// counter (20 kHz fast PWM, TOP = ICR4 = 799). Timer5 (no pins used) paces the control loop.
//
// Plain data with no AVR headers, so that host code can include it too.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace pins {

// One I/O pin: its port letter ('A'...'L'), bit, and the Arduino Mega pin number printed on
// the board (D number; the analog pins A0... are 54...).
struct Pin {
  char port;
  u8 bit;
  u8 arduino;
};

constexpr usize k_motors = 3;

// L298N ENABLE of motor i (drive axis i + 1): Timer4's compare outputs A, B, C.
constexpr Pin enable(usize i) {
  return i == 0 ? Pin{'H', 3, 6} : i == 1 ? Pin{'H', 4, 7} : Pin{'H', 5, 8};
}
// The timer whose compare outputs carry the ENABLE PWM, and its TOP (20 kHz at 16 MHz).
constexpr u8 k_pwm_timer = 4;
constexpr u16 k_pwm_top = 799;

// L298N direction inputs of motor i: IN1 high and IN2 low drives forward (the encoder counts
// up); both low with ENABLE high brakes.
constexpr Pin in1(usize i) {
  return i == 0 ? Pin{'A', 0, 22} : i == 1 ? Pin{'A', 2, 24} : Pin{'A', 4, 26};
}
constexpr Pin in2(usize i) {
  return i == 0 ? Pin{'A', 1, 23} : i == 1 ? Pin{'A', 3, 25} : Pin{'A', 5, 27};
}
// Every direction input is on port A: one write sets all of them.
constexpr char k_direction_port = 'A';
constexpr u8 k_direction_mask = 0x3F;

// Hall encoder channels of motor i and their external interrupts (INTn).
constexpr Pin encoder_a(usize i) {
  return i == 0 ? Pin{'E', 4, 2} : i == 1 ? Pin{'D', 3, 18} : Pin{'D', 1, 20};
}
constexpr Pin encoder_b(usize i) {
  return i == 0 ? Pin{'E', 5, 3} : i == 1 ? Pin{'D', 2, 19} : Pin{'D', 0, 21};
}
constexpr u8 encoder_a_int(usize i) {
  return i == 0 ? 4 : i == 1 ? 3 : 1;
}
constexpr u8 encoder_b_int(usize i) {
  return i == 0 ? 5 : i == 1 ? 2 : 0;
}

// Gripper servo: Timer1 compare output A, 20 ms frame, 0.5 us per count.
constexpr Pin servo() {
  return Pin{'B', 5, 11};
}
constexpr u8 k_servo_timer = 1;

// Current-sense inputs (ADC channel of motor i) and the L298N sense resistor they read.
constexpr u8 sense_adc(usize i) {
  return static_cast<u8>(i);
}
constexpr float k_sense_resistor_ohm = 0.5f;
constexpr float k_adc_reference_v = 5.0f;

// High from the start of a control cycle to the end of its controller step: a scope on D13
// (or the simulator) sees the cycle time.
constexpr Pin loop_busy() {
  return Pin{'B', 7, 13};
}

// USART0, the Mega's USB serial port.
constexpr u32 k_baud = 115200;

// Data-space address of PORTx for a port letter (PINx is one below DDRx, which is one below
// PORTx), as in the ATmega2560 datasheet's register summary.
constexpr u16 port_address(char port) {
  return port == 'A'   ? 0x22
         : port == 'B' ? 0x25
         : port == 'C' ? 0x28
         : port == 'D' ? 0x2B
         : port == 'E' ? 0x2E
         : port == 'F' ? 0x31
         : port == 'G' ? 0x34
         : port == 'H' ? 0x102
         : port == 'J' ? 0x105
         : port == 'K' ? 0x108
                       : 0x10B;  // 'L'
}
constexpr u16 ddr_address(char port) {
  return static_cast<u16>(port_address(port) - 1);
}
constexpr u16 pin_address(char port) {
  return static_cast<u16>(port_address(port) - 2);
}
constexpr u8 mask(const Pin& p) {
  return static_cast<u8>(1u << p.bit);
}

}  // namespace pins
}  // namespace firmware
}  // namespace tendril
