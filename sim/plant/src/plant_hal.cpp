// The controller's HAL over the simulated arm, with an in-memory EEPROM.
#include "tendril/sim/plant_hal.hpp"

#include <algorithm>

namespace tendril::sim {

PlantHal::PlantHal(const PlantParams& p) : plant_(p) { eeprom_.fill(0xFF); }

PlantHal::PlantHal(const PlantParams& p, const Vec3<double>& start_theta_rad) : plant_(p) {
  eeprom_.fill(0xFF);
  plant_.power_up(start_theta_rad);
}

void PlantHal::read_encoders(i32 (&counts)[3]) {
  for (usize i = 0; i < 3; ++i) counts[i] = plant_.encoder_count(i) - count_zero_[i];
}

void PlantHal::read_currents(i16 (&milliamps)[3]) {
  for (usize i = 0; i < 3; ++i) milliamps[i] = plant_.state().axis[i].sense_ma;
}

void PlantHal::write_bridges(const control::HBridgeCommand (&cmd)[3]) { plant_.set_bridges(cmd); }

void PlantHal::outputs_off() { plant_.disable_bridges(); }

void PlantHal::write_gripper_us(u16 pulse_us) { plant_.set_gripper_us(pulse_us); }

bool PlantHal::load_params(u8* dst, usize n) {
  if (n > k_eeprom_bytes || (dst == nullptr && n > 0)) return false;
  std::copy_n(eeprom_.begin(), n, dst);
  return true;
}

bool PlantHal::store_params(const u8* src, usize n) {
  if (eeprom_write_fault_ || n > k_eeprom_bytes || (src == nullptr && n > 0)) return false;
  std::array<u8, k_eeprom_bytes> before;
  if (on_store_) before = eeprom_;
  std::copy_n(src, n, eeprom_.begin());
  if (on_store_ && !on_store_(eeprom_)) {
    eeprom_ = before;
    return false;
  }
  ++eeprom_writes_;
  return true;
}

void PlantHal::restart() {
  plant_.disable_bridges();
  plant_.set_gripper_us(0);
  for (usize i = 0; i < 3; ++i) count_zero_[i] = plant_.encoder_count(i);
}

}  // namespace tendril::sim

namespace tendril::sim {

void PlantHal::set_eeprom(std::span<const u8> image) {
  eeprom_.fill(0xFF);
  std::copy_n(image.begin(), std::min(image.size(), eeprom_.size()), eeprom_.begin());
}

}  // namespace tendril::sim
