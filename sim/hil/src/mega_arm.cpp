// The simulated Mega wired to the simulated plant (mega_arm.hpp).
#include "tendril/hil/mega_arm.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "pins.hpp"
#include "tendril/protocol/line_reader.hpp"

namespace tendril::hil {

namespace pins = firmware::pins;

namespace {

// ATmega2560 data-space addresses of the timer registers the plant reads.
constexpr u16 k_tccr1a = 0x80, k_icr1 = 0x86, k_ocr1a = 0x88;
constexpr u16 k_tccr4a = 0xA0, k_icr4 = 0xA6;
constexpr u16 k_ocr4[3] = {0xA8, 0xAA, 0xAC};
constexpr u8 k_com4_shift[3] = {6, 4, 2};  // COM4x1:COM4x0 in TCCR4A

constexpr u16 k_op_cli = 0x94F8;
constexpr u16 k_op_rjmp_self = 0xCFFF;

static_assert(pins::k_pwm_timer == 4 && pins::k_servo_timer == 1,
              "the registers above are Timer4's and Timer1's");

// The ENABLE duty a compare output gives, from its mode, compare value and TOP.
double compare_duty(u8 com, u16 ocr, u16 top, bool port_level) {
  const double on =
      ocr >= top ? 1.0 : (static_cast<double>(ocr) + 1.0) / (static_cast<double>(top) + 1.0);
  switch (com) {
    case 2:
      return on;  // non-inverting
    case 3:
      return ocr >= top ? 0.0 : 1.0 - on;  // inverting
    default:
      return port_level ? 1.0 : 0.0;  // disconnected: the PORT bit
  }
}

}  // namespace

std::string default_firmware_elf() {
  return TENDRIL_FIRMWARE_ELF;
}

MegaArm::MegaArm(MegaArmOptions options)
    : options_(std::move(options)),
      board_(std::make_unique<MegaBoard>(options_.elf)),
      plant_(options_.plant) {
  if (!options_.eeprom.empty()) board_->set_eeprom(options_.eeprom);
  monitor_ = std::make_unique<CycleMonitor>(*board_, options_.profile);
  const auto g = board_->image().find_containing("encoders::(anonymous namespace)::g_dec");
  if (!g || g->size < 15) {
    throw std::runtime_error("the firmware image " + options_.elf +
                             " has no encoder decoder state (encoders.cpp's g_dec)");
  }
  counts_address_ = ElfImage::data_address(*g);
  const auto e = board_->image().find_containing("param_eeprom::(anonymous namespace)::g_pending");
  if (e) eeprom_pending_address_ = ElfImage::data_address(*e);
  for (usize i = 0; i < 3; ++i) pending_[i] = plant_.encoder_levels(i);
  drive_encoders(true);
  board_->every(k_plant_step_cycles, [this](u64 cycle) { plant_step(cycle); });
}

MegaArm::~MegaArm() = default;

void MegaArm::drive_encoders(bool all) {
  for (usize i = 0; i < 3; ++i) {
    const sim::EncoderLevels next = pending_[i];
    if (all || next.a != driven_[i].a) {
      board_->drive_input(pins::encoder_a(i), next.a);
      if (!all) monitor_->edge_raised(pins::encoder_a_int(i), board_->cycle());
    }
    if (all || next.b != driven_[i].b) {
      board_->drive_input(pins::encoder_b(i), next.b);
      if (!all) monitor_->edge_raised(pins::encoder_b_int(i), board_->cycle());
    }
    driven_[i] = next;
  }
}

void MegaArm::sample_inputs() {
  const u8 tccr4a = board_->reg8(k_tccr4a);
  const u16 top4 = board_->reg16(k_icr4);
  for (usize i = 0; i < 3; ++i) {
    const pins::Pin en = pins::enable(i);
    double duty = 0;
    if (board_->is_output(en)) {
      const u8 com = static_cast<u8>((tccr4a >> k_com4_shift[i]) & 3);
      duty = compare_duty(com, board_->reg16(k_ocr4[i]), top4, board_->level(en));
    }
    sim::BridgePins p{duty, board_->level(pins::in1(i)), board_->level(pins::in2(i))};
    inputs_.pins[i] = p;
    plant_.set_bridge_pins(i, p);
  }
  u16 servo = 0;
  const u8 com1a = static_cast<u8>((board_->reg8(k_tccr1a) >> 6) & 3);
  if (com1a == 2 && board_->is_output(pins::servo()) && board_->reg16(k_icr1) != 0) {
    servo = static_cast<u16>((board_->reg16(k_ocr1a) + 1u) / 2u);  // 0.5 us a count
  }
  if (servo != inputs_.servo_us) {
    inputs_.servo_us = servo;
    plant_.set_gripper_us(servo);
  }
}

void MegaArm::plant_step(u64) {
  const bool after_reset = board_->resets() != resets_seen_;
  resets_seen_ = board_->resets();
  drive_encoders(after_reset || redrive_);
  redrive_ = false;
  sample_inputs();
  plant_.step(static_cast<double>(k_plant_step_cycles) / MegaBoard::k_frequency_hz);
  const sim::PlantState& st = plant_.state();
  for (usize i = 0; i < 3; ++i) {
    pending_[i] = plant_.encoder_levels(i);
    const double mv = st.axis[i].sense_a * pins::k_sense_resistor_ohm * 1000.0;
    board_->set_adc_mv(pins::sense_adc(i), static_cast<u32>(std::clamp(mv, 0.0, 5000.0)));
  }
}

bool MegaArm::outputs_off() const {
  return std::all_of(inputs_.pins.begin(), inputs_.pins.end(),
                     [](const sim::BridgePins& p) { return p.enable_duty == 0; });
}

std::array<i32, 3> MegaArm::firmware_counts() const {
  const std::vector<u8> raw = board_->read_ram(counts_address_, 15);
  std::array<i32, 3> c{};
  for (usize i = 0; i < 3; ++i) std::memcpy(&c[i], raw.data() + 5 * i, 4);  // {i32, u8} each
  return c;
}

bool MegaArm::eeprom_writing() const {
  return eeprom_pending_address_ != 0 && board_->read_ram(eeprom_pending_address_, 1)[0] != 0;
}

bool MegaArm::wait_eeprom(double limit_s) {
  const double t0 = now_s();
  while (eeprom_writing() && now_s() - t0 < limit_s) run_for(1e-3);
  return !eeprom_writing();
}

std::size_t MegaArm::feed(const char* bytes, std::size_t n, u64 now_us) {
  advance_to_us(now_us);
  const std::size_t queued = board_->uart_input_pending();
  if (queued >= k_input_room || out_.size() >= options_.output_capacity) return 0;
  const std::size_t took = std::min(n, k_input_room - queued);
  board_->uart_input(std::span<const u8>(reinterpret_cast<const u8*>(bytes), took));
  return took;
}

bool MegaArm::urgent(char byte) const {
  return protocol::is_silent_realtime(static_cast<u8>(byte));
}

void MegaArm::feed_urgent(char byte, u64 now_us) {
  advance_to_us(now_us);
  const u8 b = static_cast<u8>(byte);
  board_->uart_input(std::span<const u8>(&b, 1));
}

std::size_t MegaArm::drain(char* out, std::size_t cap) {
  collect_output();
  const std::size_t n = std::min(cap, out_.size());
  std::memcpy(out, out_.data(), n);
  out_.erase(0, n);
  return n;
}

void MegaArm::collect_output() {
  out_ += board_->take_uart_output();
  if (out_.size() <= options_.max_output) return;
  const std::size_t nl = out_.find('\n', out_.size() - options_.max_output / 2);
  const std::size_t cut = nl == std::string::npos ? out_.size() : nl + 1;
  out_.erase(0, cut);
  dropped_ += cut;
}

void MegaArm::advance_to_us(u64 us) {
  if (us * 16 > board_->cycle()) board_->run_until(us * 16);
  collect_output();
}

void MegaArm::run_for(double seconds) {
  board_->run_for_s(seconds);
  collect_output();
}

void MegaArm::send(const std::string& bytes) {
  board_->uart_input(std::span<const u8>(reinterpret_cast<const u8*>(bytes.data()), bytes.size()));
}

void MegaArm::inject_hang(Hang how) {
  const auto f = board_->image().find_containing("MainLoop::cycle(bool)");
  if (!f) throw std::runtime_error("the firmware image has no MainLoop::cycle(bool) to hang");
  if (hang_address_ == 0) {
    hang_address_ = f->address;
    hang_saved_ = {board_->flash_word(f->address), board_->flash_word(f->address + 2)};
  }
  if (how == Hang::InterruptsOn) {
    board_->patch_flash_word(hang_address_, k_op_rjmp_self);
  } else {
    board_->patch_flash_word(hang_address_, k_op_cli);
    board_->patch_flash_word(hang_address_ + 2, k_op_rjmp_self);
  }
}

void MegaArm::clear_hang() {
  if (hang_address_ == 0) return;
  board_->patch_flash_word(hang_address_, hang_saved_[0]);
  board_->patch_flash_word(hang_address_ + 2, hang_saved_[1]);
  hang_address_ = 0;
}

}  // namespace tendril::hil
