// tendril-sim: the virtual worm-drive arm on a pseudo-terminal, in real time; with
// `--arm lingxtend` the virtual LingXtend arm and its servo bus (lingxtend_sim.hpp).
//
// The controller that runs on the Arduino Mega runs here against the simulated drive train
// (sim/), behind the same line protocol. tendril-sim prints the pty's path; anything that can
// open a serial port — `tendril --port PATH`, a terminal program, a script — talks to it as
// to the board on /dev/ttyACM0. `--link PATH` adds a stable symlink to the pty. Stored
// parameters live in the simulated EEPROM; `--eeprom FILE` keeps them in a file across runs,
// written through atomically at every store (host/eeprom_file.hpp), so that a crash loses
// nothing the controller answered as stored.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "lingxtend_sim.hpp"
#include "tendril/host/eeprom_file.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/link/line_format.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/pty.hpp"
#include "tendril/link/signal_stop.hpp"
#include "tendril/sim/obstacle.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace {

using tendril::Vec3;

// "x,y,z,r" in mm → a sphere obstacle.
tendril::sim::Obstacle parse_sphere(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    const double x = std::stod(item, &used);
    if (used != item.size()) throw std::invalid_argument(item);
    v.push_back(x);
  }
  if (v.size() != 4 || !(v[3] > 0)) {
    throw std::invalid_argument("--obstacle needs X,Y,Z,R in mm with R > 0, got '" + text + "'");
  }
  return tendril::sim::sphere(Vec3<double>{{v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3}}, v[3] * 1e-3);
}

// What the controller said at power-up, before anyone could connect: a problem (516, 517)
// goes to the console, since no client will see the line.
void print_boot_problems(const std::string& power_up_output) {
  std::istringstream in(power_up_output);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (tendril::link::is_problem_event(line)) std::cerr << "tendril-sim: " << line << std::endl;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tendril-sim: the simulated worm-drive arm behind a pseudo-terminal"};
  std::string link_path, eeprom_path;
  bool calibrated = false, quiet = false;
  double payload_kg = 0;
  unsigned tick_hz = 1000;
  std::vector<std::string> obstacles;
  app.add_option("--link", link_path, "also make a symlink to the pty at PATH");
  app.add_option("--eeprom", eeprom_path,
                 "keep the stored parameters in FILE (read at start, written at every store)");
  app.add_flag("--calibrated", calibrated, "start calibrated at the calibration posture");
  app.add_option("--payload", payload_kg, "payload at the endpoint (kg)")->check(CLI::Range(0.0, 5.0));
  app.add_option("--obstacle", obstacles, "a rigid sphere X,Y,Z,R (mm) in the workspace; repeatable");
  app.add_option("--tick-hz", tick_hz, "simulation ticks per second (the controller runs at its loop_hz)")
      ->check(CLI::Range(100u, 10000u));
  app.add_flag("-q,--quiet", quiet, "print only the pty's path (lingxtend: the protocol's, then the bus's)");
  std::string arm_name = "worm3dof";
  app.add_option("--arm", arm_name, "the arm: worm3dof (default) or lingxtend")
      ->check(CLI::IsMember({"worm3dof", "lingxtend"}));
  tendril::sim_app::LingxtendSimArgs lx;
  const char* lxg = "LingXtend (--arm lingxtend)";
  app.add_option("--bus", lx.bus,
                 "servo bus: slcan (the master through an SLCAN pty, default) or sim (in-process)")
      ->check(CLI::IsMember({"slcan", "sim"}))
      ->group(lxg);
  app.add_option("--can-link", lx.can_link_path, "also make a symlink to the servo bus's SLCAN pty")
      ->group(lxg);
  app.add_option("--loop-hz", lx.loop_hz, "controller loop rate (Hz; 60 the paper's, default 1000)")
      ->check(CLI::Range(20.0, 2000.0))
      ->group(lxg);
  app.add_option("--sync-us", lx.sync_us,
                 "SYNC period of the servo bus (us; default 5000 in-process, 16667 over SLCAN)")
      ->check(CLI::Range(2000u, 100000u))
      ->group(lxg);
  app.add_option(
         "--base-speed", lx.base_speed_mm_s,
         "the mobile base drives ahead at this speed (mm/s); its pose goes to the controller")
      ->check(CLI::Range(-500.0, 500.0))
      ->group(lxg);
  app.add_option("--base-yaw-rate", lx.base_yaw_rate_deg_s, "... and turns at this rate (deg/s)")
      ->check(CLI::Range(-90.0, 90.0))
      ->group(lxg);
  app.add_option("--silence-servo", lx.silence,
                 "servo N (1..6) falls silent at T s: N@T; repeatable")
      ->group(lxg);
  app.add_option("--fault-servo", lx.fault,
                 "servo N faults at T s with EMCY code (hex, default 4310): N@T[:CODE]; repeatable")
      ->group(lxg);
  app.add_option("--storm", lx.storm,
                 "a foreign node floods the bus at T s for MS ms: T[:MS]; repeatable")
      ->group(lxg);
  app.add_option("--bad-pdo", lx.bad_pdo,
                 "a TPDO1 of servo N's id with 3 bytes at T s: N@T; repeatable")
      ->group(lxg);
  app.add_option("--garble-slcan", lx.garble,
                 "the adapter sends a garbled line at T s: T; repeatable")
      ->group(lxg);
  CLI11_PARSE(app, argc, argv);

  if (arm_name == "lingxtend") {
    lx.link_path = link_path;
    lx.calibrated = calibrated;
    lx.quiet = quiet;
    lx.tick_hz = tick_hz;
    return tendril::sim_app::run_lingxtend(lx);
  }

  try {
    tendril::sim::VirtualArmOptions opt;
    opt.calibrated = calibrated;
    std::optional<tendril::host::EepromFile> eeprom;
    if (!eeprom_path.empty()) {
      eeprom.emplace(eeprom_path, tendril::sim::PlantHal::k_eeprom_bytes);
      if (!eeprom->notice().empty()) std::cerr << "tendril-sim: " << eeprom->notice() << std::endl;
      opt.eeprom = eeprom->loaded();
    }
    std::optional<tendril::sim::VirtualArm> arm;
    arm.emplace(opt);
    arm->plant().set_payload_kg(payload_kg);
    for (const auto& o : obstacles) arm->plant().add_obstacle(parse_sphere(o));
    if (eeprom) {
      // Written through before the controller answers: a `set` answered ok is in the file.
      arm->hal().on_store([&](std::span<const tendril::u8> image) {
        try {
          eeprom->save(image);
          return true;
        } catch (const std::exception& e) {
          std::cerr << "tendril-sim: " << e.what() << "; the store is refused (516)" << std::endl;
          return false;
        }
      });
    }
    // The power-up cycle says `event boot`, before anyone can connect, as on the arm: a client
    // that connects later must not take it for a restart. Its problems go to the console.
    arm->advance_to(arm->now_us());
    print_boot_problems(arm->take_output());

    tendril::link::SignalStop signals;
    tendril::link::Pty pty(link_path);
    tendril::link::DeviceServerOptions so;
    so.tick_hz = tick_hz;
    so.stop_also = &tendril::link::SignalStop::flag();
    so.on_output_lost = [](tendril::u64 bytes, bool connected) {
      std::cerr << "tendril-sim: " << bytes << " bytes of output lost: "
                << (connected ? "the client did not read them"
                              : "no client was connected to read them")
                << std::endl;
    };
    tendril::link::DeviceServer server(*arm, pty, so);
    if (quiet) {
      std::cout << pty.client_path() << std::endl;
    } else {
      std::cout << "tendril-sim: simulated worm3dof arm on " << pty.slave_path();
      if (!link_path.empty()) std::cout << " (link " << pty.link_path() << ")";
      std::cout << (calibrated ? ", calibrated" : ", not calibrated: send `calibrate` first")
                << "; Ctrl-C stops" << std::endl;
    }
    server.run();
    const auto st = server.stats();
    if (!quiet) {
      std::cerr << "tendril-sim: stopped after " << st.now_us / 1000000.0 << " s, " << st.ticks
                << " ticks, " << st.overruns << " late; " << st.bytes_discarded
                << " bytes of output discarded with no client connected" << std::endl;
    }
    return 0;
  } catch (const tendril::link::LinkError& e) {
    std::cerr << "tendril-sim: error " << e.code() << " " << e.name() << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "tendril-sim: error: " << e.what() << "\n";
    return 1;
  }
}
