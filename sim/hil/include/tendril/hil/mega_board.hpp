// A simulated Arduino Mega 2560: Debian's libsimavr running an unmodified firmware image
// (.elf) on an ATmega2560 at 16 MHz, cycle by cycle, with the board's connections exposed to
// C++: pin levels in and out, timer registers, the USB serial port (UART0), the ADC inputs,
// the EEPROM and the flash.
//
// Time is simavr's cycle counter: 16 cycles a microsecond, counted on through resets and
// sleep. run_until() executes one instruction at a time so that an observer can see each one
// (the profiler and the cycle measurements, cycle_monitor.hpp); host work that must happen at
// a fixed rate — the plant — runs from a simavr cycle timer registered with every().
//
// UART0 is connected at the byte level: bytes given to uart_input() reach the UART's receiver
// at its baud rate (simavr paces them; the next waits while its receive FIFO is full), and
// every byte the firmware writes to UDR0 is collected for take_uart_output().
//
// Pin levels seen from outside: an output pin drives its PORT bit; an input pin is left to the
// outside world (drive_input), and reads as low where nothing drives it (the wiring's
// pull-downs on the L298N ENABLE inputs, docs/firmware.md).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pins.hpp"
#include "tendril/hil/elf_image.hpp"
#include "tendril/port/types.hpp"

struct avr_t;
struct avr_irq_t;

namespace tendril::hil {

// One executed instruction (or one stretch of sleep) as the observer sees it.
struct Step {
  u32 pc;          // byte address of the instruction executed (or of the sleep instruction)
  u16 opcode;      // its first word
  u32 pc_next;     // where execution continues after it (the return address if an
                   // interrupt was entered)
  u64 cycle;       // cycle counter before
  u64 cycles;      // cycles it took (sleep included)
  bool slept;      // the core slept during this step
  bool interrupt;  // an interrupt was entered after it: the core is at the vector `vector`
  u8 vector;
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const Step& s) = 0;
  // The MCU was reset (watchdog, or reset()) at `cycle`.
  virtual void on_reset(u64 cycle) { (void)cycle; }
};

class MegaBoard {
 public:
  static constexpr u32 k_frequency_hz = 16000000;
  static constexpr u32 k_vector_count = 57;  // ATmega2560, 4 bytes each

  // Loads `elf_path` into a fresh ATmega2560; std::runtime_error if it cannot.
  explicit MegaBoard(const std::string& elf_path);
  ~MegaBoard();
  MegaBoard(const MegaBoard&) = delete;
  MegaBoard& operator=(const MegaBoard&) = delete;

  const ElfImage& image() const { return image_; }

  // --- time ---
  u64 cycle() const;
  double time_s() const { return static_cast<double>(cycle()) / k_frequency_hz; }
  // Runs until the cycle counter reaches `cycle`; std::runtime_error if the core crashes or
  // stops (e.g. sleeps with interrupts off).
  void run_until(u64 cycle);
  void run_for_s(double seconds);
  // Calls f(cycle) every `period` cycles from now on (one such slot; kept across resets).
  void every(u64 period, std::function<void(u64)> f);
  void set_observer(StepObserver* o) { observer_ = o; }
  // A reset of the MCU (the reset button); the watchdog's reset comes from simavr itself.
  void reset();
  u32 resets() const { return resets_; }
  u64 last_reset_cycle() const { return last_reset_cycle_; }

  // --- pins ---
  bool is_output(const firmware::pins::Pin& p) const;
  // The level the pin puts on its wire: PORT bit for an output, low (pulled down) for an input.
  bool level(const firmware::pins::Pin& p) const;
  // Drives an input pin from outside (an encoder channel).
  void drive_input(const firmware::pins::Pin& p, bool high);
  // Calls f(high, cycle) whenever the firmware changes an output pin's level.
  void on_output_change(const firmware::pins::Pin& p, std::function<void(bool, u64)> f);

  // --- registers and memory ---
  u8 reg8(u16 address) const;
  u16 reg16(u16 address_low) const;
  void write_ram(u16 address, std::span<const u8> bytes);
  std::vector<u8> read_ram(u16 address, std::size_t n) const;
  u16 stack_pointer() const;
  u16 flash_word(u32 byte_address) const;
  void patch_flash_word(u32 byte_address, u16 word);

  // --- UART0 ---
  void uart_input(std::span<const u8> bytes);
  std::size_t uart_input_pending() const { return uart_in_.size(); }
  std::string take_uart_output();
  const std::string& uart_output() const { return uart_out_; }

  // --- ADC ---
  void set_adc_mv(u8 channel, u32 millivolts);

  // --- EEPROM ---
  static constexpr std::size_t k_eeprom_bytes = 4096;  // ATmega2560
  std::vector<u8> eeprom() const;
  void set_eeprom(std::span<const u8> bytes);  // the rest erased (0xFF)

  avr_t* raw() { return avr_; }

 private:
  static void reset_hook(avr_t* avr);
  static u64 periodic_hook(avr_t* avr, u64 when, void* param);
  static void uart_out_hook(avr_irq_t* irq, u32 value, void* param);
  static void uart_xon_hook(avr_irq_t* irq, u32 value, void* param);
  static void uart_xoff_hook(avr_irq_t* irq, u32 value, void* param);
  static void pin_hook(avr_irq_t* irq, u32 value, void* param);
  void after_reset();
  void edge_triggered_interrupts();
  static u64 after_reset_hook(avr_t* avr, u64 when, void* param);
  void arm_periodic();
  void pump_uart();
  avr_irq_t* pin_irq(const firmware::pins::Pin& p) const;

  struct PinWatch {
    MegaBoard* board;
    firmware::pins::Pin pin;
    std::function<void(bool, u64)> f;
    bool known;  // a level has been seen
    bool last;
  };

  ElfImage image_;
  avr_t* avr_ = nullptr;
  void (*core_reset_)(avr_t*) = nullptr;
  StepObserver* observer_ = nullptr;
  u64 period_ = 0;
  std::function<void(u64)> periodic_;
  u32 resets_ = 0;
  u64 last_reset_cycle_ = 0;
  std::deque<u8> uart_in_;
  bool uart_xon_ = true;
  std::string uart_out_;
  std::vector<std::unique_ptr<PinWatch>> watches_;
  mutable std::array<avr_irq_t*, 12 * 8> pin_irqs_{};  // looked up once (a lookup walks a list)
  std::array<avr_irq_t*, 16> adc_irqs_{};
  avr_irq_t* uart_in_irq_ = nullptr;
  std::array<u8, 12> external_mask_{}, external_value_{};  // per port 'A'...'L': driven inputs
};

}  // namespace tendril::hil
