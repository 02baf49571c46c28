// The simulated Mega on libsimavr (mega_board.hpp).
extern "C" {
#include <simavr/avr_adc.h>
#include <simavr/avr_eeprom.h>
#include <simavr/avr_extint.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>
}

#include "tendril/hil/mega_board.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace tendril::hil {

namespace {

using firmware::pins::Pin;

// simavr prints its messages (and every warning about an unhandled register) on stdout;
// only errors are worth showing.
void quiet_logger(avr_t*, const int level, const char* format, va_list ap) {
  if (level <= LOG_ERROR) std::vfprintf(stderr, format, ap);
}

constexpr u16 k_opcode_sleep = 0x9588;

}  // namespace

MegaBoard::MegaBoard(const std::string& elf_path) : image_(elf_path) {
  avr_global_logger_set(quiet_logger);
  auto fw = std::make_unique<elf_firmware_t>();
  std::memset(fw.get(), 0, sizeof(elf_firmware_t));
  if (elf_read_firmware(elf_path.c_str(), fw.get()) != 0) {
    throw std::runtime_error("simavr cannot read the firmware image " + elf_path);
  }
  avr_ = avr_make_mcu_by_name("atmega2560");
  if (avr_ == nullptr) throw std::runtime_error("this libsimavr has no atmega2560 core");
  avr_init(avr_);
  avr_->log = LOG_ERROR;
  fw->frequency = k_frequency_hz;
  avr_load_firmware(avr_, fw.get());
  avr_->frequency = k_frequency_hz;
  std::free(fw->flash);
  std::free(fw->eeprom);
  for (u32 i = 0; i < fw->symbolcount; ++i) std::free(fw->symbol[i]);
  std::free(fw->symbol);
  // Simulated time only: sleeping must not sleep the host.
  avr_->sleep = [](avr_t*, avr_cycle_count_t) {};
  avr_->custom.data = this;
  core_reset_ = avr_->reset;
  avr_->reset = reset_hook;
  edge_triggered_interrupts();

  u32 flags = 0;
  avr_ioctl(avr_, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<u32>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  uart_in_irq_ = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          uart_out_hook, this);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                          uart_xon_hook, this);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                          uart_xoff_hook, this);
}

MegaBoard::~MegaBoard() {
  if (avr_ != nullptr) {
    avr_terminate(avr_);
    std::free(avr_);
  }
}

u64 MegaBoard::cycle() const {
  return avr_->cycle;
}

void MegaBoard::run_until(u64 target) {
  while (avr_->cycle < target) {
    Step s{};
    s.pc = avr_->pc;
    s.cycle = avr_->cycle;
    const bool was_sleeping = avr_->state == cpu_Sleeping;
    s.opcode = flash_word(s.pc);
    const int state = avr_run(avr_);
    if (state == cpu_Done || state == cpu_Crashed || state == cpu_Stopped) {
      char where[64];
      std::snprintf(where, sizeof where, "pc 0x%05x, cycle %llu", static_cast<unsigned>(s.pc),
                    static_cast<unsigned long long>(s.cycle));
      throw std::runtime_error(std::string("the simulated ATmega2560 stopped (") +
                               (state == cpu_Crashed ? "crashed"
                                                     : "halted: sleep with interrupts "
                                                       "off or a stop") +
                               ") at " + where);
    }
    if (observer_ == nullptr) continue;
    s.cycles = avr_->cycle - s.cycle;
    s.slept = was_sleeping || s.opcode == k_opcode_sleep;
    const u32 pc = avr_->pc;
    s.pc_next = pc;
    if (pc != 0 && pc < k_vector_count * 4 && pc % 4 == 0) {
      s.interrupt = true;
      s.vector = static_cast<u8>(pc / 4);
      const u16 sp = stack_pointer();
      const u8* d = avr_->data;
      s.pc_next =
          ((static_cast<u32>(d[sp + 1]) << 16) | (static_cast<u32>(d[sp + 2]) << 8) | d[sp + 3])
          << 1;
    }
    observer_->on_step(s);
  }
}

void MegaBoard::run_for_s(double seconds) {
  run_until(cycle() + static_cast<u64>(seconds * k_frequency_hz + 0.5));
}

void MegaBoard::every(u64 period, std::function<void(u64)> f) {
  if (period == 0) throw std::invalid_argument("MegaBoard::every needs a period > 0 cycles");
  avr_cycle_timer_cancel(avr_, periodic_hook, this);
  period_ = period;
  periodic_ = std::move(f);
  arm_periodic();
}

void MegaBoard::arm_periodic() {
  if (period_ != 0) avr_cycle_timer_register(avr_, period_, periodic_hook, this);
}

u64 MegaBoard::periodic_hook(avr_t*, u64 when, void* param) {
  auto* b = static_cast<MegaBoard*>(param);
  b->pump_uart();
  if (b->periodic_) b->periodic_(when);
  return when + b->period_;
}

void MegaBoard::reset() {
  avr_reset(avr_);
}

void MegaBoard::reset_hook(avr_t* avr) {
  auto* b = static_cast<MegaBoard*>(avr->custom.data);
  if (b->core_reset_ != nullptr) b->core_reset_(avr);
  b->after_reset();
}

void MegaBoard::edge_triggered_interrupts() {
  // simavr re-polls a low-level external interrupt every cycle while its pin stays low
  // ("strict" level triggering, on by default and again at every reset), even once the
  // firmware has chosen edge triggering: an interrupt storm the real chip does not have.
  for (u8 i = 0; i < 8; ++i) avr_extint_set_strict_lvl_trig(avr_, i, 0);
}

avr_cycle_count_t MegaBoard::after_reset_hook(avr_t*, avr_cycle_count_t, void* param) {
  static_cast<MegaBoard*>(param)->edge_triggered_interrupts();
  return 0;
}

void MegaBoard::after_reset() {
  ++resets_;
  last_reset_cycle_ = avr_->cycle;
  arm_periodic();  // simavr drops every cycle timer at a reset
  // The I/O modules are reset after this hook: undo their defaults one cycle later.
  avr_cycle_timer_register(avr_, 1, after_reset_hook, this);
  uart_xon_ = true;
  if (observer_ != nullptr) observer_->on_reset(avr_->cycle);
}

// --- pins ---

avr_irq_t* MegaBoard::pin_irq(const Pin& p) const {
  const std::size_t k = static_cast<std::size_t>(p.port - 'A') * 8 + (p.bit & 7);
  if (pin_irqs_.at(k) == nullptr)
    pin_irqs_[k] = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(p.port), p.bit);
  return pin_irqs_[k];
}

bool MegaBoard::is_output(const Pin& p) const {
  return (avr_->data[firmware::pins::ddr_address(p.port)] & firmware::pins::mask(p)) != 0;
}

bool MegaBoard::level(const Pin& p) const {
  return is_output(p) &&
         (avr_->data[firmware::pins::port_address(p.port)] & firmware::pins::mask(p)) != 0;
}

void MegaBoard::drive_input(const Pin& p, bool high) {
  // Declared as driven from outside, so that the pin's pull-up (written by the firmware)
  // does not override the level.
  const std::size_t k = static_cast<std::size_t>(p.port - 'A');
  external_mask_.at(k) |= firmware::pins::mask(p);
  if (high) {
    external_value_.at(k) |= firmware::pins::mask(p);
  } else {
    external_value_.at(k) &= static_cast<u8>(~firmware::pins::mask(p));
  }
  avr_ioport_external_t e{};
  e.name = static_cast<unsigned long>(p.port);
  e.mask = external_mask_[k];
  e.value = external_value_[k];
  avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL(p.port), &e);
  avr_raise_irq(pin_irq(p), high ? 1 : 0);
}

void MegaBoard::on_output_change(const Pin& p, std::function<void(bool, u64)> f) {
  watches_.push_back(std::make_unique<PinWatch>(PinWatch{this, p, std::move(f), false, false}));
  avr_irq_register_notify(pin_irq(p), pin_hook, watches_.back().get());
}

void MegaBoard::pin_hook(avr_irq_t*, u32 value, void* param) {
  auto* w = static_cast<PinWatch*>(param);
  if (!w->board->is_output(w->pin)) return;
  const bool high = value != 0;
  if (w->known && high == w->last) return;  // simavr also notifies unchanged levels
  w->known = true;
  w->last = high;
  w->f(high, w->board->avr_->cycle);
}

// --- registers and memory ---

u8 MegaBoard::reg8(u16 address) const {
  return avr_->data[address];
}

u16 MegaBoard::reg16(u16 address_low) const {
  return static_cast<u16>(avr_->data[address_low] | (avr_->data[address_low + 1] << 8));
}

void MegaBoard::write_ram(u16 address, std::span<const u8> bytes) {
  if (address + bytes.size() > static_cast<std::size_t>(avr_->ramend) + 1) {
    throw std::out_of_range("MegaBoard::write_ram past the end of SRAM");
  }
  std::memcpy(avr_->data + address, bytes.data(), bytes.size());
}

std::vector<u8> MegaBoard::read_ram(u16 address, std::size_t n) const {
  if (address + n > static_cast<std::size_t>(avr_->ramend) + 1) {
    throw std::out_of_range("MegaBoard::read_ram past the end of SRAM");
  }
  return std::vector<u8>(avr_->data + address, avr_->data + address + n);
}

u16 MegaBoard::stack_pointer() const {
  return reg16(R_SPL);
}

u16 MegaBoard::flash_word(u32 byte_address) const {
  if (byte_address + 1 > avr_->flashend) return 0xFFFF;
  return static_cast<u16>(avr_->flash[byte_address] | (avr_->flash[byte_address + 1] << 8));
}

void MegaBoard::patch_flash_word(u32 byte_address, u16 word) {
  if (byte_address + 1 > avr_->flashend) {
    throw std::out_of_range("MegaBoard::patch_flash_word past the end of flash");
  }
  avr_->flash[byte_address] = static_cast<u8>(word);
  avr_->flash[byte_address + 1] = static_cast<u8>(word >> 8);
}

// --- UART0 ---

void MegaBoard::uart_input(std::span<const u8> bytes) {
  uart_in_.insert(uart_in_.end(), bytes.begin(), bytes.end());
  pump_uart();
}

void MegaBoard::pump_uart() {
  while (uart_xon_ && !uart_in_.empty()) {
    const u8 b = uart_in_.front();
    uart_in_.pop_front();
    avr_raise_irq(uart_in_irq_, b);
  }
}

std::string MegaBoard::take_uart_output() {
  std::string out;
  out.swap(uart_out_);
  return out;
}

void MegaBoard::uart_out_hook(avr_irq_t*, u32 value, void* param) {
  static_cast<MegaBoard*>(param)->uart_out_.push_back(static_cast<char>(value & 0xff));
}

void MegaBoard::uart_xon_hook(avr_irq_t*, u32, void* param) {
  static_cast<MegaBoard*>(param)->uart_xon_ = true;
}

void MegaBoard::uart_xoff_hook(avr_irq_t*, u32, void* param) {
  static_cast<MegaBoard*>(param)->uart_xon_ = false;
}

// --- ADC ---

void MegaBoard::set_adc_mv(u8 channel, u32 millivolts) {
  if (channel >= adc_irqs_.size())
    throw std::out_of_range("MegaBoard::set_adc_mv: no such channel");
  if (adc_irqs_[channel] == nullptr) {
    adc_irqs_[channel] = avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + channel);
  }
  avr_raise_irq(adc_irqs_[channel], millivolts);
}

// --- EEPROM ---

std::vector<u8> MegaBoard::eeprom() const {
  std::vector<u8> bytes(static_cast<std::size_t>(avr_->e2end) + 1, 0xFF);
  avr_eeprom_desc_t d{bytes.data(), 0, static_cast<u32>(bytes.size())};
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_GET, &d);
  return bytes;
}

void MegaBoard::set_eeprom(std::span<const u8> bytes) {
  std::vector<u8> all(static_cast<std::size_t>(avr_->e2end) + 1, 0xFF);
  if (bytes.size() > all.size())
    throw std::out_of_range("MegaBoard::set_eeprom: more than 4096 bytes");
  std::memcpy(all.data(), bytes.data(), bytes.size());
  avr_eeprom_desc_t d{all.data(), 0, static_cast<u32>(all.size())};
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &d);
}

}  // namespace tendril::hil
