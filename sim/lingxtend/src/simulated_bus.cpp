// The simulated CAN wire: arbitration by identifier, frame times at the bit rate, the master's
// queues, the drives run in step with the wire, fault injection (simulated_bus.hpp).
#include "tendril/sim/lingxtend/simulated_bus.hpp"

#include <algorithm>
#include <stdexcept>

#include "tendril/canopen/bit_time.hpp"

namespace tendril::sim::lingxtend {
namespace {

constexpr int k_master = -1;
constexpr int k_foreign = -2;

// Appends the low `n` bits of `v`, most significant first.
void push_bits(std::vector<bool>& bits, std::uint32_t v, int n) {
  for (int i = n - 1; i >= 0; --i) bits.push_back(((v >> i) & 1u) != 0);
}

}  // namespace

std::uint32_t stuffed_frame_bits(const canopen::Frame& f) {
  // The stuffed span: SOF through the CRC sequence.
  std::vector<bool> bits;
  bits.reserve(160);
  bits.push_back(false);  // SOF
  if (f.extended) {
    push_bits(bits, f.id >> 18, 11);
    bits.push_back(true);  // SRR
    bits.push_back(true);  // IDE
    push_bits(bits, f.id & 0x3FFFF, 18);
    bits.push_back(f.rtr);
    bits.push_back(false);  // r1
    bits.push_back(false);  // r0
  } else {
    push_bits(bits, f.id, 11);
    bits.push_back(f.rtr);
    bits.push_back(false);  // IDE
    bits.push_back(false);  // r0
  }
  push_bits(bits, f.dlc, 4);
  const std::uint8_t n = f.rtr ? 0 : std::min<std::uint8_t>(f.dlc, canopen::k_max_dlc);
  for (std::uint8_t i = 0; i < n; ++i) push_bits(bits, f.data[i], 8);
  std::uint32_t crc = 0;  // CRC-15/CAN, polynomial 0x4599
  for (bool b : bits) {
    const bool top = ((crc >> 14) & 1u) != 0;
    crc = (crc << 1) & 0x7FFFu;
    if (b != top) crc ^= 0x4599u;
  }
  push_bits(bits, crc, 15);
  // A stuff bit after every five equal bits (the stuff bit starts the next run).
  std::uint32_t stuff = 0;
  int run = 0;
  bool last = !bits[0];
  for (bool b : bits) {
    if (b == last) {
      ++run;
    } else {
      last = b, run = 1;
    }
    if (run == 5) {
      ++stuff;
      last = !last, run = 1;
    }
  }
  // CRC delimiter, ACK slot and delimiter, EOF (7), interframe space (3).
  const std::uint32_t tail = 1 + 2 + 7 + canopen::bit_time::k_interframe_bits;
  return static_cast<std::uint32_t>(bits.size()) + stuff + tail;
}

SimulatedBus::SimulatedBus(BusConfig config)
    : SimulatedBus(std::array<ServoParams, 6>{paper_servo_params(0), paper_servo_params(1),
                                              paper_servo_params(2), paper_servo_params(3),
                                              paper_servo_params(4), paper_servo_params(5)},
                   config) {}

SimulatedBus::SimulatedBus(std::array<ServoParams, 6> params, BusConfig config) : config_(config) {
  if (config_.bitrate == 0) throw std::invalid_argument("simulated bus: bit rate must be > 0");
  for (std::uint8_t i = 0; i < 6; ++i) {
    drives_.push_back(std::make_unique<Drive>(i, std::move(params[i]), config_.drive_timing));
  }
  collect(0);
}

void SimulatedBus::check_connected() const {
  if (!connected_) throw can::BusError(name_ + ": CAN adapter disconnected");
}

std::size_t SimulatedBus::tx_pending() const {
  return static_cast<std::size_t>(std::count_if(
      pending_.begin(), pending_.end(), [](const Pending& p) { return p.source == k_master; }));
}

bool SimulatedBus::send(const canopen::Frame& f) {
  check_connected();
  if (tx_pending() >= config_.tx_queue_frames) {
    ++stats_.tx_dropped;
    return false;
  }
  pending_.push_back(Pending{f, now_us_, seq_++, k_master});
  // A frame sent onto an idle wire starts at once.
  if (!busy_) start_next();
  return true;
}

can::RxStatus SimulatedBus::receive(canopen::Frame& out, can::Microseconds timeout) {
  check_connected();
  const std::uint64_t deadline =
      now_us_ + static_cast<std::uint64_t>(std::max<std::int64_t>(0, timeout.count()));
  if (rx_.empty() && malformed_.empty()) run(deadline, true);
  if (!malformed_.empty()) {
    malformed_text_ = malformed_.front();
    malformed_.pop_front();
    return can::RxStatus::Malformed;
  }
  if (rx_.empty()) return can::RxStatus::Empty;
  out = rx_.front();
  rx_.pop_front();
  return can::RxStatus::Frame;
}

void SimulatedBus::advance_to(std::uint64_t t_us) {
  check_connected();
  run(t_us, false);
}

// Moves what the drives want to send onto the wire's contenders; a silenced node's is lost.
void SimulatedBus::collect(std::uint64_t t_us) {
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    auto& box = drives_[i]->outbox();
    while (!box.empty() && box.front().ready_us <= t_us) {
      if (!silent_[drives_[i]->node()]) {
        pending_.push_back(
            Pending{box.front().frame, box.front().ready_us, seq_++, static_cast<int>(i)});
      }
      box.pop_front();
    }
  }
}

void SimulatedBus::run_nodes(std::uint64_t t_us) {
  for (auto& d : drives_) d->run_until(t_us);
  collect(t_us);
}

namespace {
// Arbitration compares the identifier bits: a standard frame's 11 bits are the top of an
// extended one's, and the standard frame wins a tie (its IDE bit is dominant).
std::uint64_t arbitration_key(const canopen::Frame& f) {
  return f.extended ? (static_cast<std::uint64_t>(f.id >> 18) << 20) | 0x80000u | (f.id & 0x3FFFF)
                    : static_cast<std::uint64_t>(f.id) << 20;
}
}  // namespace

// Arbitration at the present instant: the lowest identifier among the frames ready now (the
// storm, while it lasts, always has one ready).
bool SimulatedBus::start_next() {
  auto best = pending_.end();
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    if (it->ready_us > now_us_) continue;
    if (best == pending_.end() || arbitration_key(it->frame) < arbitration_key(best->frame) ||
        (arbitration_key(it->frame) == arbitration_key(best->frame) && it->seq < best->seq)) {
      best = it;
    }
  }
  const bool storm = storm_end_us_ > now_us_;
  canopen::Frame storm_frame = canopen::blank_frame(storm_id_, 8);
  for (auto& b : storm_frame.data) b = 0xAA;
  if (storm &&
      (best == pending_.end() || arbitration_key(storm_frame) <= arbitration_key(best->frame))) {
    on_wire_ = Pending{storm_frame, now_us_, seq_++, k_foreign};
    ++stats_.storm_frames;
  } else if (best != pending_.end()) {
    on_wire_ = *best;
    pending_.erase(best);
  } else {
    return false;
  }
  const std::uint64_t us =
      canopen::bit_time::bits_to_us(stuffed_frame_bits(on_wire_.frame), config_.bitrate);
  busy_ = true;
  busy_end_us_ = now_us_ + std::max<std::uint64_t>(1, us);
  stats_.busy_us += busy_end_us_ - now_us_;
  return true;
}

void SimulatedBus::deliver(const Pending& p) {
  ++stats_.frames;
  for (auto& d : drives_) {
    if (static_cast<int>(d->axis_index()) != p.source) d->receive(p.frame, now_us_);
  }
  collect(now_us_);
  if (p.source != k_master) {
    if (rx_.size() >= config_.rx_queue_frames) {
      ++stats_.rx_overruns;
    } else {
      rx_.push_back(p.frame);
    }
  }
}

void SimulatedBus::run(std::uint64_t t_us, bool stop_on_rx) {
  while (true) {
    if (stop_on_rx && (!rx_.empty() || !malformed_.empty())) return;
    if (busy_) {
      if (busy_end_us_ > t_us) {
        run_nodes(t_us);
        now_us_ = std::max(now_us_, t_us);
        return;
      }
      run_nodes(busy_end_us_);
      now_us_ = busy_end_us_;
      busy_ = false;
      deliver(on_wire_);
      continue;
    }
    if (start_next()) continue;
    if (now_us_ >= t_us) return;
    // Idle: up to the next frame that becomes ready, in bounded steps.
    std::uint64_t next = std::min(t_us, now_us_ + config_.max_idle_step_us);
    for (const Pending& p : pending_) {
      if (p.ready_us > now_us_) next = std::min(next, p.ready_us);
    }
    for (const auto& d : drives_) {
      if (!d->outbox().empty()) {
        next = std::min(next, std::max(now_us_ + 1, d->outbox().front().ready_us));
      }
    }
    run_nodes(next);
    now_us_ = next;
  }
}

void SimulatedBus::silence_node(std::uint8_t node, bool silent) {
  silent_.at(node & 0x7F) = silent;
  if (silent) {
    pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                  [&](const Pending& p) {
                                    return p.source >= 0 &&
                                           drives_[static_cast<std::size_t>(p.source)]->node() ==
                                               node;
                                  }),
                   pending_.end());
  }
}

void SimulatedBus::raise_drive_fault(std::uint8_t axis, std::uint16_t code) {
  drives_.at(axis)->inject_fault(code);
  collect(now_us_);
  if (!busy_) start_next();
}

void SimulatedBus::start_storm(std::uint32_t id, std::uint64_t duration_us) {
  storm_id_ = id;
  storm_end_us_ = now_us_ + duration_us;
  if (!busy_) start_next();
}

void SimulatedBus::inject_frame(const canopen::Frame& f) {
  pending_.push_back(Pending{f, now_us_, seq_++, k_foreign});
  if (!busy_) start_next();
}

void SimulatedBus::inject_malformed(std::string text) {
  malformed_.push_back(std::move(text));
}

}  // namespace tendril::sim::lingxtend
