// tendril-hil: the Arduino Mega firmware running on a simulated ATmega2560 (simavr), wired to
// the simulated worm-drive arm, its USB serial port on a pseudo-terminal, in real time.
//
// The exact tendril-mega.elf the build produced runs cycle by cycle at 16 MHz (sim/hil);
// tendril-hil prints the pty's path, and `tendril --port PATH`, a terminal program or a
// script talk to it as to the board on /dev/ttyACM0. `--eeprom FILE` keeps the board's
// EEPROM (the stored parameters) in a file across runs. At exit it reports the control
// cycle's measured time (median and worst) and the encoder interrupts' latency.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "tendril/hil/mega_arm.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/pty.hpp"
#include "tendril/link/signal_stop.hpp"

namespace {

std::vector<tendril::u8> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::vector<tendril::u8>(std::istreambuf_iterator<char>(in), {});
}

void write_file(const std::string& path, const std::vector<tendril::u8>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write the EEPROM image to " + path);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tendril-hil: the Mega firmware on a simulated ATmega2560 behind a pseudo-terminal"};
  std::string link_path, eeprom_path, elf = tendril::hil::default_firmware_elf();
  bool quiet = false;
  double payload_kg = 0;
  app.add_option("--elf", elf, "the firmware image to run (default: the build's tendril-mega.elf)");
  app.add_option("--link", link_path, "also make a symlink to the pty at PATH");
  app.add_option("--eeprom", eeprom_path,
                 "keep the board's EEPROM in FILE (read at start, written at exit)");
  app.add_option("--payload", payload_kg, "payload at the endpoint (kg)")
      ->check(CLI::Range(0.0, 5.0));
  app.add_flag("-q,--quiet", quiet, "print only the pty's path");
  CLI11_PARSE(app, argc, argv);

  try {
    tendril::hil::MegaArmOptions opt;
    opt.elf = elf;
    if (!eeprom_path.empty()) opt.eeprom = read_file(eeprom_path);
    tendril::hil::MegaArm arm(opt);
    arm.plant().set_payload_kg(payload_kg);

    tendril::link::SignalStop signals;
    tendril::link::Pty pty(link_path);
    tendril::link::DeviceServerOptions so;
    so.tick_hz = 1000;  // the simulation advances 1 ms a tick; the firmware keeps its own time
    so.stop_also = &tendril::link::SignalStop::flag();
    so.on_output_lost = [](tendril::u64 bytes, bool connected) {
      std::cerr << "tendril-hil: " << bytes << " bytes of output lost: "
                << (connected ? "the client did not read them"
                              : "no client was connected to read them")
                << std::endl;
    };
    tendril::link::DeviceServer server(arm, pty, so);
    if (quiet) {
      std::cout << pty.client_path() << std::endl;
    } else {
      std::cout << "tendril-hil: simulated Arduino Mega (ATmega2560, 16 MHz) running " << elf
                << " on " << pty.slave_path();
      if (!link_path.empty()) std::cout << " (link " << pty.link_path() << ")";
      std::cout << "; send `calibrate` first; Ctrl-C stops" << std::endl;
    }
    server.run();
    if (!eeprom_path.empty()) write_file(eeprom_path, arm.board().eeprom());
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
