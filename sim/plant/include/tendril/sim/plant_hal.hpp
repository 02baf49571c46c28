// The controller's HAL (core/include/tendril/controller/hal.hpp) on top of the simulated arm.
//
// A controller templated on its HAL runs against PlantHal exactly as against the Mega's: it
// reads encoder counts and sense currents and writes bridge commands and servo pulses. The
// harness around it owns the time: it calls plant().step(dt) between controller cycles.
//
// The parameter storage is a 4096-byte array standing in for the ATmega2560's EEPROM (erased
// bytes read 0xFF). It survives restart(), which models a reset of the controller board:
// outputs off, encoder counts from zero again (they count since the board's power-up), the
// arm itself where it was. The simulated arm starts at the calibration posture unless a start
// posture is given.
#pragma once

#include <array>
#include <functional>
#include <span>

#include "tendril/control/hbridge.hpp"
#include "tendril/port/types.hpp"
#include "tendril/sim/plant.hpp"

namespace tendril::sim {

class PlantHal {
 public:
  static constexpr usize k_eeprom_bytes = 4096;  // ATmega2560

  explicit PlantHal(const PlantParams& p = paper_plant_params());
  // The arm powered up at rest at joint angles theta1..theta3 (rad) instead.
  PlantHal(const PlantParams& p, const Vec3<double>& start_theta_rad);

  // --- The HAL members (controller/hal.hpp) ---
  void read_encoders(i32 (&counts)[3]);
  void read_currents(i16 (&milliamps)[3]);
  void write_bridges(const control::HBridgeCommand (&cmd)[3]);
  void outputs_off();
  void write_gripper_us(u16 pulse_us);
  bool load_params(u8* dst, usize n);
  bool store_params(const u8* src, usize n);
  void run_due_cycles() {}  // the simulation steps the controller itself

  // --- The simulation's side ---
  Plant& plant() { return plant_; }
  const Plant& plant() const { return plant_; }

  // A reset of the controller board: bridges disabled, servo pulses stopped, encoder counts
  // restart at zero; the arm, the plant's faults and the EEPROM are untouched.
  void restart();

  std::span<const u8> eeprom() const { return eeprom_; }
  // Replaces the EEPROM's contents (e.g. an image saved by an earlier run); a shorter image
  // leaves the rest erased (0xFF), a longer one is cut at the EEPROM's size.
  void set_eeprom(std::span<const u8> image);
  void set_eeprom_write_fault(bool failing) { eeprom_write_fault_ = failing; }
  u32 eeprom_writes() const { return eeprom_writes_; }  // store_params calls that succeeded
  // Called after each store with the whole EEPROM, before store_params returns (e.g. to keep
  // it in a file); false fails the store and puts the EEPROM back as it was. nullptr: none.
  void on_store(std::function<bool(std::span<const u8>)> f) { on_store_ = std::move(f); }

 private:
  Plant plant_;
  std::array<i32, 3> count_zero_{};
  std::array<u8, k_eeprom_bytes> eeprom_{};
  bool eeprom_write_fault_ = false;
  std::function<bool(std::span<const u8>)> on_store_;
  u32 eeprom_writes_ = 0;
};

}  // namespace tendril::sim
