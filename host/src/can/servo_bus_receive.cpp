// The receiving side of the servo-bus master: every frame drained from the bus is decoded here,
// the latest feedback of each drive kept, and the first fault latched for read().
//
// What counts as a fault: a TPDO, EMCY or heartbeat of one of the six drives that does not
// decode (MalformedFrame, that drive); input the transport could not make a frame of
// (MalformedFrame, the bus); more frames since the last SYNC than the layout lets the drives
// send, more than two frames no drive of the layout sends, or frames the adapter refused after
// send() accepted them (BusOverload); an EMCY, the
// statusword's fault bit or a nonzero error register, each on its rising edge (ServoFault with the
// EMCY code); a drive leaving operation enabled or NMT operational on its own, or restarting
// (ServoFault); a heartbeat silent for k_heartbeat_misses periods (ServoTimeout). Frames of other
// nodes are not decoded.
#include <cstdio>
#include <cstring>

#include "servo_bus_text.hpp"
#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/bit_time.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/pdo.hpp"

namespace tendril::can {

namespace lx = canopen::lingxtend_bus;
namespace cia = canopen::cia402;
namespace bt = canopen::bit_time;
namespace pdo = canopen::pdo;

namespace {

// Most frames one read() or write() takes from the transport; more waiting is a storm.
constexpr u32 k_max_drain = 512;

// Frames the drives can send in a window since the last scheduled SYNC that saw `syncs` SYNCs
// and lasted `elapsed_us`: a TPDO1 and a TPDO2 per drive per sync, plus one late cycle; one
// heartbeat per drive per heartbeat period begun; one EMCY and one SDO answer per drive.
constexpr u32 frame_allowance(u32 syncs, u32 elapsed_us) {
  return 2u * lx::k_drives * (syncs + 1u) +
         lx::k_drives * (1u + elapsed_us / (lx::k_heartbeat_ms * 1000u)) + 2u * lx::k_drives;
}

// Frames from outside the layout tolerated per window (a stray frame of a service tool, say).
constexpr u32 k_foreign_allowance = 2;

// True for a frame one of the six drives sends in the layout: its TPDO1, TPDO2, EMCY, heartbeat
// or SDO answer.
bool from_layout(const Frame& f) {
  if (f.extended || lx::axis_of(canopen::node_of(f.id)) >= lx::k_drives) return false;
  const canopen::Service s = canopen::service_of(f);
  return s == canopen::Service::Tpdo1 || s == canopen::Service::Tpdo2 ||
         s == canopen::Service::Emcy || s == canopen::Service::Heartbeat ||
         s == canopen::Service::SdoResponse;
}

}  // namespace

void ServoBusMaster::check_late_refusals() {
  const std::uint64_t late = bus_.refused_after_send();
  if (late <= late_refusals_) return;
  const std::uint64_t added = late - late_refusals_;
  late_refusals_ = late;
  stats_.sends_refused += added;
  latch(Status::BusOverload, k_axes, 0,
        "%s refused %llu frame%s after accepting %s: transmit queue full or bus off",
        bus_.name().c_str(), static_cast<unsigned long long>(added), added == 1 ? "" : "s",
        added == 1 ? "it" : "them");
}

void ServoBusMaster::drain(u32 now_us) {
  Frame f{};
  for (u32 n = 0; n < k_max_drain; ++n) {
    const RxStatus rx = bus_.receive(f, Microseconds{0});
    if (rx == RxStatus::Empty) {
      check_late_refusals();
      return;
    }
    if (rx == RxStatus::Malformed) {
      ++stats_.malformed;
      latch(Status::MalformedFrame, k_axes, 0, "%s: received input that is not a CAN frame: %.80s",
            bus_.name().c_str(), bus_.malformed_text().c_str());
      continue;
    }
    ++stats_.frames_received;
    ++window_frames_;
    window_bits_ += bt::frame_bits(f, true);
    const u32 allowed = frame_allowance(window_syncs_, now_us - window_start_us_);
    if (window_frames_ > allowed && !window_overload_) {
      window_overload_ = true;
      latch(Status::BusOverload, k_axes, 0,
            "%s: %u frames received in %.1f ms since the last SYNC, more than the %u six drives "
            "can send (last one 0x%03X): a frame storm or a foreign node",
            bus_.name().c_str(), static_cast<unsigned>(window_frames_),
            (now_us - window_start_us_) / 1000.0, static_cast<unsigned>(allowed),
            static_cast<unsigned>(f.id));
    }
    if (!from_layout(f) && ++window_foreign_ > k_foreign_allowance && !window_overload_) {
      window_overload_ = true;
      latch(Status::BusOverload, k_axes, 0,
            "%s: %u frames in %.1f ms since the last SYNC that none of the six drives sends "
            "(last one 0x%03X%s): a foreign node or a babbling device on the bus",
            bus_.name().c_str(), static_cast<unsigned>(window_foreign_),
            (now_us - window_start_us_) / 1000.0, static_cast<unsigned>(f.id),
            f.extended ? ", extended" : "");
    }
    process(f, now_us);
  }
  check_late_refusals();
  if (!window_overload_) {
    window_overload_ = true;
    latch(Status::BusOverload, k_axes, 0,
          "%s: still receiving after %u frames in one cycle: a frame storm", bus_.name().c_str(),
          static_cast<unsigned>(k_max_drain));
  }
}

void ServoBusMaster::note_latency(u32 now_us) {
  if (!sync_sent_) return;
  const u32 latency = now_us - last_sync_us_;
  if (latency > stats_.max_latency_us) stats_.max_latency_us = latency;
}

void ServoBusMaster::process(const Frame& f, u32 now_us) {
  if (f.extended) return;  // not CANopen
  const canopen::Service service = canopen::service_of(f);
  const u8 axis = lx::axis_of(canopen::node_of(f.id));
  if (axis >= k_axes) return;  // another node's traffic (or NMT, SYNC): not ours to judge
  Drive& d = drives_[axis];

  switch (service) {
    case canopen::Service::Tpdo1: {
      pdo::Tpdo1 p{};
      if (pdo::decode(f, p) != Status::Ok) {
        latch(Status::MalformedFrame, axis, 0, "TPDO1 0x%03X with %u data bytes%s, expected %u",
              static_cast<unsigned>(f.id), static_cast<unsigned>(f.dlc), f.rtr ? " (remote)" : "",
              static_cast<unsigned>(pdo::k_tpdo1_dlc));
        return;
      }
      on_tpdo1(axis, p, now_us);
      return;
    }
    case canopen::Service::Tpdo2: {
      pdo::Tpdo2 p{};
      if (pdo::decode(f, p) != Status::Ok) {
        latch(Status::MalformedFrame, axis, 0, "TPDO2 0x%03X with %u data bytes%s, expected %u",
              static_cast<unsigned>(f.id), static_cast<unsigned>(f.dlc), f.rtr ? " (remote)" : "",
              static_cast<unsigned>(pdo::k_tpdo2_dlc));
        return;
      }
      on_tpdo2(axis, p, now_us);
      return;
    }
    case canopen::Service::Emcy: {
      canopen::emcy::Message m{};
      if (canopen::emcy::decode(f, m) != Status::Ok) {
        latch(Status::MalformedFrame, axis, 0, "EMCY 0x%03X with %u data bytes, expected 8",
              static_cast<unsigned>(f.id), static_cast<unsigned>(f.dlc));
        return;
      }
      if (canopen::emcy::is_reset(m)) {
        d.emcy_code = 0;
        return;
      }
      d.emcy_code = m.error_code;
      // One report per fault: an EMCY that follows the fault bit's report fills in its code
      // (while it is still pending) or is reported once with it; the fault bit that follows an
      // EMCY is not reported again.
      if (d.fault_active && d.reported_code == m.error_code) return;
      d.fault_active = true;
      d.reported_code = m.error_code;
      if (pending_.status == Status::ServoFault && pending_.axis == axis &&
          pending_.error_code == 0) {
        pending_.error_code = m.error_code;
        const usize used = std::strlen(pending_message_.data());
        std::snprintf(pending_message_.data() + used, pending_message_.size() - used,
                      "; EMCY 0x%04X %s", static_cast<unsigned>(m.error_code),
                      canopen::emcy::code_text(m.error_code));
        return;
      }
      latch(Status::ServoFault, axis, m.error_code, "EMCY 0x%04X %s (error register 0x%02X)",
            static_cast<unsigned>(m.error_code), canopen::emcy::code_text(m.error_code),
            static_cast<unsigned>(m.error_register));
      return;
    }
    case canopen::Service::Heartbeat: {
      u8 node = 0;
      canopen::nmt::State state{};
      if (canopen::nmt::decode_heartbeat(f, node, state) != Status::Ok) {
        latch(Status::MalformedFrame, axis, 0,
              "heartbeat 0x%03X with %u data bytes (first 0x%02X), expected 1 byte with an NMT "
              "state",
              static_cast<unsigned>(f.id), static_cast<unsigned>(f.dlc),
              static_cast<unsigned>(f.dlc > 0 ? f.data[0] : 0));
        return;
      }
      d.heartbeat_us = now_us;
      d.heartbeat_lost = false;
      if (!started_) return;
      if (state == canopen::nmt::State::Operational) {
        d.operational = true;
      } else if (state == canopen::nmt::State::BootUp && d.operational) {
        // Before its first operational heartbeat a boot-up is a late copy from bring-up
        // (heartbeats have the lowest priority and wait out the SDO traffic); a drive that
        // really restarts then answers no SYNC and is reported silent.
        d.operational = false;
        latch(Status::ServoFault, axis, 0,
              "restarted (boot-up message): its set-up is lost, bring the bus up again");
      } else if (d.operational) {
        d.operational = false;
        latch(Status::ServoFault, axis, 0, "left operational: its heartbeat says %s",
              canopen::nmt::state_name(state));
      }
      return;
    }
    default:
      return;  // SDO answers outside bring-up, and frames a master sends: nothing to do
  }
}

void ServoBusMaster::on_tpdo1(u8 axis, const pdo::Tpdo1& p, u32 now_us) {
  Drive& d = drives_[axis];
  d.tpdo1 = p;
  d.seen_tpdo1 = true;
  d.tpdo1_since_sync = true;
  d.misses = 0;
  d.pdo_lost = false;
  note_latency(now_us);

  const cia::State state = cia::decode_state(p.statusword);
  const bool fault = cia::has_fault(p.statusword) || d.tpdo2.error_register != 0;
  if (fault && !d.fault_active) {
    d.reported_code = d.emcy_code;
    if (d.emcy_code != 0) {
      latch(Status::ServoFault, axis, d.emcy_code, "fault (statusword 0x%04X, %s); EMCY 0x%04X %s",
            static_cast<unsigned>(p.statusword), cia::state_name(state),
            static_cast<unsigned>(d.emcy_code), canopen::emcy::code_text(d.emcy_code));
    } else {
      latch(Status::ServoFault, axis, 0, "fault (statusword 0x%04X, %s)",
            static_cast<unsigned>(p.statusword), cia::state_name(state));
    }
  }
  d.fault_active = fault;

  if (state == cia::State::OperationEnabled) {
    if (d.want_on && stats_.syncs >= d.confirm_sync) d.reached_enabled = true;
  } else if (d.want_on && d.reached_enabled && !quick_stopped_) {
    // It dropped out on its own: never re-enabled behind the controller's back.
    d.want_on = false;
    d.reached_enabled = false;
    if (!cia::has_fault(p.statusword)) {
      latch(Status::ServoFault, axis, d.emcy_code,
            "left operation enabled by itself (now %s, statusword 0x%04X): kept off until the "
            "next enable",
            cia::state_name(state), static_cast<unsigned>(p.statusword));
    }
  }
}

void ServoBusMaster::on_tpdo2(u8 axis, const pdo::Tpdo2& p, u32 now_us) {
  Drive& d = drives_[axis];
  d.tpdo2 = p;
  note_latency(now_us);
  const bool fault = cia::has_fault(d.tpdo1.statusword) || p.error_register != 0;
  if (fault && !d.fault_active) {
    d.reported_code = d.emcy_code;
    latch(Status::ServoFault, axis, d.emcy_code, "error register 0x%02X%s%s",
          static_cast<unsigned>(p.error_register), d.emcy_code != 0 ? "; last EMCY " : "",
          d.emcy_code != 0 ? canopen::emcy::code_text(d.emcy_code) : "");
  }
  d.fault_active = fault;
}

void ServoBusMaster::check_heartbeats(u32 now_us) {
  if (!config_.monitor_heartbeat) return;
  constexpr u32 limit_us = static_cast<u32>(lx::k_heartbeat_misses) * lx::k_heartbeat_ms * 1000u;
  for (u8 axis = 0; axis < k_axes; ++axis) {
    Drive& d = drives_[axis];
    const u32 silent_us = now_us - d.heartbeat_us;
    if (d.heartbeat_lost || silent_us <= limit_us) continue;
    d.heartbeat_lost = true;
    d.want_on = false;  // kept off when it returns, until the next enable(true)
    d.reached_enabled = false;
    latch(Status::ServoTimeout, axis, 0, "no heartbeat for %.1f ms (limit %u periods of %u ms)",
          silent_us / 1000.0, static_cast<unsigned>(lx::k_heartbeat_misses),
          static_cast<unsigned>(lx::k_heartbeat_ms));
  }
}

}  // namespace tendril::can
