// The virtual CiA 402 drive: NMT, SDO server, PDOs at SYNC, the state machine, heartbeat and
// EMCY around one ServoAxis (drive.hpp lists the objects and the abort codes); the object
// dictionary is in drive_objects.cpp.
#include "tendril/sim/lingxtend/drive.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/lingxtend_units.hpp"
#include "tendril/canopen/objects.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::sim::lingxtend {
namespace {

namespace co = canopen;
namespace bus = canopen::lingxtend_bus;
using co::cia402::State;
using co::sdo::Abort;

constexpr std::uint32_t abort_code(Abort a) {
  return static_cast<std::uint32_t>(a);
}

// In CSP, "target reached" (statusword bit 10) within this many counts of the target.
constexpr std::int32_t k_target_window_counts = 50;
// The longest interpolation of a cyclic target: a longer SYNC gap is not a cycle.
constexpr std::uint64_t k_max_interpolation_us = 100'000;

// The error register bits of an EMCY code's class (CiA 301 table 47).
std::uint8_t register_bits(std::uint16_t code) {
  if (code == 0) return 0;
  std::uint8_t r = co::emcy::k_er_generic;
  const std::uint16_t cls = code >> 12;
  if (cls == 0x2) r |= co::emcy::k_er_current;
  if (cls == 0x3) r |= co::emcy::k_er_voltage;
  if (cls == 0x4) r |= co::emcy::k_er_temperature;
  if ((code >> 8) == 0x81 || (code >> 8) == 0x82) r |= co::emcy::k_er_communication;
  if ((code >> 8) == 0x86) r |= co::emcy::k_er_profile;
  if ((code >> 8) == 0xFF) r |= co::emcy::k_er_manufacturer;
  return r;
}

DriveMode mode_of(std::int8_t m) {
  return m == 9 ? DriveMode::Velocity : (m == 10 ? DriveMode::Torque : DriveMode::Position);
}

}  // namespace

Drive::Drive(std::uint8_t axis, ServoParams p, DriveTiming timing)
    : axis_(axis), axis_model_(std::move(p)), timing_(timing) {
  boot(0, true);
}

void Drive::boot(std::uint64_t now_us, bool reset_application) {
  for (std::uint8_t w = 0; w < co::pdo::k_pdo_count; ++w) {
    PdoSlot& s = pdos_[w];
    s.config = co::pdo::config(static_cast<co::pdo::Which>(w));
    s.cob_id = static_cast<std::uint32_t>(s.config.cob_base) + node();
    s.transmission = s.config.transmission;
    s.count = s.config.entries;
    std::fill(std::begin(s.map), std::end(s.map), 0u);
    for (std::uint8_t i = 0; i < s.config.entries; ++i) s.map[i] = s.config.map[i];
  }
  heartbeat_ms_ = bus::k_heartbeat_ms;
  consumer_ = 0;
  consumer_watching_ = false;
  if (reset_application) {
    abort_option_ = co::cia402::k_abort_connection_fault;
    axis_model_.enable(false);
    state_ = State::SwitchOnDisabled;  // "not ready to switch on" passes at once
    controlword_ = 0;
    mode_ = 8;
    axis_model_.set_mode(DriveMode::Position);
    quick_stop_option_ = co::cia402::k_quick_stop_option;
    target_position_ = axis_model_.state().position_counts;
    target_velocity_ = 0;
    target_torque_ = 0;
    if (axis_model_.state().fault != 0) state_ = State::Fault;
  }
  rpdo1_pending_ = rpdo2_pending_ = false;
  synced_ = false;
  nmt_ = co::nmt::State::PreOperational;
  send(co::nmt::heartbeat_frame(node(), co::nmt::State::BootUp), now_us);
  next_heartbeat_us_ = now_us + static_cast<std::uint64_t>(heartbeat_ms_) * 1000u;
}

void Drive::power_cycle(std::uint64_t now_us) {
  outbox_.clear();
  axis_model_.clear_fault();
  error_code_ = 0;
  error_register_ = 0;
  boot(now_us, true);
}

void Drive::send(const Frame& f, std::uint64_t ready_us) {
  outbox_.push_back({f, ready_us});
}

void Drive::run_until(std::uint64_t now_us) {
  if (now_us > now_us_) {
    // In steps no longer than a heartbeat so that timed events land in order.
    while (now_us_ < now_us) {
      std::uint64_t next = now_us;
      if (heartbeat_ms_ != 0 && next_heartbeat_us_ > now_us_) {
        next = std::min(next, next_heartbeat_us_);
      }
      axis_model_.run_us(next - now_us_);
      now_us_ = next;
      update_state(now_us_);
      if (heartbeat_ms_ != 0 && now_us_ >= next_heartbeat_us_) {
        send(co::nmt::heartbeat_frame(node(), nmt_), now_us_);
        next_heartbeat_us_ += static_cast<std::uint64_t>(heartbeat_ms_) * 1000u;
      }
    }
  }
  // The SYNC watch.
  if (timing_.sync_timeout_us != 0 && state_ == State::OperationEnabled && synced_ &&
      now_us_ > last_sync_us_ + timing_.sync_timeout_us) {
    inject_fault(co::emcy::k_heartbeat_error);
  }
  check_consumer();
}

void Drive::check_consumer() {
  const std::uint64_t time_us = static_cast<std::uint64_t>(consumer_ & 0xFFFFu) * 1000u;
  if (time_us == 0 || !consumer_watching_ || now_us_ <= consumer_heard_us_ + time_us) return;
  consumer_watching_ = false;  // one loss per silence
  ++comm_losses_;
  if (state_ != State::OperationEnabled) return;
  switch (abort_option_) {
    case 1:
      inject_fault(co::emcy::k_heartbeat_error);
      return;
    case 2:
      apply_controlword(co::cia402::controlword(co::cia402::Command::DisableVoltage), now_us_);
      return;
    case 3:
      apply_controlword(co::cia402::controlword(co::cia402::Command::QuickStop), now_us_);
      return;
    default:
      return;
  }
}

void Drive::on_heartbeat(const Frame& f, std::uint64_t now_us) {
  std::uint8_t node = 0;
  co::nmt::State st{};
  if (co::nmt::decode_heartbeat(f, node, st) != Status::Ok) return;
  if ((consumer_ & 0xFFFFu) == 0 || node != ((consumer_ >> 16) & 0x7Fu)) return;
  consumer_watching_ = true;
  consumer_heard_us_ = now_us;
}

// Follows the axis: the end of a quick stop or of a fault reaction, a fault it detected.
void Drive::update_state(std::uint64_t now_us) {
  const AxisState& a = axis_model_.state();
  if (a.fault != 0 && state_ != State::Fault && state_ != State::FaultReactionActive) {
    error_code_ = a.fault;
    error_register_ = register_bits(a.fault);
    state_ = a.phase == Phase::Stopping ? State::FaultReactionActive : State::Fault;
    emcy(a.fault, now_us);
  }
  if (state_ == State::FaultReactionActive && a.phase != Phase::Stopping) state_ = State::Fault;
  if (state_ == State::QuickStopActive && a.phase == Phase::Halted) {
    axis_model_.enable(false);
    state_ = State::SwitchOnDisabled;
  }
}

void Drive::emcy(std::uint16_t code, std::uint64_t now_us) {
  if (nmt_ == co::nmt::State::Stopped) return;  // EMCY is not sent in stopped
  send(co::emcy::encode(node(), code, register_bits(code) | error_register_), now_us);
  ++emcy_count_;
}

void Drive::inject_fault(std::uint16_t code) {
  if (code == 0) return;
  axis_model_.raise_fault(code);
  update_state(now_us_);
}

void Drive::receive(const Frame& f, std::uint64_t now_us) {
  run_until(now_us);
  if (f.extended || f.rtr) return;
  const co::Service s = co::service_of(f);
  if (s == co::Service::Nmt) return on_nmt(f, now_us);
  if (nmt_ == co::nmt::State::Stopped) return;
  if (s == co::Service::Sync && co::nmt::is_sync(f)) return on_sync(now_us);
  if (s == co::Service::Heartbeat) return on_heartbeat(f, now_us);
  if (co::node_of(f.id) != node()) return;
  if (s == co::Service::SdoRequest) return on_sdo(f, now_us);
  if (s == co::Service::Rpdo1 || s == co::Service::Rpdo2) return on_rpdo(f, now_us);
}

void Drive::on_nmt(const Frame& f, std::uint64_t now_us) {
  co::nmt::Command cmd{};
  std::uint8_t addressed = 0;
  if (co::nmt::decode_command(f, cmd, addressed) != Status::Ok) return;
  if (!co::nmt::addresses(addressed, node())) return;
  switch (cmd) {
    case co::nmt::Command::Start:
      nmt_ = co::nmt::State::Operational;
      break;
    case co::nmt::Command::Stop:
      nmt_ = co::nmt::State::Stopped;
      break;
    case co::nmt::Command::EnterPreOperational:
      nmt_ = co::nmt::State::PreOperational;
      break;
    case co::nmt::Command::ResetNode:
      boot(now_us, true);
      break;
    case co::nmt::Command::ResetCommunication:
      boot(now_us, false);
      break;
  }
}

void Drive::on_sdo(const Frame& f, std::uint64_t now_us) {
  co::sdo::Request r{};
  const std::uint64_t ready = now_us + timing_.sdo_response_us;
  if (co::sdo::decode_request(f, r) != Status::Ok) {
    // A command this server does not serve (segmented, block): abort it.
    const std::uint16_t index = co::get_u16(&f.data[1]);
    if (f.dlc == 8) {
      send(co::sdo::abort_response(node(), index, f.data[3], abort_code(Abort::BadCommand)), ready);
    }
    return;
  }
  if (r.kind == co::sdo::RequestKind::Abort) return;
  if (r.kind == co::sdo::RequestKind::Upload) {
    std::uint32_t value = 0;
    std::uint8_t size = 0;
    const std::uint32_t a = read_object(r.index, r.subindex, value, size);
    send(a != 0 ? co::sdo::abort_response(node(), r.index, r.subindex, a)
                : co::sdo::upload_response(node(), r.index, r.subindex, value, size),
         ready);
    return;
  }
  const std::uint32_t a = write_object(r.index, r.subindex, r.value, r.size, now_us);
  send(a != 0 ? co::sdo::abort_response(node(), r.index, r.subindex, a)
              : co::sdo::download_response(node(), r.index, r.subindex),
       ready);
}

void Drive::on_rpdo(const Frame& f, std::uint64_t now_us) {
  if (nmt_ != co::nmt::State::Operational) return;
  const bool first = co::service_of(f) == co::Service::Rpdo1;
  const PdoSlot& s = pdos_[first ? 0 : 1];
  if (!pdo_valid(s) || f.id != s.cob_id) return;
  if (f.dlc != s.config.dlc) {
    ++bad_pdo_count_;
    emcy(co::emcy::k_pdo_length, now_us);
    return;
  }
  if (first) {
    co::pdo::decode(f, rpdo1_);
    rpdo1_pending_ = true;
  } else {
    co::pdo::decode(f, rpdo2_);
    rpdo2_pending_ = true;
  }
}

void Drive::on_sync(std::uint64_t now_us) {
  const std::uint64_t gap = synced_ ? now_us - last_sync_us_ : 0;
  last_sync_us_ = now_us;
  synced_ = true;
  if (nmt_ != co::nmt::State::Operational) return;
  // The actual values sampled at SYNC go out first (TPDO1 + TPDO2), then the targets received
  // since the last SYNC take effect.
  const AxisState& a = axis_model_.state();
  const std::uint64_t ready = now_us + timing_.tpdo_us;
  if (pdo_valid(pdos_[2])) {
    co::pdo::Tpdo1 t{statusword(), static_cast<std::int8_t>(a.mode), a.position_counts};
    send(co::pdo::encode(node(), t), ready);
  }
  if (pdo_valid(pdos_[3])) {
    co::pdo::Tpdo2 t{bus::to_counts<double>(axis_, a.measured_velocity),
                     bus::to_current_per_mille<double>(a.measured_current_a), error_register_};
    send(co::pdo::encode(node(), t), ready);
  }
  if (rpdo1_pending_) {
    target_position_ = rpdo1_.target_position;
    if (co::cia402::is_cyclic_mode(rpdo1_.mode)) apply_mode(rpdo1_.mode);
    apply_controlword(rpdo1_.controlword, now_us);
    rpdo1_pending_ = false;
  }
  if (rpdo2_pending_) {
    target_velocity_ = rpdo2_.target_velocity;
    target_torque_ = rpdo2_.target_torque;
    rpdo2_pending_ = false;
  }
  if (state_ == State::OperationEnabled) {
    const double interp = static_cast<double>(std::min(gap, k_max_interpolation_us)) * 1e-6;
    axis_model_.set_setpoint(Setpoint{bus::from_counts<double>(axis_, target_position_),
                                      bus::from_counts<double>(axis_, target_velocity_),
                                      bus::torque_from_per_mille<double>(axis_, target_torque_)},
                             interp);
  }
}

void Drive::apply_mode(std::int8_t mode) {
  mode_ = mode;
  axis_model_.set_mode(mode_of(mode));
}

// The CiA 402 transitions (table 30's command bits: the masks below).
void Drive::apply_controlword(std::uint16_t cw, std::uint64_t now_us) {
  const bool reset_edge = (cw & co::cia402::k_cw_fault_reset) != 0 &&
                          (controlword_ & co::cia402::k_cw_fault_reset) == 0;
  controlword_ = cw;
  const bool shutdown = (cw & 0x87) == 0x06;
  const bool switch_on = (cw & 0x8F) == 0x07;
  const bool enable_op = (cw & 0x8F) == 0x0F;
  const bool disable_voltage = (cw & 0x82) == 0x00;
  const bool quick_stop = (cw & 0x86) == 0x02;
  switch (state_) {
    case State::NotReadyToSwitchOn:
    case State::FaultReactionActive:
    case State::Unknown:
      break;
    case State::Fault:
      if (reset_edge && axis_model_.state().phase != Phase::Stopping) {
        axis_model_.clear_fault();
        error_code_ = 0;
        error_register_ = 0;
        state_ = State::SwitchOnDisabled;
        emcy(co::emcy::k_no_error, now_us);
      }
      break;
    case State::SwitchOnDisabled:
      if (shutdown) state_ = State::ReadyToSwitchOn;
      break;
    case State::ReadyToSwitchOn:
      if (switch_on) state_ = State::SwitchedOn;
      if (disable_voltage || quick_stop) state_ = State::SwitchOnDisabled;
      break;
    case State::SwitchedOn:
      if (enable_op) {
        // The targets start from where the axis stands: a stale target must not jump it.
        target_position_ = axis_model_.state().position_counts;
        axis_model_.enable(true);
        state_ = State::OperationEnabled;
      } else if (shutdown) {
        state_ = State::ReadyToSwitchOn;
      } else if (disable_voltage || quick_stop) {
        state_ = State::SwitchOnDisabled;
      }
      break;
    case State::OperationEnabled:
      if (quick_stop) {
        axis_model_.quick_stop();
        state_ = State::QuickStopActive;
      } else if (switch_on) {
        axis_model_.enable(false);
        state_ = State::SwitchedOn;
      } else if (shutdown) {
        axis_model_.enable(false);
        state_ = State::ReadyToSwitchOn;
      } else if (disable_voltage) {
        axis_model_.enable(false);
        state_ = State::SwitchOnDisabled;
      }
      break;
    case State::QuickStopActive:
      if (disable_voltage) {
        axis_model_.enable(false);
        state_ = State::SwitchOnDisabled;
      }
      break;
  }
}

std::uint16_t Drive::statusword() const {
  std::uint16_t sw = co::cia402::statusword_of(state_) | co::cia402::k_sw_remote;
  const AxisState& a = axis_model_.state();
  if (a.internal_limit) sw |= co::cia402::k_sw_internal_limit;
  if (state_ == State::OperationEnabled && a.mode == DriveMode::Position) {
    if (std::abs(a.position_counts - target_position_) <= k_target_window_counts) {
      sw |= co::cia402::k_sw_target_reached;
    }
    if (std::fabs(a.following_error) > axis_model_.params().loops.following_error_window) {
      sw |= co::cia402::k_sw_following_error;
    }
  }
  if (a.fault == k_fault_following_error) sw |= co::cia402::k_sw_following_error;
  return sw;
}

}  // namespace tendril::sim::lingxtend
