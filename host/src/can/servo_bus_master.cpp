// The cyclic half of the servo-bus master: enable, write, read and quick stop (bring-up and the
// configuration check are in servo_bus_bring_up.cpp, decoding what arrives in
// servo_bus_receive.cpp).
//
// Every frame drained goes through process(), which keeps the latest feedback of each drive
// and latches the first fault; read() hands that fault over and clears it. Silence is judged at
// the syncs: once the next SYNC is due, the first read() or write() drains the bus and counts, per
// drive, whether a TPDO1 arrived since the previous SYNC. Messages are formatted into fixed
// buffers: nothing on this path allocates.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "servo_bus_text.hpp"
#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/bit_time.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/lingxtend_units.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/pdo.hpp"

namespace tendril::can {

namespace lx = canopen::lingxtend_bus;
namespace cia = canopen::cia402;
namespace bt = canopen::bit_time;
namespace pdo = canopen::pdo;
using controller::BusReport;
using detail::axis_name;

namespace {

// Fault-reset attempts (controlword 0x0000 for a sync, then 0x0080 for two) per enable(true).
constexpr u8 k_fault_reset_attempts = 3;
constexpr u8 k_syncs_per_reset = 3;

const char* nonfinite_text(double v) {
  return std::isnan(v) ? "NaN" : v > 0 ? "+inf" : "-inf";
}

}  // namespace

ServoBusMaster::ServoBusMaster(Bus& bus, const MasterConfig& config)
    : bus_(bus),
      config_(config),
      config_result_(check_config(config, bus.bitrate(), bus.name())),
      late_refusals_(bus.refused_after_send()) {}

void ServoBusMaster::reset_cyclic_state() {
  for (Drive& d : drives_) d = Drive{};
  armed_ = false;
  quick_stopped_ = false;
  enable_requested_ = false;
  started_ = false;
  sync_sent_ = false;
  sync_judged_ = true;
  window_frames_ = 0;
  window_foreign_ = 0;
  window_syncs_ = 0;
  window_bits_ = 0;
  window_overload_ = false;
  pending_ = BusReport{Status::Ok, k_axes, 0};
  pending_message_[0] = '\0';
}

void ServoBusMaster::arm(u32 now_us) {
  if (armed_) return;
  armed_ = true;
  for (Drive& d : drives_) d.heartbeat_us = now_us;
  last_sync_us_ = now_us;
  next_sync_us_ = now_us;
  next_heartbeat_us_ = now_us;
  last_write_us_ = now_us;
  write_interval_us_ = 0;
  window_start_us_ = now_us;
  // What queued up between bring-up and this first call (heartbeats, for as long as the
  // program took) has no time base to be judged by: the frame count starts at the first SYNC.
  window_frames_ = 0;
  window_foreign_ = 0;
  window_overload_ = true;
}

bool ServoBusMaster::send(const Frame& f) {
  if (!bus_.send(f)) {
    ++stats_.sends_refused;
    return false;
  }
  ++stats_.frames_sent;
  window_bits_ += bt::frame_bits(f, true);
  return true;
}

void ServoBusMaster::latch(Status s, u8 axis, u16 code, const char* fmt, ...) {
  if (pending_.status != Status::Ok) return;
  pending_ = BusReport{s, axis, code};
  int n = 0;
  if (axis < k_axes) {
    n = std::snprintf(pending_message_.data(), pending_message_.size(),
                      "servo %s (node %u): ", axis_name(axis),
                      static_cast<unsigned>(lx::node_id(axis)));
    if (n < 0) n = 0;
  }
  std::va_list args;
  va_start(args, fmt);
  std::vsnprintf(pending_message_.data() + n, pending_message_.size() - static_cast<usize>(n), fmt,
                 args);
  va_end(args);
}

// ---- Reading (the frames themselves are decoded in servo_bus_receive.cpp) --------------------
BusReport ServoBusMaster::read(Feedback (&fb)[k_axes], u32 now_us) {
  if (!config_result_.ok()) {
    for (Feedback& f : fb) f = Feedback{};
    std::snprintf(reported_message_.data(), reported_message_.size(), "%s",
                  config_result_.message.c_str());
    return BusReport{Status::BusOverload, k_axes, 0};
  }
  arm(now_us);
  drain(now_us);
  check_heartbeats(now_us);
  // The last SYNC's answers are judged once the next is due: here, when the loop reads before
  // it writes (the fault is then reported a cycle sooner), else by write().
  if (sync_due(now_us)) account_misses();
  for (u8 axis = 0; axis < k_axes; ++axis) {
    const Drive& d = drives_[axis];
    Feedback& f = fb[axis];
    f.present = d.seen_tpdo1 && d.misses == 0 && !d.pdo_lost && !d.heartbeat_lost;
    // Enabled as asked: by a statusword that answers the request, not one from before it.
    f.enabled = f.present &&
                cia::decode_state(d.tpdo1.statusword) == cia::State::OperationEnabled &&
                (!d.want_on || d.reached_enabled);
    f.fault = cia::has_fault(d.tpdo1.statusword) || d.tpdo2.error_register != 0;
    f.error_code = d.emcy_code;
    f.position = lx::from_counts<double>(axis, d.tpdo1.position_actual);
    f.velocity = lx::from_counts<double>(axis, d.tpdo2.velocity_actual);
    f.current_a = lx::current_from_per_mille<double>(d.tpdo2.current_actual);
  }
  const BusReport report = pending_;
  if (report.status != Status::Ok) reported_message_ = pending_message_;
  pending_ = BusReport{Status::Ok, k_axes, 0};
  pending_message_[0] = '\0';
  return report;
}

// ---- Sending ---------------------------------------------------------------------------------

void ServoBusMaster::enable(bool on, u32 now_us) {
  arm(now_us);
  // Only a new request acts: enable(true) after enable(false), after a quick stop, or the
  // first. A caller repeating enable(true) every cycle neither restarts the fault resets nor
  // re-enables a drive that dropped out on its own.
  const bool fresh = on != enable_requested_ || (on && quick_stopped_);
  enable_requested_ = on;
  if (on) quick_stopped_ = false;
  if (!fresh) return;
  for (Drive& d : drives_) {
    d.want_on = on;
    d.reached_enabled = false;
    d.fault_syncs = 0;
    // Its controlword goes out with the next SYNC, acts at the one after and shows in the TPDO
    // answering that; one more for a TPDO that arrives late.
    d.confirm_sync = stats_.syncs + 3;
  }
}

u16 ServoBusMaster::next_controlword(Drive& d) {
  if (quick_stopped_) return cia::controlword(cia::Command::QuickStop);
  // Its state from the last TPDO1, or from bring-up's read before the first one.
  const cia::State state = (d.seen_tpdo1 || d.state_known) && !d.pdo_lost
                               ? cia::decode_state(d.tpdo1.statusword)
                               : cia::State::Unknown;
  if (state != cia::State::Fault) d.fault_syncs = 0;
  if (!d.want_on) return cia::controlword(cia::next_toward_switched_on(state));
  if (state == cia::State::Fault) {
    // A rising edge of bit 7: one sync with the bit clear, then two with it set, since a
    // controlword sent after SYNC n acts at SYNC n + 1 and shows in the TPDO read before
    // SYNC n + 2; a few tries.
    if (d.fault_syncs >= k_syncs_per_reset * k_fault_reset_attempts) {
      d.want_on = false;
      const u8 axis = static_cast<u8>(&d - drives_.data());
      latch(Status::ServoFault, axis, d.emcy_code,
            "still in fault after %u fault resets (statusword 0x%04X, last EMCY 0x%04X %s)",
            static_cast<unsigned>(k_fault_reset_attempts),
            static_cast<unsigned>(d.tpdo1.statusword), static_cast<unsigned>(d.emcy_code),
            canopen::emcy::code_text(d.emcy_code));
      return cia::controlword(cia::Command::DisableVoltage);
    }
    const bool set = (d.fault_syncs % k_syncs_per_reset) != 0;
    ++d.fault_syncs;
    return set ? cia::controlword(cia::Command::FaultReset)
               : cia::controlword(cia::Command::DisableVoltage);
  }
  return cia::controlword(cia::next_toward_enabled(state));
}

void ServoBusMaster::write(const Command (&cmd)[k_axes], u32 now_us) {
  if (!config_result_.ok()) return;
  arm(now_us);
  for (u8 axis = 0; axis < k_axes; ++axis) {
    const Command& c = cmd[axis];
    const char* bad = !std::isfinite(c.position)   ? "position"
                      : !std::isfinite(c.velocity) ? "velocity"
                      : !std::isfinite(c.effort)   ? "effort"
                                                   : nullptr;
    const double value = !std::isfinite(c.position)   ? c.position
                         : !std::isfinite(c.velocity) ? c.velocity
                                                      : c.effort;
    const u8 mode = static_cast<u8>(c.mode);
    if (bad == nullptr && mode <= static_cast<u8>(controller::ServoMode::Torque)) continue;
    // The refusal is the fault to report (latched before the quick stop, whose own refused
    // frames would otherwise be the first).
    if (bad != nullptr) {
      latch(Status::InvalidArgument, axis, 0,
            "%s setpoint is %s: refused, nothing sent; every drive quick-stopped", bad,
            nonfinite_text(value));
    } else {
      latch(Status::InvalidArgument, axis, 0,
            "servo mode %u is not position (0), velocity (1) or torque (2): refused, nothing "
            "sent; every drive quick-stopped",
            static_cast<unsigned>(mode));
    }
    quick_stop(now_us);
    return;
  }
  for (u8 axis = 0; axis < k_axes; ++axis) {
    const Command& c = cmd[axis];
    Drive& d = drives_[axis];
    d.have_setpoint = true;
    d.mode = static_cast<i8>(lx::mode_of(c.mode));
    d.target_position = lx::to_counts<double>(axis, c.position);
    d.target_velocity = lx::to_counts<double>(axis, c.velocity);
    d.target_torque = lx::to_torque_per_mille<double>(axis, c.effort);
  }
  write_interval_us_ = now_us - last_write_us_;
  last_write_us_ = now_us;
  if (!sync_due(now_us)) return;
  drain(now_us);
  check_heartbeats(now_us);
  account_misses();
  send_cycle(now_us);
}

bool ServoBusMaster::sync_due(u32 now_us) const {
  if (!sync_sent_) return true;
  // Due a little early, so that a loop running at the sync rate with some jitter sends every
  // time: by up to half the time between write() calls, and at most half a period (the
  // schedule stays anchored at the first SYNC, so a loop's jitter of up to a quarter period
  // either way is absorbed). A loop much faster than the syncs then sends them on time.
  const u32 half_period_us = static_cast<u32>(config_.sync_period.count() / 2);
  const u32 half_us = write_interval_us_ / 2;
  const i32 early_us = static_cast<i32>(half_us < half_period_us ? half_us : half_period_us);
  return static_cast<i32>(now_us - next_sync_us_) >= -early_us;
}

void ServoBusMaster::account_misses() {
  if (!sync_sent_ || sync_judged_) return;
  sync_judged_ = true;
  const double period_ms = static_cast<double>(config_.sync_period.count()) / 1000.0;
  for (u8 axis = 0; axis < k_axes; ++axis) {
    Drive& d = drives_[axis];
    if (d.tpdo1_since_sync) continue;
    if (d.misses < 255) ++d.misses;
    if (d.misses >= lx::k_pdo_misses && !d.pdo_lost) {
      d.pdo_lost = true;
      d.want_on = false;  // when it answers again it stays off until the next enable(true)
      d.reached_enabled = false;
      latch(Status::ServoTimeout, axis, 0, "no TPDO1 for %u sync periods (%.0f ms)",
            static_cast<unsigned>(d.misses), d.misses * period_ms);
    }
  }
}

void ServoBusMaster::close_window(u32 now_us) {
  const u32 elapsed_us = now_us - window_start_us_;
  if (sync_sent_ && elapsed_us > 0) {
    const u64 capacity_bits = static_cast<u64>(elapsed_us) * bus_.bitrate() / 1000000u;
    const u32 load =
        capacity_bits == 0 ? 0 : static_cast<u32>(window_bits_ * 1000u / capacity_bits);
    stats_.bus_load_per_mille = load;
    if (load > stats_.max_bus_load_per_mille) stats_.max_bus_load_per_mille = load;
  }
  window_frames_ = 0;
  window_foreign_ = 0;
  window_syncs_ = 0;
  window_bits_ = 0;
  window_overload_ = false;
  window_start_us_ = now_us;
}

void ServoBusMaster::send_cycle(u32 now_us) {
  close_window(now_us);
  u32 refused = 0;
  u32 first_refused_id = 0;
  // SYNC first, then the RPDOs, which the drives apply at the next SYNC (CiA 301's synchronous
  // window). Sent the other way round, an adapter that arbitrates its queue by identifier would
  // put the SYNC (0x080) ahead of all but the first RPDO, and one drive would act a period
  // before the others.
  const Frame sync = canopen::nmt::sync_frame();
  if (!send(sync) && refused++ == 0) first_refused_id = sync.id;
  ++stats_.syncs;
  ++window_syncs_;
  const u32 period_us = static_cast<u32>(config_.sync_period.count());
  next_sync_us_ += period_us;
  if (!sync_sent_ || static_cast<i32>(now_us - next_sync_us_) >= static_cast<i32>(period_us)) {
    // The first SYNC, or the loop paused and fell behind: the schedule starts from this one.
    next_sync_us_ = now_us + period_us;
  }
  sync_sent_ = true;
  sync_judged_ = false;
  last_sync_us_ = now_us;
  for (Drive& d : drives_) d.tpdo1_since_sync = false;

  for (u8 axis = 0; axis < k_axes; ++axis) {
    Drive& d = drives_[axis];
    const u16 cw = next_controlword(d);
    d.last_controlword = cw;
    // Until a drive reports operation enabled it is told to hold where it is, so enabling it
    // never makes it jump to a setpoint computed while it was off.
    const bool enabled = d.seen_tpdo1 && !d.pdo_lost &&
                         cia::decode_state(d.tpdo1.statusword) == cia::State::OperationEnabled;
    const bool hold = quick_stopped_ || !d.have_setpoint || !enabled;
    const pdo::Rpdo1 r1{cw, d.mode, hold ? d.tpdo1.position_actual : d.target_position};
    const pdo::Rpdo2 r2{hold ? 0 : d.target_velocity, static_cast<i16>(hold ? 0 : d.target_torque)};
    const u8 node = lx::node_id(axis);
    const Frame f1 = pdo::encode(node, r1);
    const Frame f2 = pdo::encode(node, r2);
    if (!send(f1) && refused++ == 0) first_refused_id = f1.id;
    if (!send(f2) && refused++ == 0) first_refused_id = f2.id;
  }
  // The master's heartbeat, which the drives watch (MasterConfig::comm_loss_ms).
  u32 frames = 2u * k_axes + 1u;
  if (static_cast<i32>(now_us - next_heartbeat_us_) >= 0) {
    const Frame hb =
        canopen::nmt::heartbeat_frame(lx::k_master_node, canopen::nmt::State::Operational);
    ++frames;
    if (!send(hb) && refused++ == 0) first_refused_id = hb.id;
    next_heartbeat_us_ += lx::k_master_heartbeat_ms * 1000u;
    if (static_cast<i32>(now_us - next_heartbeat_us_) >= 0) {
      next_heartbeat_us_ = now_us + lx::k_master_heartbeat_ms * 1000u;
    }
  }
  if (refused > 0) {
    latch(Status::BusOverload, k_axes, 0,
          "%s refused %u of %u frames of sync %llu (first 0x%03X): transmit queue full or bus "
          "off",
          bus_.name().c_str(), static_cast<unsigned>(refused), static_cast<unsigned>(frames),
          static_cast<unsigned long long>(stats_.syncs), static_cast<unsigned>(first_refused_id));
  }
}

void ServoBusMaster::quick_stop(u32 now_us) {
  arm(now_us);
  // Held already: every sync carries it. A controller calling this every cycle of a 1 kHz loop
  // must not flood the bus, so the burst is repeated at most once per sync period.
  const u32 period_us = static_cast<u32>(config_.sync_period.count());
  if (quick_stopped_ && now_us - last_quick_stop_us_ < period_us) return;
  quick_stopped_ = true;
  last_quick_stop_us_ = now_us;
  u32 refused = 0;
  for (u8 axis = 0; axis < k_axes; ++axis) {
    Drive& d = drives_[axis];
    d.want_on = false;
    d.reached_enabled = false;
    d.last_controlword = cia::controlword(cia::Command::QuickStop);
    const pdo::Rpdo1 r1{d.last_controlword, d.mode, d.tpdo1.position_actual};
    if (!send(pdo::encode(lx::node_id(axis), r1))) ++refused;
  }
  if (send(canopen::nmt::sync_frame())) {
    ++stats_.syncs;
    ++window_syncs_;
  } else {
    ++refused;
  }
  if (refused > 0) {
    latch(Status::BusOverload, k_axes, 0,
          "quick stop: %s refused %u of %u frames (each one was tried)", bus_.name().c_str(),
          static_cast<unsigned>(refused), k_axes + 1u);
  }
}

}  // namespace tendril::can
