// The virtual drive's object dictionary: SDO reads and writes, with CiA 301's abort codes, and
// the PDO communication and mapping objects (drive.hpp lists them).
#include <algorithm>

#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/lingxtend_units.hpp"
#include "tendril/canopen/objects.hpp"
#include "tendril/canopen/sdo.hpp"
#include "tendril/sim/lingxtend/drive.hpp"

namespace tendril::sim::lingxtend {
namespace {

namespace co = canopen;
namespace bus = canopen::lingxtend_bus;
using co::sdo::Abort;

constexpr std::uint32_t abort_code(Abort a) {
  return static_cast<std::uint32_t>(a);
}

// Identity (0x1018): Tendril's simulated drive.
constexpr std::uint32_t k_vendor_id = 0x00000000;  // no CiA vendor id: a simulation
constexpr std::uint32_t k_product_code = 0x4C58;   // "LX"
constexpr std::uint32_t k_revision = 1;
// Device type 0x1000: CiA 402 (0x0192), servo drive (additional information 0x0002).
constexpr std::uint32_t k_device_type = 0x00020192;
// Supported drive modes 0x6502: cyclic synchronous position, velocity, torque (bits 7, 8, 9).
constexpr std::uint32_t k_supported_modes = (1u << 7) | (1u << 8) | (1u << 9);

}  // namespace

Drive::PdoSlot* Drive::pdo_of(std::uint16_t index, bool& comm) {
  return const_cast<PdoSlot*>(static_cast<const Drive*>(this)->pdo_of(index, comm));
}

const Drive::PdoSlot* Drive::pdo_of(std::uint16_t index, bool& comm) const {
  for (const PdoSlot& s : pdos_) {
    if (s.config.comm_index == index) return comm = true, &s;
    if (s.config.map_index == index) return comm = false, &s;
  }
  return nullptr;
}

bool Drive::pdo_valid(const PdoSlot& s) const {
  return (s.cob_id & co::pdo::k_pdo_disabled) == 0 && s.count == s.config.entries;
}

std::uint32_t Drive::read_object(std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                                 std::uint8_t& size) const {
  const AxisState& a = axis_model_.state();
  bool comm = false;
  if (const PdoSlot* s = pdo_of(index, comm)) {
    if (comm) {
      if (sub == 0) return value = 2, size = 1, 0;
      if (sub == 1) return value = s->cob_id, size = 4, 0;
      if (sub == 2) return value = s->transmission, size = 1, 0;
      return abort_code(Abort::NoSubindex);
    }
    if (sub == 0) return value = s->count, size = 1, 0;
    if (sub <= 8) return value = s->map[sub - 1], size = 4, 0;
    return abort_code(Abort::NoSubindex);
  }
  auto one = [&](std::uint32_t v, std::uint8_t n) -> std::uint32_t {
    if (sub != 0) return abort_code(Abort::NoSubindex);
    value = v, size = n;
    return 0;
  };
  switch (index) {
    case co::od::k_device_type:
      return one(k_device_type, 4);
    case co::od::k_error_register:
      return one(error_register_, 1);
    case co::od::k_heartbeat_producer:
      return one(heartbeat_ms_, 2);
    case co::od::k_heartbeat_consumer:
      if (sub == 0) return value = 1, size = 1, 0;
      if (sub == 1) return value = consumer_, size = 4, 0;
      return abort_code(Abort::NoSubindex);
    case co::od::k_abort_connection:
      return one(static_cast<std::uint16_t>(abort_option_), 2);
    case co::od::k_identity:
      if (sub == 0) return value = 4, size = 1, 0;
      if (sub == 1) return value = k_vendor_id, size = 4, 0;
      if (sub == 2) return value = k_product_code, size = 4, 0;
      if (sub == 3) return value = k_revision, size = 4, 0;
      if (sub == 4) return value = node(), size = 4, 0;
      return abort_code(Abort::NoSubindex);
    case co::od::k_error_code:
      return one(error_code_, 2);
    case co::od::k_controlword:
      return one(controlword_, 2);
    case co::od::k_statusword:
      return one(statusword(), 2);
    case co::od::k_quick_stop_option:
      return one(static_cast<std::uint16_t>(quick_stop_option_), 2);
    case co::od::k_modes_of_operation:
      return one(static_cast<std::uint8_t>(mode_), 1);
    case co::od::k_modes_display:
      return one(static_cast<std::uint8_t>(axis_model_.state().mode), 1);
    case co::od::k_position_actual:
      return one(static_cast<std::uint32_t>(a.position_counts), 4);
    case co::od::k_velocity_actual:
      return one(static_cast<std::uint32_t>(bus::to_counts<double>(axis_, a.measured_velocity)), 4);
    case co::od::k_torque_actual: {
      const ServoParams& p = axis_model_.params();
      const double effort =
          p.motor.torque_constant_nm_a * a.measured_current_a / p.transmission.load_per_motor_rad;
      return one(static_cast<std::uint16_t>(bus::to_torque_per_mille<double>(axis_, effort)), 2);
    }
    case co::od::k_current_actual:
      return one(
          static_cast<std::uint16_t>(bus::to_current_per_mille<double>(a.measured_current_a)), 2);
    case co::od::k_target_torque:
      return one(static_cast<std::uint16_t>(target_torque_), 2);
    case co::od::k_target_position:
      return one(static_cast<std::uint32_t>(target_position_), 4);
    case co::od::k_target_velocity:
      return one(static_cast<std::uint32_t>(target_velocity_), 4);
    case co::od::k_rated_current:
      return one(static_cast<std::uint32_t>(bus::k_rated_current_a * 1000.0 + 0.5), 4);
    case co::od::k_rated_torque:
      return one(static_cast<std::uint32_t>(bus::rated_effort<double>(axis_) * 1000.0 + 0.5), 4);
    case co::od::k_supported_modes:
      return one(k_supported_modes, 4);
    default:
      return abort_code(Abort::NoObject);
  }
}

std::uint32_t Drive::write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                  std::uint8_t size, std::uint64_t now_us) {
  bool comm = false;
  if (PdoSlot* s = pdo_of(index, comm)) return write_pdo(*s, comm, sub, value, size);
  // Read-only objects, then the writable ones with their sizes.
  std::uint8_t want = 0;
  bool writable = true;
  switch (index) {
    case co::od::k_device_type:
    case co::od::k_position_actual:
    case co::od::k_velocity_actual:
    case co::od::k_rated_current:
    case co::od::k_rated_torque:
    case co::od::k_supported_modes:
      want = 4, writable = false;
      break;
    case co::od::k_error_register:
    case co::od::k_modes_display:
      want = 1, writable = false;
      break;
    case co::od::k_error_code:
    case co::od::k_statusword:
    case co::od::k_torque_actual:
    case co::od::k_current_actual:
      want = 2, writable = false;
      break;
    case co::od::k_identity:
      if (sub > 4) return abort_code(Abort::NoSubindex);
      return abort_code(Abort::ReadOnly);
    case co::od::k_heartbeat_consumer:
      if (sub == 0) return abort_code(Abort::ReadOnly);
      if (sub != 1) return abort_code(Abort::NoSubindex);
      if (size > 4) return abort_code(Abort::TooLong);
      if (size < 4) return abort_code(Abort::TooShort);
      consumer_ = value & 0x7FFFFFu;  // CiA 301: bits 23..16 the node, 15..0 the time
      consumer_watching_ = false;
      return 0;
    case co::od::k_abort_connection:
    case co::od::k_heartbeat_producer:
    case co::od::k_controlword:
    case co::od::k_quick_stop_option:
    case co::od::k_target_torque:
      want = 2;
      break;
    case co::od::k_modes_of_operation:
      want = 1;
      break;
    case co::od::k_target_position:
    case co::od::k_target_velocity:
      want = 4;
      break;
    default:
      return abort_code(Abort::NoObject);
  }
  if (sub != 0) return abort_code(Abort::NoSubindex);
  if (!writable) return abort_code(Abort::ReadOnly);
  if (size > want) return abort_code(Abort::TooLong);
  if (size < want) return abort_code(Abort::TooShort);
  switch (index) {
    case co::od::k_heartbeat_producer:
      heartbeat_ms_ = static_cast<std::uint16_t>(value);
      next_heartbeat_us_ = now_us + static_cast<std::uint64_t>(heartbeat_ms_) * 1000u;
      return 0;
    case co::od::k_abort_connection:
      if (static_cast<std::int16_t>(value) < 0 || static_cast<std::int16_t>(value) > 3) {
        return abort_code(Abort::InvalidValue);
      }
      abort_option_ = static_cast<std::int16_t>(value);
      return 0;
    case co::od::k_controlword:
      apply_controlword(static_cast<std::uint16_t>(value), now_us);
      return 0;
    case co::od::k_quick_stop_option:
      if (static_cast<std::int16_t>(value) != co::cia402::k_quick_stop_option) {
        return abort_code(Abort::InvalidValue);  // only option 2 is implemented
      }
      quick_stop_option_ = static_cast<std::int16_t>(value);
      return 0;
    case co::od::k_modes_of_operation:
      if (!co::cia402::is_cyclic_mode(static_cast<std::int8_t>(value))) {
        return abort_code(Abort::InvalidValue);
      }
      apply_mode(static_cast<std::int8_t>(value));
      return 0;
    case co::od::k_target_torque:
      target_torque_ = static_cast<std::int16_t>(value);
      return 0;
    case co::od::k_target_position:
      target_position_ = static_cast<std::int32_t>(value);
      return 0;
    case co::od::k_target_velocity:
      target_velocity_ = static_cast<std::int32_t>(value);
      return 0;
    default:
      return abort_code(Abort::General);
  }
}

// PDO communication and mapping objects, with CiA 301's rules: the mapping changes only while
// the PDO is disabled and its count is 0; only the layout's objects map, in its order.
std::uint32_t Drive::write_pdo(PdoSlot& s, bool comm, std::uint8_t sub, std::uint32_t value,
                               std::uint8_t size) {
  if (comm) {
    if (sub == 0) return abort_code(Abort::ReadOnly);
    if (sub > 2) return abort_code(Abort::NoSubindex);
    const std::uint8_t want = sub == 1 ? 4 : 1;
    if (size > want) return abort_code(Abort::TooLong);
    if (size < want) return abort_code(Abort::TooShort);
    if (sub == 1) {
      const std::uint32_t cob = value & ~co::pdo::k_pdo_disabled;
      if (cob != static_cast<std::uint32_t>(s.config.cob_base) + node()) {
        return abort_code(Abort::InvalidValue);
      }
      const bool enabling = (value & co::pdo::k_pdo_disabled) == 0;
      if (enabling && s.count != s.config.entries) return abort_code(Abort::ParameterIncompatible);
      s.cob_id = value;
      return 0;
    }
    if (value != co::pdo::k_transmission_sync) return abort_code(Abort::InvalidValue);
    s.transmission = static_cast<std::uint8_t>(value);
    return 0;
  }
  if (sub > 8) return abort_code(Abort::NoSubindex);
  const std::uint8_t want = sub == 0 ? 1 : 4;
  if (size > want) return abort_code(Abort::TooLong);
  if (size < want) return abort_code(Abort::TooShort);
  if ((s.cob_id & co::pdo::k_pdo_disabled) == 0) return abort_code(Abort::CannotStoreState);
  if (sub == 0) {
    if (value != 0 && value != s.config.entries) return abort_code(Abort::ParameterIncompatible);
    for (std::uint8_t i = 0; i < value; ++i) {
      if (s.map[i] != s.config.map[i]) return abort_code(Abort::ParameterIncompatible);
    }
    s.count = static_cast<std::uint8_t>(value);
    return 0;
  }
  if (s.count != 0) return abort_code(Abort::CannotStoreState);
  if (sub > s.config.entries || value != s.config.map[sub - 1]) {
    return abort_code(Abort::NotMappable);
  }
  s.map[sub - 1] = value;
  return 0;
}

}  // namespace tendril::sim::lingxtend
