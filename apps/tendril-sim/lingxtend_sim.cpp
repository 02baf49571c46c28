// tendril-sim --arm lingxtend: the virtual LingXtend arm (sim/lingxtend_arm) behind a pty that
// speaks the LingXtend line protocol, with its servo bus on a second pty speaking SLCAN.
//
// By default the controller's CANopen master opens the second pty with can::SlcanBus, through
// the kernel, exactly as it opens a CAN-USB adapter on /dev/ttyACM0; the emulated adapter on
// the other end serves the six simulated drives in real time. `--bus sim` puts the simulated
// bus in-process instead (simulated time, paced to the wall clock with the controller).
// Faults are injected at given times of the arm's clock (seconds since tendril-sim started
// serving): a silent servo, a drive fault with its EMCY code, a frame storm, a TPDO of the
// wrong length, a garbled adapter line. The master's sentence for each alarm goes to stderr.
#include "lingxtend_sim.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tendril/canopen/cob_id.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/pty.hpp"
#include "tendril/link/signal_stop.hpp"
#include "tendril/protocol/lingxtend_format.hpp"
#include "tendril/protocol/text.hpp"
#include "tendril/sim/virtual_lingxtend.hpp"

namespace tendril::sim_app {

namespace {

using sim::lingxtend::SimulatedBus;

enum class FaultKind { Silence, DriveFault, Storm, BadPdo, Garble };

struct ScheduledFault {
  FaultKind kind;
  u64 at_us;
  u8 axis = 0;          // 0..5
  u16 code = 0x4310;    // DriveFault: EMCY code
  u64 duration_us = 0;  // Storm
  bool done = false;
  std::string spec;
};

double parse_number(const std::string& text, const std::string& spec) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v) || v < 0) {
    throw std::invalid_argument("'" + spec + "': '" + text + "' is not a number >= 0");
  }
  return v;
}

// "N@T[:X]": servo N (1..6: slider 1, slider 2, theta1..theta4) at T s, X after the colon.
ScheduledFault parse_servo_at(FaultKind kind, const std::string& spec, const char* option) {
  const std::size_t at = spec.find('@');
  if (at == std::string::npos) {
    throw std::invalid_argument(std::string(option) + " needs SERVO@SECONDS (servo 1..6), got '" +
                                spec + "'");
  }
  ScheduledFault f{kind, 0};
  f.spec = spec;
  const double n = parse_number(spec.substr(0, at), spec);
  if (n < 1 || n > 6 || n != std::floor(n)) {
    throw std::invalid_argument(std::string(option) + " '" + spec +
                                "': the servo is 1..6 (slider 1, slider 2, theta1..theta4)");
  }
  f.axis = static_cast<u8>(n - 1);
  std::string rest = spec.substr(at + 1);
  const std::size_t colon = rest.find(':');
  if (colon != std::string::npos) {
    if (kind != FaultKind::DriveFault) {
      throw std::invalid_argument(std::string(option) + " '" + spec + "': no ':' part here");
    }
    const std::string code = rest.substr(colon + 1);
    std::size_t used = 0;
    unsigned long c = 0;
    try {
      c = std::stoul(code, &used, 16);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != code.size() || c == 0 || c > 0xFFFF) {
      throw std::invalid_argument(std::string(option) + " '" + spec +
                                  "': the EMCY code is 1..FFFF in hex");
    }
    f.code = static_cast<u16>(c);
    rest = rest.substr(0, colon);
  }
  f.at_us = static_cast<u64>(parse_number(rest, spec) * 1e6);
  return f;
}

// "T[:MS]": at T s, MS milliseconds long (Storm; default 200 ms).
ScheduledFault parse_at(FaultKind kind, const std::string& spec) {
  ScheduledFault f{kind, 0};
  f.spec = spec;
  const std::size_t colon = spec.find(':');
  f.at_us = static_cast<u64>(parse_number(spec.substr(0, colon), spec) * 1e6);
  f.duration_us = 200'000;
  if (colon != std::string::npos) {
    if (kind != FaultKind::Storm) throw std::invalid_argument("'" + spec + "': no ':' part here");
    f.duration_us = static_cast<u64>(parse_number(spec.substr(colon + 1), spec) * 1e3);
  }
  return f;
}

// The arm as the DeviceServer runs it, with the faults applied when their time comes and the
// master's sentence printed when the controller raises an alarm.
class LingxtendSimDevice : public link::Device {
 public:
  // The server's device time starts at 0 when it starts serving; the arm's clock ran through
  // bring-up before that, and goes on from where it was.
  // On the SLCAN path the bus runs on the wall clock, so the controller does too: ticks the
  // server runs back to back to catch up after a stall come at nearly the same wall time and
  // collapse into one late cycle, as a real-time loop's would.
  LingxtendSimDevice(sim::VirtualLingxtend& arm, std::vector<ScheduledFault> faults, bool quiet,
                     bool wall_clock)
      : arm_(arm),
        faults_(std::move(faults)),
        quiet_(quiet),
        wall_clock_(wall_clock),
        t0_us_(arm.now_us()),
        wall0_(std::chrono::steady_clock::now()) {}

  void feed(const char* bytes, std::size_t n, u64 now_us) override {
    apply(now_us);
    arm_.feed(bytes, n, arm_time(now_us));
    report();
  }
  void tick(u64 now_us) override {
    apply(now_us);
    arm_.advance_to(arm_time(now_us));
    report();
  }
  std::size_t drain(char* out, std::size_t cap) override { return arm_.drain(out, cap); }

 private:
  void apply(u64 now_us) {
    for (ScheduledFault& f : faults_) {
      if (f.done || f.at_us > now_us) continue;
      f.done = true;
      arm_.with_bus([&](SimulatedBus& bus) {
        switch (f.kind) {
          case FaultKind::Silence:
            bus.silence_node(static_cast<u8>(f.axis + 1), true);
            break;
          case FaultKind::DriveFault:
            bus.raise_drive_fault(f.axis, f.code);
            break;
          case FaultKind::Storm:
            // A foreign node with a low identifier: it wins every arbitration.
            bus.start_storm(0x010, f.duration_us);
            break;
          case FaultKind::BadPdo: {
            // A TPDO1 with node N's identifier and three data bytes instead of eight.
            canopen::Frame fr{};
            fr.id = canopen::k_cob_tpdo1 + f.axis + 1u;
            fr.dlc = 3;
            bus.inject_frame(fr);
            break;
          }
          case FaultKind::Garble:
            bus.inject_malformed("t18G8000000000000000");
            break;
        }
      });
      if (!quiet_) std::cerr << "tendril-sim: injected " << f.spec << std::endl;
    }
  }
  u64 arm_time(u64 now_us) const {
    if (!wall_clock_) return t0_us_ + now_us;
    const double wall_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0_)
            .count();
    return t0_us_ + static_cast<u64>(wall_us);
  }
  // The alarm as the controller announces it, and the master's sentence when the bus raised it.
  void report() {
    const bool alarm = arm_.controller().state() == protocol::State::Alarm;
    if (alarm && !alarm_ && !quiet_) {
      const auto& f = arm_.controller().fault();
      protocol::LineBuffer<> line;
      protocol::lx::format_event(line, protocol::Event<double>{protocol::EventKind::AlarmRaised,
                                                               f.status, f.detail},
                                 "lingxtend", "");
      const std::string text(line.data(), line.size());
      std::cerr << "tendril-sim: " << text.substr(text.find("alarm"));
      const std::string bus = arm_.master().last_fault_message();
      if (status_code(f.status) >= 600 && !bus.empty()) std::cerr << " (" << bus << ")";
      std::cerr << std::endl;
    }
    alarm_ = alarm;
  }

  sim::VirtualLingxtend& arm_;
  std::vector<ScheduledFault> faults_;
  bool quiet_;
  bool wall_clock_;
  u64 t0_us_;
  std::chrono::steady_clock::time_point wall0_;
  bool alarm_ = false;
};

}  // namespace

int run_lingxtend(const LingxtendSimArgs& a) {
  try {
    std::vector<ScheduledFault> faults;
    for (const auto& s : a.silence)
      faults.push_back(parse_servo_at(FaultKind::Silence, s, "--silence-servo"));
    for (const auto& s : a.fault)
      faults.push_back(parse_servo_at(FaultKind::DriveFault, s, "--fault-servo"));
    for (const auto& s : a.bad_pdo)
      faults.push_back(parse_servo_at(FaultKind::BadPdo, s, "--bad-pdo"));
    for (const auto& s : a.storm) faults.push_back(parse_at(FaultKind::Storm, s));
    for (const auto& s : a.garble) faults.push_back(parse_at(FaultKind::Garble, s));

    sim::VirtualLingxtendOptions o;
    if (a.bus == "sim") {
      o.bus_path = sim::LxBusPath::Simulated;
    } else if (a.bus == "slcan") {
      o.bus_path = sim::LxBusPath::SlcanPty;
      o.slcan_link = a.can_link_path;
    } else {
      throw std::invalid_argument("--bus is slcan (through a pty, the default) or sim, got '" +
                                  a.bus + "'");
    }
    o.calibrated = a.calibrated;
    o.loop_hz = a.loop_hz;
    o.sync_period_us = a.sync_us;
    if (a.base_speed_mm_s != 0 || a.base_yaw_rate_deg_s != 0) {
      o.base = sim::lingxtend::MobileBase::constant_velocity({}, a.base_speed_mm_s * 1e-3,
                                                             a.base_yaw_rate_deg_s * M_PI / 180.0);
      o.feed_base = true;
    }
    sim::VirtualLingxtend arm(o);
    LingxtendSimDevice device(arm, std::move(faults), a.quiet,
                              o.bus_path == sim::LxBusPath::SlcanPty);

    link::SignalStop signals;
    link::Pty pty(a.link_path);
    link::DeviceServerOptions so;
    so.tick_hz = a.tick_hz;
    so.stop_also = &link::SignalStop::flag();
    link::DeviceServer server(device, pty, so);
    if (a.quiet) {
      std::cout << pty.client_path() << "\n";
      std::cout << (arm.slcan_path().empty() ? "-" : arm.slcan_path()) << std::endl;
    } else {
      std::cout << "tendril-sim: simulated lingxtend arm on " << pty.slave_path();
      if (!a.link_path.empty()) std::cout << " (link " << pty.link_path() << ")";
      std::cout << "\ntendril-sim: servo bus: " << arm.can_bus().name();
      if (!arm.slcan_path().empty()) std::cout << " (SLCAN adapter on " << arm.slcan_path() << ")";
      std::cout << ", sync every " << arm.master().config().sync_period.count() << " us\n";
      std::cout << "tendril-sim: "
                << (a.calibrated ? "calibrated at the reference pose"
                                 : "not calibrated: send `calibrate` first")
                << "; Ctrl-C stops" << std::endl;
    }
    // The power-up lines (`event boot`) came before anyone could connect, as on the arm: a
    // client that connects now must not take them for a restart.
    arm.take_output();
    server.run();
    const auto st = server.stats();
    if (!a.quiet) {
      std::cerr << "tendril-sim: stopped after " << st.now_us / 1000000.0 << " s, " << st.ticks
                << " ticks, " << st.overruns << " late; " << arm.master().stats().syncs << " syncs"
                << std::endl;
    }
    return 0;
  } catch (const link::LinkError& e) {
    std::cerr << "tendril-sim: error " << e.code() << " " << e.name() << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "tendril-sim: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tendril::sim_app
