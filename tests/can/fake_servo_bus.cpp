// The scripted drives of fake_servo_bus.hpp: SDO server, NMT, CiA 402 state machine, SYNC.
#include "fake_servo_bus.hpp"

#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::can::test {

namespace co = canopen;
using co::cia402::State;

namespace {
// True when the PDO whose communication object is `comm` was enabled by an SDO write
// (sub 1 written without bit 31) since the last communication reset.
bool pdo_enabled(const FakeDrive& d, u16 comm) {
  const auto it = d.objects.find({comm, 1});
  return it != d.objects.end() && (it->second & co::pdo::k_pdo_disabled) == 0;
}
}  // namespace

bool FakeServoBus::send(const Frame& f) {
  const usize n = attempted.size();
  attempted.push_back(f);
  if (refuse && refuse(f, n)) return false;
  sent.push_back(f);

  const co::Service s = co::service_of(f);
  if (s == co::Service::Nmt) {
    on_nmt(f);
    return true;
  }
  if (co::nmt::is_sync(f)) {
    on_sync();
    return true;
  }
  const u8 node = co::node_of(f.id);
  if (node < 1 || node > 6) return true;
  const u8 axis = static_cast<u8>(node - 1);
  FakeDrive& d = drives_[axis];
  if (d.silent) return true;
  if (s == co::Service::SdoRequest) {
    on_sdo(axis, f);
  } else if (s == co::Service::Rpdo1 && d.nmt == co::nmt::State::Operational &&
             pdo_enabled(d, 0x1400)) {
    co::pdo::Rpdo1 p{};
    if (co::pdo::decode(f, p) == Status::Ok) {
      d.rpdo1_pending = true;
      d.rx_controlword = p.controlword;
      d.rx_mode = p.mode;
      d.rx_position = p.target_position;
    }
  } else if (s == co::Service::Rpdo2 && d.nmt == co::nmt::State::Operational &&
             pdo_enabled(d, 0x1401)) {
    co::pdo::Rpdo2 p{};
    if (co::pdo::decode(f, p) == Status::Ok) {
      d.rpdo2_pending = true;
      d.rx_velocity = p.target_velocity;
      d.rx_torque = p.target_torque;
    }
  }
  return true;
}

RxStatus FakeServoBus::receive(Frame& out, Microseconds timeout) {
  if (rx_.empty()) {
    waited_us += static_cast<u64>(timeout.count());
    return RxStatus::Empty;
  }
  Item item = std::move(rx_.front());
  rx_.pop_front();
  if (item.malformed) {
    malformed_text_ = item.text;
    return RxStatus::Malformed;
  }
  out = item.frame;
  return RxStatus::Frame;
}

void FakeServoBus::on_nmt(const Frame& f) {
  co::nmt::Command cmd{};
  u8 addressed = 0;
  if (co::nmt::decode_command(f, cmd, addressed) != Status::Ok) return;
  for (u8 axis = 0; axis < 6; ++axis) {
    FakeDrive& d = drives_[axis];
    const u8 node = static_cast<u8>(axis + 1);
    if (d.silent || !co::nmt::addresses(addressed, node)) continue;
    switch (cmd) {
      case co::nmt::Command::ResetCommunication:
      case co::nmt::Command::ResetNode:
        d.objects.clear();
        d.heartbeat_ms = 0;
        d.heartbeat_running = false;
        d.nmt = co::nmt::State::PreOperational;
        push(co::nmt::heartbeat_frame(node, co::nmt::State::BootUp));
        break;
      case co::nmt::Command::Start:
        d.nmt = co::nmt::State::Operational;
        break;
      case co::nmt::Command::Stop:
        d.nmt = co::nmt::State::Stopped;
        break;
      case co::nmt::Command::EnterPreOperational:
        d.nmt = co::nmt::State::PreOperational;
        break;
    }
  }
}

void FakeServoBus::on_sdo(u8 axis, const Frame& f) {
  FakeDrive& d = drives_[axis];
  co::sdo::Request r{};
  if (co::sdo::decode_request(f, r) != Status::Ok) return;
  d.sdo.push_back(
      SdoRecord{r.kind == co::sdo::RequestKind::Upload, r.index, r.subindex, r.value, r.size});
  if (d.sdo_answers_left == 0) return;
  if (d.sdo_answers_left > 0) --d.sdo_answers_left;
  const u8 node = static_cast<u8>(axis + 1);
  const auto abort = d.aborts.find({r.index, r.subindex});
  if (abort != d.aborts.end()) {
    push(co::sdo::abort_response(node, r.index, r.subindex, abort->second));
    return;
  }
  if (r.kind == co::sdo::RequestKind::Upload) {
    u32 v = 0;
    if (r.index == 0x1000 && r.subindex == 0) {
      v = d.device_type;
    } else if (r.index == 0x1018 && r.subindex >= 1 && r.subindex <= 4) {
      const u32 ids[] = {d.vendor, d.product, d.revision, d.serial};
      v = ids[r.subindex - 1];
    } else if (r.index == 0x6041 && r.subindex == 0) {
      v = co::cia402::statusword_of(d.state);
    } else if (r.index == 0x6064 && r.subindex == 0) {
      v = static_cast<u32>(d.position);
    } else {
      push(co::sdo::abort_response(node, r.index, r.subindex,
                                   static_cast<u32>(co::sdo::Abort::NoObject)));
      return;
    }
    push(co::sdo::upload_response(node, r.index, r.subindex, v, 4));
    return;
  }
  if (r.kind == co::sdo::RequestKind::Download) {
    d.objects[{r.index, r.subindex}] = r.value;
    if (r.index == 0x1017 && r.subindex == 0) d.heartbeat_ms = static_cast<u16>(r.value);
    if (r.index == 0x6060 && r.subindex == 0) d.mode = static_cast<i8>(r.value);
    push(co::sdo::download_response(node, r.index, r.subindex));
  }
}

void FakeServoBus::apply_controlword(FakeDrive& d, u16 cw) {
  const u16 prev = d.last_controlword;
  d.last_controlword = cw;
  d.controlwords.push_back(cw);
  switch (d.state) {
    case State::Fault:
      if ((prev & 0x80) == 0 && (cw & 0x80) != 0 && !d.fault_persists) {
        d.state = State::SwitchOnDisabled;
        d.error_register = 0;
      }
      return;
    case State::FaultReactionActive:
      d.state = State::Fault;
      return;
    default:
      break;
  }
  if ((cw & 0x02) == 0) {  // disable voltage
    d.state = State::SwitchOnDisabled;
  } else if ((cw & 0x06) == 0x02) {  // quick stop
    d.state = d.state == State::OperationEnabled ? State::QuickStopActive : State::SwitchOnDisabled;
  } else if ((cw & 0x87) == 0x06) {  // shutdown
    if (d.state == State::SwitchOnDisabled || d.state == State::SwitchedOn ||
        d.state == State::OperationEnabled)
      d.state = State::ReadyToSwitchOn;
  } else if ((cw & 0x8F) == 0x07) {  // switch on / disable operation
    if (d.state == State::ReadyToSwitchOn || d.state == State::OperationEnabled)
      d.state = State::SwitchedOn;
  } else if ((cw & 0x8F) == 0x0F) {  // enable operation
    if (d.state == State::SwitchedOn) d.state = State::OperationEnabled;
  }
}

void FakeServoBus::on_sync() {
  for (u8 axis = 0; axis < 6; ++axis) {
    FakeDrive& d = drives_[axis];
    if (d.silent || d.nmt != co::nmt::State::Operational) continue;
    ++d.syncs_seen;
    if (d.state == State::QuickStopActive) d.state = State::SwitchOnDisabled;  // ramp done
    if (d.rpdo1_pending) {
      d.rpdo1_pending = false;
      d.mode = d.rx_mode;
      d.last_target_position = d.rx_position;
      apply_controlword(d, d.rx_controlword);
    }
    if (d.rpdo2_pending) {
      d.rpdo2_pending = false;
      d.last_target_velocity = d.rx_velocity;
      d.last_target_torque = d.rx_torque;
    }
    if (d.state == State::OperationEnabled) {
      if (d.mode == 8) {
        d.position = d.last_target_position;
        d.velocity = d.last_target_velocity;
      } else if (d.mode == 9) {
        d.velocity = d.last_target_velocity;
      } else if (d.mode == 10) {
        d.current = d.last_target_torque;
      }
    }
    queue_tpdos(axis);
  }
}

void FakeServoBus::queue_tpdos(u8 axis) {
  FakeDrive& d = drives_[axis];
  if (d.tpdo_silent) return;
  const u8 node = static_cast<u8>(axis + 1);
  if (pdo_enabled(d, 0x1800)) {
    Frame f = co::pdo::encode(
        node, co::pdo::Tpdo1{co::cia402::statusword_of(d.state), d.mode, d.position});
    if (d.bad_tpdo1_dlc != 0) {
      f.dlc = d.bad_tpdo1_dlc;
      d.bad_tpdo1_dlc = 0;
    }
    push(f);
  }
  if (pdo_enabled(d, 0x1801)) {
    push(co::pdo::encode(node, co::pdo::Tpdo2{d.velocity, d.current, d.error_register}));
  }
}

void FakeServoBus::advance_to(u32 now_us) {
  for (u8 axis = 0; axis < 6; ++axis) {
    FakeDrive& d = drives_[axis];
    if (d.silent || d.heartbeat_silent || d.heartbeat_ms == 0) continue;
    if (!d.heartbeat_running) {
      d.heartbeat_running = true;
      d.next_heartbeat_us = now_us;
    }
    while (static_cast<i32>(now_us - d.next_heartbeat_us) >= 0) {
      push(co::nmt::heartbeat_frame(static_cast<u8>(axis + 1), d.nmt));
      d.next_heartbeat_us += d.heartbeat_ms * 1000u;
    }
  }
}

void FakeServoBus::raise_fault(u8 axis, u16 emcy_code) {
  FakeDrive& d = drives_[axis];
  d.state = State::Fault;
  d.error_register = co::emcy::k_er_generic | co::emcy::k_er_current;
  if (emcy_code != 0) send_emcy(axis, emcy_code, d.error_register);
}

void FakeServoBus::send_emcy(u8 axis, u16 code, u8 error_register) {
  push(co::emcy::encode(static_cast<u8>(axis + 1), code, error_register));
}

void FakeServoBus::flood(u32 n, u32 id) {
  for (u32 i = 0; i < n; ++i) {
    Frame f{};
    f.id = id;
    f.dlc = 8;
    for (u8 b = 0; b < 8; ++b) f.data[b] = static_cast<u8>(i + b);
    push(f);
  }
}

}  // namespace tendril::can::test
