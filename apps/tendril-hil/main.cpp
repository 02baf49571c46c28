// tendril-hil: the Arduino Mega firmware running on a simulated ATmega2560 (simavr), wired to
// the simulated worm-drive arm, its USB serial port on a pseudo-terminal, in real time.
//
// The exact tendril-mega.elf the build produced runs cycle by cycle at 16 MHz (sim/hil);
// tendril-hil prints the pty's path, and `tendril --port PATH`, a terminal program or a
// script talk to it as to the board on /dev/ttyACM0. `--eeprom FILE` keeps the board's
// EEPROM (the stored parameters) in a file across runs, written through atomically as the
// firmware writes its EEPROM (host/eeprom_file.hpp), so that a crash of the simulator loses
// no more than a power cut loses on the board. At exit it reports the control cycle's
// measured time (median and worst) and the encoder interrupts' latency.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tendril/hil/mega_arm.hpp"
#include "tendril/host/eeprom_file.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/link/line_format.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/pty.hpp"
#include "tendril/link/signal_stop.hpp"

namespace {

using tendril::u64;
using tendril::u8;

// The board as the server runs it, its EEPROM written through to the file whenever the
// firmware has changed it: once the firmware has finished writing (a `set` takes it 22 ms),
// and every 50 ms while it goes on (a whole image takes 0.57 s), since an atomic write costs
// a few milliseconds of fsync, up to tens on a busy disk.
class BoardWithEepromFile : public tendril::link::Device {
 public:
  // The EEPROM as loaded counts as written: the file is touched only when the firmware
  // changes a byte.
  BoardWithEepromFile(tendril::hil::MegaArm& arm, tendril::host::EepromFile* file)
      : arm_(arm), file_(file), tried_(arm.board().eeprom()) {}

  std::size_t feed(const char* bytes, std::size_t n, u64 now_us) override {
    return arm_.feed(bytes, n, now_us);
  }
  void tick(u64 now_us) override {
    arm_.tick(now_us);
    if (arm_.eeprom_writing() && now_us < last_save_us_ + k_save_every_us) return;
    save();
    last_save_us_ = now_us;
  }
  std::size_t drain(char* out, std::size_t cap) override { return arm_.drain(out, cap); }
  void connection_changed(bool connected, u64 now_us) override {
    arm_.connection_changed(connected, now_us);
  }
  u64 output_dropped() const override { return arm_.output_dropped(); }
  bool urgent(char byte) const override { return arm_.urgent(byte); }
  void feed_urgent(char byte, u64 now_us) override { arm_.feed_urgent(byte, now_us); }

  // Writes the EEPROM to the file if it changed since the last attempt; a failure is told
  // and tried again at the next change.
  void save() {
    if (file_ == nullptr) return;
    std::vector<u8> image = arm_.board().eeprom();
    if (image == tried_) return;
    tried_ = std::move(image);
    try {
      file_->save(tried_);
    } catch (const std::exception& e) {
      std::cerr << "tendril-hil: " << e.what() << std::endl;
    }
  }

 private:
  static constexpr u64 k_save_every_us = 50000;

  tendril::hil::MegaArm& arm_;
  tendril::host::EepromFile* file_;
  std::vector<u8> tried_;
  u64 last_save_us_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tendril-hil: the Mega firmware on a simulated ATmega2560 behind a pseudo-terminal"};
  std::string link_path, eeprom_path, elf = tendril::hil::default_firmware_elf();
  bool quiet = false;
  double payload_kg = 0;
  app.add_option("--elf", elf, "the firmware image to run (default: the build's tendril-mega.elf)");
  app.add_option("--link", link_path, "also make a symlink to the pty at PATH");
  app.add_option("--eeprom", eeprom_path,
                 "keep the board's EEPROM in FILE (read at start, written as it changes)");
  app.add_option("--payload", payload_kg, "payload at the endpoint (kg)")
      ->check(CLI::Range(0.0, 5.0));
  app.add_flag("-q,--quiet", quiet, "print only the pty's path");
  CLI11_PARSE(app, argc, argv);

  try {
    tendril::hil::MegaArmOptions opt;
    opt.elf = elf;
    std::optional<tendril::host::EepromFile> eeprom;
    if (!eeprom_path.empty()) {
      eeprom.emplace(eeprom_path, tendril::hil::MegaBoard::k_eeprom_bytes);
      if (!eeprom->notice().empty()) std::cerr << "tendril-hil: " << eeprom->notice() << std::endl;
      opt.eeprom = eeprom->loaded();
    }
    tendril::hil::MegaArm arm(opt);
    arm.plant().set_payload_kg(payload_kg);
    BoardWithEepromFile device(arm, eeprom ? &*eeprom : nullptr);

    // The firmware's `event boot` comes before anyone can connect, as on the board: a client
    // that connects later must not take it for a restart. Its problems go to the console.
    // Runs until the boot line is complete and the lines after it (an alarm) have followed:
    // 20 ms without a byte (at 115 200 baud one comes every 87 us while a line goes out).
    std::string power_up;
    for (int ms = 0, quiet_ms = 0; ms < 2000 && quiet_ms < 20; ++ms) {
      arm.run_for(1e-3);
      const std::string more = arm.take_output();
      power_up += more;
      const std::size_t boot = power_up.find("event boot");
      const bool booted =
          boot != std::string::npos && power_up.find('\n', boot) != std::string::npos;
      quiet_ms = booted && more.empty() ? quiet_ms + 1 : 0;
    }
    std::istringstream lines(power_up);
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (tendril::link::is_problem_event(line)) std::cerr << "tendril-hil: " << line << std::endl;
    }

    tendril::link::SignalStop signals;
    tendril::link::Pty pty(link_path);
    tendril::link::DeviceServerOptions so;
    so.tick_hz = 1000;  // the simulation advances 1 ms a tick; the firmware keeps its own time
    so.stop_also = &tendril::link::SignalStop::flag();
    so.on_output_lost = [](u64 bytes, bool connected) {
      std::cerr << "tendril-hil: " << bytes << " bytes of output lost: "
                << (connected ? "the client did not read them"
                              : "no client was connected to read them")
                << std::endl;
    };
    tendril::link::DeviceServer server(device, pty, so);
    if (quiet) {
      std::cout << pty.client_path() << std::endl;
    } else {
      std::cout << "tendril-hil: simulated Arduino Mega (ATmega2560, 16 MHz) running " << elf
                << " on " << pty.slave_path();
      if (!link_path.empty()) std::cout << " (link " << pty.link_path() << ")";
      std::cout << "; send `calibrate` first; Ctrl-C stops" << std::endl;
    }
    server.run();
    device.save();
    if (!quiet) {
      const auto st = server.stats();
      const tendril::hil::Summary c = tendril::hil::summarize(arm.monitor().cycle_times());
      const unsigned long long worst = arm.monitor().worst_cycle();
      std::fprintf(stderr,
                   "tendril-hil: stopped after %.1f s, %llu ticks, %llu late; control cycle "
                   "median %llu, worst %llu MCU cycles (%.2f / %.2f ms); encoder interrupt "
                   "latency worst %llu cycles\n",
                   st.now_us / 1e6, static_cast<unsigned long long>(st.ticks),
                   static_cast<unsigned long long>(st.overruns),
                   static_cast<unsigned long long>(c.median), worst, c.median / 16000.0,
                   worst / 16000.0,
                   static_cast<unsigned long long>(arm.monitor().worst_encoder_latency()));
    }
    return 0;
  } catch (const tendril::link::LinkError& e) {
    std::cerr << "tendril-hil: error " << e.code() << " " << e.name() << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "tendril-hil: error: " << e.what() << "\n";
    return 1;
  }
}
