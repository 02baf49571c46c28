// The servo-bus master's set-up half: the configuration check against the bus's bit rate and
// bring_up() (NMT reset, boot-up wait, the SDO set-up of every drive, NMT start).
//
// bring_up() never reads a clock: it measures its waits by what it asked receive() for. An
// empty receive() counts the slice it waited; a received frame counts the time the frame took
// on the bus (bit_time.hpp, nominal), a lower bound of the time that passed. On a real bus this
// is wall time (a little less under heavy traffic), on the simulated bus simulated time, and a
// flood of frames cannot hold bring_up() forever.
//
// The six drives are configured in parallel, each on its own SDO channel with one request
// outstanding at a time (CiA 301 allows one transfer per channel).
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "servo_bus_text.hpp"
#include "tendril/can/servo_bus_master.hpp"
#include "tendril/canopen/bit_time.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/lingxtend_bus.hpp"
#include "tendril/canopen/lingxtend_setup.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/objects.hpp"
#include "tendril/canopen/sdo.hpp"

namespace tendril::can {

namespace lx = canopen::lingxtend_bus;
namespace bt = canopen::bit_time;
namespace sdo = canopen::sdo;
using detail::axis_name;

namespace {

// The CiA 402 device profile number in the low 16 bits of the device type 0x1000.
constexpr u32 k_drive_profile = 402;

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

std::string drive_text(u8 axis) {
  return format("servo %s (node %u)", axis_name(axis), static_cast<unsigned>(lx::node_id(axis)));
}

double ms(u64 us) {
  return static_cast<double>(us) / 1000.0;
}

// One SDO transfer of the bring-up.
struct Step {
  bool upload;  // read (identity) or write (set-up)
  u16 index;
  u8 subindex;
  u32 value;  // to write
  u8 size;    // bytes to write
};

// The transfers of node `node`, in order.
std::vector<Step> steps_of(u8 node, bool identity, u16 comm_loss_ms) {
  std::vector<Step> steps;
  if (identity) {
    steps.push_back(Step{true, canopen::od::k_device_type, 0, 0, 0});
    for (u8 sub = 1; sub <= 4; ++sub)
      steps.push_back(Step{true, canopen::od::k_identity, sub, 0, 0});
  }
  for (u8 i = 0; i < lx::k_setup_writes; ++i) {
    const lx::SdoWrite w = lx::setup_write(node, i, comm_loss_ms);
    steps.push_back(Step{false, w.index, w.subindex, w.value, w.size});
  }
  // Where the drive stands before the first SYNC: the first RPDO1 holds it there.
  steps.push_back(Step{true, canopen::od::k_statusword, 0, 0, 0});
  steps.push_back(Step{true, canopen::od::k_position_actual, 0, 0, 0});
  return steps;
}

std::string step_text(const Step& s) {
  if (s.upload) {
    return format("reading %s 0x%04X:%02X", canopen::od::object_name(s.index),
                  static_cast<unsigned>(s.index), static_cast<unsigned>(s.subindex));
  }
  return format("writing %s 0x%04X:%02X = 0x%0*X", canopen::od::object_name(s.index),
                static_cast<unsigned>(s.index), static_cast<unsigned>(s.subindex), 2 * s.size,
                static_cast<unsigned>(s.value));
}

// Where one drive is in its transfers.
struct Channel {
  std::vector<Step> steps;
  usize next = 0;            // the step in progress
  bool outstanding = false;  // its request went out, no answer yet
  bool trying = false;       // the step was attempted (sent or refused)
  u64 since_us = 0;          // when the step was first attempted (bring-up time)
  bool failed = false;
  MasterResult failure;
  bool done() const { return failed || next >= steps.size(); }
};

}  // namespace

MasterResult ServoBusMaster::check_config(const MasterConfig& config, u32 bitrate,
                                          const std::string& bus_name) {
  const auto period_us = config.sync_period.count();
  if (period_us < 100 || period_us > 1000000) {
    return {
        Status::InvalidArgument, k_axes,
        format("sync period %lld us is outside 100 us .. 1 s", static_cast<long long>(period_us))};
  }
  if (config.poll_slice.count() <= 0) {
    return {Status::InvalidArgument, k_axes,
            format("poll slice %lld us must be positive",
                   static_cast<long long>(config.poll_slice.count()))};
  }
  if (bitrate == 0) {
    return {Status::InvalidArgument, k_axes,
            format("%s reports a bit rate of 0: cannot time the cycle", bus_name.c_str())};
  }
  const u32 period = static_cast<u32>(period_us);
  const u32 load = bt::lingxtend::load_per_mille(lx::k_drives, period, bitrate, true);
  const u32 limit = bt::lingxtend::k_max_load_per_mille;
  const u32 cycle_bits = bt::lingxtend::cycle_bits(lx::k_drives, true);
  if (load > limit) {
    const u32 shortest = bt::lingxtend::min_sync_period_us(lx::k_drives, bitrate, limit);
    return {Status::InvalidArgument, k_axes,
            format("sync period %.3f ms (%.1f Hz) does not fit %s at %u kbit/s: a cycle is %u "
                   "frames, %u bits at worst-case bit stuffing (%.3f ms), and the heartbeats add "
                   "%u bit/s; that loads the bus to %.1f %%, above the %.0f %% limit; the "
                   "shortest sync period that fits is %.3f ms (%.1f Hz)",
                   period / 1000.0, 1e6 / period, bus_name.c_str(),
                   static_cast<unsigned>(bitrate / 1000u), 4u * lx::k_drives + 1u,
                   static_cast<unsigned>(cycle_bits), ms(bt::bits_to_us(cycle_bits, bitrate)),
                   static_cast<unsigned>(bt::lingxtend::heartbeat_bits_per_s(lx::k_drives, true)),
                   load / 10.0, limit / 10.0, shortest / 1000.0, 1e6 / shortest)};
  }
  // The master's heartbeat goes out with the first sync cycle 20 ms after the last: gaps up to
  // 20 ms + a period. The drives must hear at least two in their consumer time.
  const u32 gap_us = lx::k_master_heartbeat_ms * 1000u + period;
  if (config.comm_loss_ms != 0 && static_cast<u32>(config.comm_loss_ms) * 1000u < 2u * gap_us) {
    return {Status::InvalidArgument, k_axes,
            format("the drives' watch of the master (comm_loss_ms %u ms) is shorter than two of "
                   "its heartbeat gaps at a sync period of %.3f ms (up to %.3f ms each): make it "
                   "at least %.0f ms, or 0 to turn the watch off",
                   static_cast<unsigned>(config.comm_loss_ms), period / 1000.0, gap_us / 1000.0,
                   std::ceil(2.0 * gap_us / 1000.0))};
  }
  return {Status::Ok, k_axes,
          format("sync period %.3f ms (%.1f Hz) on %s at %u kbit/s: bus load up to %.1f %%",
                 period / 1000.0, 1e6 / period, bus_name.c_str(),
                 static_cast<unsigned>(bitrate / 1000u), load / 10.0)};
}

MasterResult ServoBusMaster::bring_up(Microseconds timeout) {
  if (!config_result_.ok()) return config_result_;
  reset_cyclic_state();
  const u64 timeout_us = static_cast<u64>(timeout.count() > 0 ? timeout.count() : 0);
  const Microseconds slice =
      config_.poll_slice < timeout && timeout.count() > 0 ? config_.poll_slice : timeout;
  u64 now_us = 0;  // bring-up time: what the waits took (see the file comment)

  // Waits for one frame, at most a slice; advances `now_us`.
  Frame f{};
  const auto wait = [&]() -> bool {
    const RxStatus rx = bus_.receive(f, slice);
    if (rx == RxStatus::Frame) {
      ++stats_.frames_received;
      const u32 us = bt::bits_to_us(bt::frame_bits(f, false), bus_.bitrate());
      now_us += us > 0 ? us : 1;
      return true;
    }
    if (rx == RxStatus::Malformed) ++stats_.malformed;  // judged in operation, not here
    now_us += static_cast<u64>(slice.count() > 0 ? slice.count() : 1);
    return false;
  };

  // 1. Every drive to a known start: communication reset, then its boot-up message. What the
  // adapter still holds from before (an earlier session's PDOs, boot-ups of drives just powered
  // on) is dropped first, so that only boot-ups after the reset count.
  for (usize n = 0; n < 4096 && bus_.receive(f, Microseconds{0}) != RxStatus::Empty; ++n) {
  }
  if (!send(canopen::nmt::command_frame(canopen::nmt::Command::ResetCommunication,
                                        canopen::nmt::k_all_nodes))) {
    return {Status::BusOverload, k_axes,
            format("%s refused the NMT reset communication command", bus_.name().c_str())};
  }
  std::array<bool, k_axes> booted{};
  usize booted_count = 0;
  while (booted_count < k_axes && now_us < timeout_us) {
    if (!wait()) continue;
    u8 node = 0;
    canopen::nmt::State state{};
    if (canopen::nmt::decode_heartbeat(f, node, state) != Status::Ok) continue;
    const u8 axis = lx::axis_of(node);
    if (axis < k_axes && state == canopen::nmt::State::BootUp && !booted[axis]) {
      booted[axis] = true;
      ++booted_count;
    }
  }
  if (booted_count < k_axes) {
    std::string missing;
    u8 first = k_axes;
    for (u8 axis = 0; axis < k_axes; ++axis) {
      if (booted[axis]) continue;
      if (first == k_axes) first = axis;
      missing += format("%snode %u (%s)", missing.empty() ? "" : ", ",
                        static_cast<unsigned>(lx::node_id(axis)), axis_name(axis));
    }
    return {Status::ServoTimeout, first,
            format("no boot-up message within %.0f ms of NMT reset communication from %s on %s "
                   "at %u kbit/s: check their power, wiring, termination, node ids and bit rate",
                   ms(timeout_us), missing.c_str(), bus_.name().c_str(),
                   static_cast<unsigned>(bus_.bitrate() / 1000u))};
  }

  // 2. The SDO transfers of every drive, in parallel.
  std::array<Channel, k_axes> channels;
  for (u8 axis = 0; axis < k_axes; ++axis) {
    channels[axis].steps =
        steps_of(lx::node_id(axis), config_.read_identity, config_.comm_loss_ms);
    identity_[axis] = DriveIdentity{};
  }
  const auto fail = [&](u8 axis, Status s, std::string why) {
    Channel& c = channels[axis];
    c.failed = true;
    c.outstanding = false;
    c.failure = {s, axis, drive_text(axis) + ": " + why};
  };
  const auto finish_step = [&](u8 axis) {
    Channel& c = channels[axis];
    c.outstanding = false;
    c.trying = false;
    ++c.next;
  };
  const auto all_done = [&]() {
    for (const Channel& c : channels)
      if (!c.done()) return false;
    return true;
  };

  while (!all_done()) {
    for (u8 axis = 0; axis < k_axes; ++axis) {
      Channel& c = channels[axis];
      if (c.done() || c.outstanding) continue;
      const Step& s = c.steps[c.next];
      const u8 node = lx::node_id(axis);
      const Frame req = s.upload
                            ? sdo::upload_request(node, s.index, s.subindex)
                            : sdo::download_request(node, s.index, s.subindex, s.value, s.size);
      if (!c.trying) {
        c.trying = true;
        c.since_us = now_us;
      }
      c.outstanding = send(req);  // refused: tried again after the next wait
    }

    if (wait() && canopen::service_of(f) == canopen::Service::SdoResponse) {
      const u8 axis = lx::axis_of(canopen::node_of(f.id));
      if (axis < k_axes && channels[axis].outstanding) {
        Channel& c = channels[axis];
        const Step& s = c.steps[c.next];
        sdo::Response r{};
        if (sdo::decode_response(f, r) != Status::Ok) {
          fail(axis, Status::MalformedFrame,
               step_text(s) + format(": the answer is not an expedited SDO response (%u bytes, "
                                     "command 0x%02X)",
                                     static_cast<unsigned>(f.dlc),
                                     static_cast<unsigned>(f.dlc > 0 ? f.data[0] : 0)));
        } else if (r.index != s.index || r.subindex != s.subindex) {
          fail(axis, Status::MalformedFrame,
               step_text(s) + format(": the answer is for 0x%04X:%02X",
                                     static_cast<unsigned>(r.index),
                                     static_cast<unsigned>(r.subindex)));
        } else if (r.kind == sdo::ResponseKind::Abort) {
          if (s.upload && s.index == canopen::od::k_identity && s.subindex >= 2) {
            finish_step(axis);  // product, revision and serial are optional (CiA 301)
          } else {
            fail(axis, Status::ServoFault,
                 step_text(s) + format(" was refused with SDO abort 0x%08X: %s",
                                       static_cast<unsigned>(r.value), sdo::abort_text(r.value)));
          }
        } else if ((r.kind == sdo::ResponseKind::Uploaded) != s.upload) {
          fail(axis, Status::MalformedFrame,
               step_text(s) + (s.upload ? ": answered as a write" : ": answered as a read"));
        } else if (s.upload && s.index == canopen::od::k_device_type &&
                   (r.value & 0xFFFFu) != k_drive_profile) {
          fail(axis, Status::ServoFault,
               format("device type 0x%08X (profile %u): not a CiA 402 drive; is the node id "
                      "right?",
                      static_cast<unsigned>(r.value), static_cast<unsigned>(r.value & 0xFFFFu)));
        } else {
          if (s.upload && s.index == canopen::od::k_statusword) {
            drives_[axis].tpdo1.statusword = static_cast<u16>(r.value);
            drives_[axis].state_known = true;
          } else if (s.upload && s.index == canopen::od::k_position_actual) {
            drives_[axis].tpdo1.position_actual = static_cast<i32>(r.value);
          } else if (s.upload) {
            DriveIdentity& id = identity_[axis];
            id.read = true;
            if (s.index == canopen::od::k_device_type) id.device_type = r.value;
            if (s.index == canopen::od::k_identity && s.subindex == 1) id.vendor = r.value;
            if (s.index == canopen::od::k_identity && s.subindex == 2) id.product = r.value;
            if (s.index == canopen::od::k_identity && s.subindex == 3) id.revision = r.value;
            if (s.index == canopen::od::k_identity && s.subindex == 4) id.serial = r.value;
          }
          finish_step(axis);
        }
      }
    }

    for (u8 axis = 0; axis < k_axes; ++axis) {
      Channel& c = channels[axis];
      if (c.done() || !c.trying || now_us - c.since_us <= timeout_us) continue;
      const Step& s = c.steps[c.next];
      fail(axis, Status::ServoTimeout,
           step_text(s) + format(": %s within %.0f ms (step %u of %u)",
                                 c.outstanding ? "no answer" : "the bus refused the request",
                                 ms(timeout_us), static_cast<unsigned>(c.next + 1),
                                 static_cast<unsigned>(c.steps.size())));
    }
  }

  MasterResult result;
  for (const Channel& c : channels) {
    if (!c.failed) continue;
    if (result.ok()) {
      result = c.failure;
    } else {
      result.message += "; " + c.failure.message;
    }
  }
  if (!result.ok()) return result;

  // 3. Every drive operational: PDOs flow from the first SYNC on.
  if (!send(canopen::nmt::command_frame(canopen::nmt::Command::Start, canopen::nmt::k_all_nodes))) {
    return {Status::BusOverload, k_axes,
            format("%s refused the NMT start command", bus_.name().c_str())};
  }
  started_ = true;
  late_refusals_ = bus_.refused_after_send();  // bring-up's own would have failed a transfer
  const usize writes = channels[0].steps.size();
  return {Status::Ok, k_axes,
          format("%u drives configured on %s (%u SDO transfers each, %.1f ms) and started; %s",
                 static_cast<unsigned>(k_axes), bus_.name().c_str(), static_cast<unsigned>(writes),
                 ms(now_us), config_result_.message.c_str())};
}

}  // namespace tendril::can
