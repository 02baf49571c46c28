// Benchmarks of the LingXtend arm's control side: one controller cycle (IK every cycle, the
// sliders' segmented PIDs, the joints' S-curves, the monitors), the SLCAN codec per frame, and
// the whole virtual arm (controller, CANopen master, simulated bus and six servo axes) as
// simulated time per wall time.
//
// The controller runs on ServoEcho, a HAL whose drives follow their commands exactly (a
// position command is the reading at the next cycle, a velocity command is integrated over
// the cycle), so the figure is the controller's own work and not a plant's. The move
// alternates between the tracking test's A (300, 200, 400) and B (580, 200, 400) mm; a cycle
// that starts the next move is timed with the rest (the plan is part of what a cycle can cost).
#include <benchmark/benchmark.h>

#include <cstring>
#include <string>

#include "tendril/can/slcan_codec.hpp"
#include "tendril/controller/lingxtend_controller.hpp"
#include "tendril/protocol/lingxtend_grammar.hpp"
#include "tendril/protocol/session.hpp"
#include "tendril/sim/virtual_lingxtend.hpp"

namespace tendril::bench {
namespace {

using controller::BusReport;
using controller::k_servo_axes;
using controller::ServoCommand;
using controller::ServoFeedback;
using controller::ServoMode;

// Drives that do exactly what they are told (see the file's comment).
template <typename T>
struct ServoEcho {
  T position[k_servo_axes] = {};
  ServoCommand<T> last[k_servo_axes] = {};
  u32 last_us = 0;
  bool enabled = false;

  void enable(bool on, u32) { enabled = on; }
  void write(const ServoCommand<T> (&cmd)[k_servo_axes], u32 now_us) {
    const T dt = static_cast<T>(now_us - last_us) * static_cast<T>(1e-6);
    last_us = now_us;
    for (u8 i = 0; i < k_servo_axes; ++i) {
      last[i] = cmd[i];
      if (cmd[i].mode == ServoMode::Position) {
        position[i] = cmd[i].position;
      } else if (cmd[i].mode == ServoMode::Velocity) {
        position[i] += cmd[i].velocity * dt;
      }
    }
  }
  BusReport read(ServoFeedback<T> (&fb)[k_servo_axes], u32) {
    for (u8 i = 0; i < k_servo_axes; ++i) {
      fb[i] = ServoFeedback<T>{true, enabled, false, 0, position[i], last[i].velocity, 0};
    }
    return BusReport{Status::Ok, k_servo_axes, 0};
  }
  void quick_stop(u32) {}
};

struct NullSink {
  void write(const char*, usize) {}
};

template <typename T>
struct ControllerRig {
  using Ctl = controller::LingxtendController<T, ServoEcho<T>>;
  ServoEcho<T> hal;
  Ctl c{hal};
  NullSink sink;
  protocol::Session<T, Ctl, NullSink, protocol::lx::Grammar<T>> session{c, sink};
  u32 now = 0;

  ControllerRig() {
    const auto q = controller::lingxtend_reference_pose<T>();
    for (u8 i = 0; i < k_servo_axes; ++i) hal.position[i] = q[i];
    c.begin(now);
    send("calibrate");
    send("move 300 200 400");
    for (int k = 0; k < 100000 && c.status().state != protocol::State::Idle; ++k) cycle();
  }
  void send(const char* line) {
    for (const char* p = line; *p != '\0'; ++p) session.receive(static_cast<u8>(*p), now);
    session.receive(static_cast<u8>('\n'), now);
  }
  void cycle() {
    now += c.loop_period_us();
    c.link_activity(now);  // the bench is the host, always there
    c.step(now);
  }
};

template <typename T>
void BM_LingxtendControllerCycle(benchmark::State& state) {
  ControllerRig<T> rig;
  bool to_b = true;
  for (auto _ : state) {
    if (rig.c.status().state == protocol::State::Idle) {
      rig.send(to_b ? "move 580 200 400" : "move 300 200 400");
      to_b = !to_b;
    }
    rig.cycle();
    benchmark::DoNotOptimize(rig.hal.last);
  }
  if (rig.c.status().state == protocol::State::Alarm) state.SkipWithError("the controller alarmed");
}
BENCHMARK(BM_LingxtendControllerCycle<double>)->Name("lingxtend controller cycle<double> (move A<->B)");
BENCHMARK(BM_LingxtendControllerCycle<float>)->Name("lingxtend controller cycle<float> (move A<->B)");

// One TPDO1-sized frame to its SLCAN line and back.
void BM_SlcanRoundTrip(benchmark::State& state) {
  can::Frame f{};
  f.id = 0x183;
  f.dlc = 7;
  const u8 bytes[7] = {0x37, 0x06, 0x08, 0x12, 0x34, 0x56, 0x78};
  std::memcpy(f.data, bytes, sizeof bytes);
  can::slcan::Line line{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    can::slcan::encode(f, line);
    const auto d = can::slcan::decode(line.view());
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_SlcanRoundTrip)->Name("slcan frame encode + decode");

// The whole virtual arm in simulated time, moving A <-> B: simulated seconds per wall second
// in the counter `realtime_x`.
void BM_VirtualLingxtend(benchmark::State& state) {
  sim::VirtualLingxtendOptions o;
  o.calibrated = true;
  sim::VirtualLingxtend arm(o);
  constexpr double k_chunk_s = 0.1;
  bool to_b = true;
  double simulated_s = 0;
  for (auto _ : state) {
    if (arm.controller().status().state == protocol::State::Idle) {
      arm.send_line(to_b ? "move 580 200 400" : "move 300 200 400");
      to_b = !to_b;
    }
    arm.run_for(k_chunk_s);
    arm.take_output();
    simulated_s += k_chunk_s;
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  if (arm.controller().status().state == protocol::State::Alarm) {
    state.SkipWithError("the virtual arm alarmed");
  }
}
BENCHMARK(BM_VirtualLingxtend)->Name("virtual lingxtend, 0.1 s simulated (1 kHz loop, 5 ms sync)")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tendril::bench
