// 03 - the LingXtend servo bus: bring-up, enable, a move and a drive fault, with the CANopen
// master on the simulated bus.
//
// The same master runs a real bus when given one: replace the SimulatedBus by
// `tendril::can::open_bus("slcan:/dev/ttyACM0")` (docs/servo_bus.md, "The master"). Here time
// is simulated: each 1 ms controller cycle lets the wire and the six virtual drives run.
#include <chrono>
#include <cstdio>

#include "tendril/can/servo_bus_master.hpp"
#include "tendril/sim/lingxtend/simulated_bus.hpp"

using namespace tendril;
using namespace std::chrono_literals;

int main() {
  sim::lingxtend::SimulatedBus bus;  // six drives at 1 Mbit/s
  can::MasterConfig config;
  config.sync_period = 5ms;  // 200 Hz: the fastest whole-millisecond period six drives fit
  can::ServoBusMaster master(bus, config);

  const can::MasterResult up = master.bring_up(200ms);
  std::printf("bring-up: %s\n", up.message.c_str());
  if (!up.ok()) return 1;

  can::ServoBusMaster::Feedback fb[6]{};
  can::ServoBusMaster::Command cmd[6]{};
  const auto cycle = [&]() {
    bus.advance_by(1000);
    const u32 now = static_cast<u32>(bus.now_us());
    const controller::BusReport r = master.read(fb, now);
    master.write(cmd, now);
    return r;
  };

  // Enable: the drives walk shutdown, switch on, enable operation, holding where they stand.
  master.enable(true, static_cast<u32>(bus.now_us()));
  int ms = 0;
  bool enabled = false;
  while (!enabled && ms < 200) {
    cycle();
    ++ms;
    enabled = true;
    for (int i = 0; i < 6; ++i) {
      enabled = enabled && fb[i].enabled;
      cmd[i] = {controller::ServoMode::Position, fb[i].position, 0.0, 0.0};
    }
  }
  std::printf("all six drives enabled after %d ms\n", ms);

  // Slider 1 +50 mm in 1 s at constant speed, then 0.5 s to settle.
  const double start = fb[0].position;
  for (int t = 1; t <= 1500; ++t) {
    const double a = t <= 1000 ? t / 1000.0 : 1.0;
    cmd[0] = {controller::ServoMode::Position, start + 0.05 * a, t <= 1000 ? 0.05 : 0.0, 0.0};
    if (cycle().status != Status::Ok) {
      std::printf("fault: %s\n", master.last_fault_message());
      return 1;
    }
  }
  std::printf("slider 1 moved %.2f mm (asked 50.00 mm), drawing %.2f A\n",
              (fb[0].position - start) * 1e3, fb[0].current_a);

  // theta3's drive overheats: the master reports it, the controller would quick-stop.
  bus.raise_drive_fault(4, 0x4310);
  for (int t = 0; t < 20; ++t) {
    const controller::BusReport r = cycle();
    if (r.status == Status::Ok) continue;
    std::printf("fault %u %s: %s\n", static_cast<unsigned>(status_code(r.status)),
                status_name(r.status), master.last_fault_message());
    master.quick_stop(static_cast<u32>(bus.now_us()));
    break;
  }
  for (int t = 0; t < 500; ++t) cycle();
  int stopped = 0;
  for (int i = 0; i < 6; ++i) stopped += fb[i].enabled ? 0 : 1;
  const can::MasterStats& s = master.stats();
  std::printf("%d of 6 drives stopped; %llu SYNCs, bus load %.1f %% in the last sync period\n",
              stopped, static_cast<unsigned long long>(s.syncs), s.bus_load_per_mille / 10.0);
  return stopped == 6 ? 0 : 1;
}
