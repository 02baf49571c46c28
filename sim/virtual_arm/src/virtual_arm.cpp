// The virtual worm-drive arm (virtual_arm.hpp): the cycle order and the board reset.
#include "tendril/sim/virtual_arm.hpp"

#include <algorithm>
#include <stdexcept>

#include "tendril/protocol/line_reader.hpp"

namespace tendril::sim {

namespace {
// The controller takes a wrapping 32-bit microsecond clock, as micros() on the Mega.
u32 wrap_us(u64 t_us) { return static_cast<u32>(t_us & 0xffffffffu); }
}  // namespace

void VirtualArm::Sink::write(const char* s, usize n) {
  arm->out_.append(s, n);
}

VirtualArm::VirtualArm(VirtualArmOptions options)
    : options_(std::move(options)), hal_(options_.plant) {
  if (!options_.eeprom.empty()) hal_.set_eeprom(options_.eeprom);
  boot();
  if (options_.calibrated) {
    // The calibration posture is where the plant powers up; calibrate once the encoders have
    // been still for as long as the controller asks.
    run_for(static_cast<double>(controller::k_still_us) * 1e-6 + 0.01);
    protocol::Request<double> r{};
    r.verb = protocol::Verb::Calibrate;
    const protocol::Reply<double> reply = controller_->handle(r, wrap_us(now_us_));
    if (reply.status != Status::Ok) {
      throw std::logic_error(std::string("virtual arm: calibration at power-up refused: ") +
                             status_name(reply.status));
    }
  }
}

VirtualArm::~VirtualArm() = default;

void VirtualArm::boot() {
  session_.reset();
  controller_ = std::make_unique<ArmController>(hal_);
  session_ = std::make_unique<ArmSession>(*controller_, sink_);
  controller_->begin(wrap_us(now_us_));
  next_cycle_us_ = now_us_;
}

void VirtualArm::restart_controller() {
  hal_.restart();
  boot();
}

std::size_t VirtualArm::feed(const char* bytes, std::size_t n, u64 now_us) {
  advance_to(now_us);
  if (n == 0 || output_full()) return 0;
  const u32 t = wrap_us(now_us_);
  controller_->link_activity(t);
  std::size_t took = 0;
  while (took < n && !output_full()) {
    session_->receive(static_cast<u8>(bytes[took]), t);
    ++took;
  }
  return took;
}

bool VirtualArm::urgent(char byte) const {
  return protocol::is_silent_realtime(static_cast<u8>(byte));
}

void VirtualArm::feed_urgent(char byte, u64 now_us) {
  advance_to(now_us);
  const u32 t = wrap_us(now_us_);
  controller_->link_activity(t);
  session_->receive(static_cast<u8>(byte), t);
}

void VirtualArm::send_line(const std::string& line) {
  const std::string text = line + "\n";
  advance_to(now_us_);
  const u32 t = wrap_us(now_us_);
  controller_->link_activity(t);
  session_->receive(reinterpret_cast<const u8*>(text.data()), text.size(), t);
}

std::size_t VirtualArm::drain(char* out, std::size_t cap) {
  const std::size_t n = std::min(cap, out_.size());
  std::copy_n(out_.data(), n, out);
  out_.erase(0, n);
  return n;
}

void VirtualArm::cycle() {
  const u32 t = wrap_us(now_us_);
  controller_->step(t);
  // Reports and events wait while the reply buffer is full, as on the board.
  if (!output_full()) session_->tick(t);
  if (on_cycle_) on_cycle_(CycleView{now_us_, *controller_, hal_.plant()});
  next_cycle_us_ = now_us_ + std::max<u32>(1, controller_->loop_period_us());
}

void VirtualArm::advance_to(u64 now_us) {
  while (next_cycle_us_ <= now_us) {
    if (next_cycle_us_ > now_us_) {
      hal_.plant().step(static_cast<double>(next_cycle_us_ - now_us_) * 1e-6);
      now_us_ = next_cycle_us_;
    }
    cycle();
  }
  if (now_us > now_us_) {
    hal_.plant().step(static_cast<double>(now_us - now_us_) * 1e-6);
    now_us_ = now_us;
  }
}

void VirtualArm::run_for(double dt_s) {
  if (!(dt_s >= 0)) throw std::invalid_argument("virtual arm: run_for needs dt_s >= 0");
  advance_to(now_us_ + static_cast<u64>(dt_s * 1e6 + 0.5));
}

}  // namespace tendril::sim
