// The worm-drive arm with its Arduino Mega simulated: the firmware image on the simulated
// ATmega2560 (mega_board.hpp) wired pin for pin to the simulated plant (sim/plant), as the
// board is wired to the L298N modules and the motors (firmware/avr/pins.hpp).
//
// Every 25 us of simulated time (400 MCU cycles, the plant's own sub-step):
//   - the encoder levels the plant reached at the end of the previous step go onto the
//     encoder pins (so an edge reaches the MCU at most 25 us after it happened);
//   - the bridge inputs are sampled: for each ENABLE pin the duty comes from Timer4's
//     registers — OCR4x and ICR4, with the compare output mode in TCCR4A: non-inverting gives
//     (OCR4x + 1) / (ICR4 + 1), OCR4x >= ICR4 constantly high; with the compare output
//     disconnected the pin is its PORT level, and an input pin reads low (the wiring's
//     pull-down). IN1/IN2 are the port pins' levels. These go to Plant::set_bridge_pins, and
//     the plant resolves the PWM edges itself at the same 20 kHz;
//   - the servo pulse width comes from Timer1 (OCR1A + 1 counts of 0.5 us, when its compare
//     output drives the pin) and goes to the gripper;
//   - the sense voltages (filtered sense current x 0.5 ohm) go to ADC0...ADC2;
//   - the plant steps 25 us.
// Reading the registers instead of timing every pin edge is exact for the duty and direction
// (what the L298N's average behaviour depends on) and keeps the simulation near real time.
//
// As a link::Device it plugs into the DeviceServer (a pty in real time: tendril-hil) and into
// MegaArmStream (simulated time, for tests and the CLI).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tendril/hil/cycle_monitor.hpp"
#include "tendril/hil/mega_board.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/port/types.hpp"
#include "tendril/sim/plant.hpp"
#include "tendril/sim/plant_params.hpp"

namespace tendril::hil {

// The firmware image the build made.
std::string default_firmware_elf();

struct MegaArmOptions {
  std::string elf = default_firmware_elf();
  sim::PlantParams plant = sim::paper_plant_params();
  std::vector<u8> eeprom;  // EEPROM contents at power-up (empty: erased)
  bool profile = false;    // per-stage cycle budget (cycle_monitor.hpp); slower
  // Output nobody has taken (bytes) beyond which the board's serial port takes no more input.
  std::size_t output_capacity = 1 << 16;
  // The firmware pushes reports and events whether or not anyone reads them: beyond this many
  // bytes untaken the oldest half is dropped, from a line start, and counted (output_dropped).
  std::size_t max_output = 1 << 22;
};

// What the plant's bridge inputs were set to at the last sample.
struct BridgeInputs {
  std::array<sim::BridgePins, 3> pins;
  u16 servo_us;
};

// How a hang is injected into the firmware (the watchdog's test).
enum class Hang : u8 {
  InterruptsOn = 0,   // the control cycle's entry becomes a jump to itself
  InterruptsOff = 1,  // ... preceded by cli: not even the tick's deadman runs
};

class MegaArm : public link::Device {
 public:
  static constexpr u64 k_plant_step_cycles = 400;  // 25 us at 16 MHz

  explicit MegaArm(MegaArmOptions options = {});
  ~MegaArm() override;
  MegaArm(const MegaArm&) = delete;
  MegaArm& operator=(const MegaArm&) = delete;

  // --- link::Device (times in us of simulated time) ---
  // Takes bytes while the UART's input queue has room (k_input_room) and the output held is
  // below output_capacity; returns how many.
  std::size_t feed(const char* bytes, std::size_t n, u64 now_us) override;
  void tick(u64 now_us) override { advance_to_us(now_us); }
  std::size_t drain(char* out, std::size_t cap) override;
  u64 output_dropped() const override { return dropped_; }
  // The emergency stop, feed hold and resume go to the UART even while the output is full
  // (behind at most k_input_room bytes); the firmware takes them out of the stream itself.
  bool urgent(char byte) const override;
  void feed_urgent(char byte, u64 now_us) override;

  // Bytes queued in front of the UART at most, as in the USB-serial bridge before it: the
  // firmware receives them at the baud rate.
  static constexpr std::size_t k_input_room = 64;

  // --- time ---
  u64 now_us() const { return board_->cycle() / 16; }
  double now_s() const { return board_->time_s(); }
  void advance_to_us(u64 us);
  void run_for(double seconds);

  // --- serial ---
  void send(const std::string& bytes);
  bool has_output() const { return !out_.empty() || !board_->uart_output().empty(); }
  std::string take_output() {
    return std::exchange(out_, std::string()) + board_->take_uart_output();
  }

  // --- inspection ---
  MegaBoard& board() { return *board_; }
  const MegaBoard& board() const { return *board_; }
  sim::Plant& plant() { return plant_; }
  const sim::Plant& plant() const { return plant_; }
  CycleMonitor& monitor() { return *monitor_; }
  const BridgeInputs& bridge_inputs() const { return inputs_; }
  // True when no ENABLE pin is driving: every channel's duty is 0.
  bool outputs_off() const;
  // The firmware's decoded encoder counts, read from its RAM.
  std::array<i32, 3> firmware_counts() const;
  // True while the firmware still has parameter bytes to write to the EEPROM (its RAM).
  bool eeprom_writing() const;
  // Runs until the EEPROM writes are done (at most `limit_s`); false if they are not.
  bool wait_eeprom(double limit_s = 2.0);

  // --- faults ---
  void inject_hang(Hang how);
  void clear_hang();

 private:
  void plant_step(u64 cycle);
  void sample_inputs();
  void drive_encoders(bool all);
  // Moves the board's UART output to out_, dropping the oldest half beyond max_output.
  void collect_output();

  MegaArmOptions options_;
  std::unique_ptr<MegaBoard> board_;
  sim::Plant plant_;
  std::unique_ptr<CycleMonitor> monitor_;
  BridgeInputs inputs_{};
  std::array<sim::EncoderLevels, 3> driven_{};   // levels on the pins now
  std::array<sim::EncoderLevels, 3> pending_{};  // levels the plant reached, for the next step
  bool redrive_ = true;
  u32 resets_seen_ = 0;
  u32 hang_address_ = 0;
  std::array<u16, 2> hang_saved_{};
  u16 counts_address_ = 0;
  u16 eeprom_pending_address_ = 0;
  std::string out_;  // output drained from the board but not yet taken
  u64 dropped_ = 0;  // bytes of output dropped (max_output)
};

}  // namespace tendril::hil
