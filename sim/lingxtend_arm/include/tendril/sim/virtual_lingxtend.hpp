// The virtual LingXtend arm: the PC controller of the 6-DOF hybrid arm, its CANopen servo-bus
// master and the six simulated CiA 402 drives with their physics, behind the LingXtend line
// protocol, in the arm's own time.
//
//   bytes in --> protocol::Session<lx::Grammar> --> LingxtendController<double, ServoBusMaster>
//                                                      | ServoHal: setpoints, feedback, faults
//   bytes out <-- lines                                v
//                                                 can::ServoBusMaster (SYNC + PDOs)
//                                                      | can::Bus
//            BusPath::Simulated: the simulated bus in-process, in simulated time
//            BusPath::SlcanPty:  can::SlcanBus on a pty <-> the emulated SLCAN adapter
//                                (sim/lingxtend/slcan_adapter.hpp) <-> the simulated bus,
//                                through the kernel: the hardware path, in wall time
//                                                      v
//                                 six virtual drives (sim/lingxtend/drive.hpp), the wire
//
// Simulated: advance_to(t) runs every control cycle due up to t (the controller's loop_hz,
// 1 kHz by default, 60 Hz for the paper's loop); before each cycle the bus, its drives and
// their axes run up to the cycle's time, so controller, master syncs (at the master's sync
// period) and physics stay in lock-step. Nothing reads a clock: a run is reproducible and goes
// faster than real time. SlcanPty: the adapter's thread runs the bus at the wall clock (as a
// real bus runs), the controller's cycles run when advance_to() is called (the DeviceServer of
// tendril-sim paces them to the wall clock), and frames go through the pty as through a USB
// adapter.
//
// The mobile base (sim/lingxtend/mobile_base.hpp): with feed_base the arm's odometry is
// simulated, the base's pose sent to the controller as `base X Y YAW` every base_update_us, as
// a chassis would send it.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "tendril/arms/lingxtend.hpp"
#include "tendril/can/servo_bus_master.hpp"
#include "tendril/controller/lingxtend_controller.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/lingxtend_grammar.hpp"
#include "tendril/protocol/session.hpp"
#include "tendril/sim/lingxtend/mobile_base.hpp"
#include "tendril/sim/lingxtend/servo_params.hpp"
#include "tendril/sim/lingxtend/simulated_bus.hpp"

namespace tendril::sim {

namespace lingxtend {
class SlcanAdapter;
}  // namespace lingxtend

using LxController = controller::LingxtendController<double, can::ServoBusMaster>;

// How the master reaches the drives.
enum class LxBusPath {
  Simulated,  // the simulated bus as the master's can::Bus, in simulated time
  SlcanPty,   // SlcanBus through a pty to the emulated SLCAN adapter, in wall time
};

struct VirtualLingxtendOptions {
  LxBusPath bus_path = LxBusPath::Simulated;
  std::string slcan_link;             // SlcanPty: a symlink to the adapter's pty ("" none)
  std::uint32_t bitrate = 1'000'000;  // bit/s
  // The master's sync period (us); 0 picks 5 ms in-process (the shortest a 1 Mbit/s bus
  // carries with margin, docs/servo_bus.md) and the paper's 1/60 s through the pty, where a
  // PC's scheduling and the USB link's latency add up to several milliseconds and a drive is
  // declared silent after 3 sync periods without its TPDO.
  std::uint32_t sync_period_us = 0;
  // The drives' SYNC watchdog (us; a drive without SYNC for this long faults with 0x8130);
  // 0 picks the drives' 100 ms in-process and 500 ms through the pty, where the PC running
  // both ends is not a real-time system.
  std::uint64_t drive_sync_timeout_us = 0;
  // The drives' consumer time of the master's heartbeat (ms, can::MasterConfig::comm_loss_ms);
  // 0 picks 100 ms in-process and 300 ms through the pty.
  std::uint16_t drive_comm_loss_ms = 0;
  std::array<lingxtend::ServoParams, 6> servos = default_servos();
  // Where the drives power up (m, rad): the controller's reference pose, so that `calibrate`
  // with no arguments learns offsets of a few encoder counts.
  ::tendril::lingxtend::Inputs<double> power_up = controller::lingxtend_reference_pose<double>();
  bool calibrated = false;  // start calibrated (`calibrate` at the power-up pose)
  double loop_hz = 0;       // the controller's loop rate (0: its default, 1000 Hz)
  lingxtend::MobileBase base{};
  bool feed_base = false;                // send the base's pose to the controller
  std::uint32_t base_update_us = 20000;  // how often (us)
  std::chrono::milliseconds bring_up_timeout{500};
  std::size_t max_output = 1 << 20;  // bytes of output held for a reader (older lines dropped)

  static std::array<lingxtend::ServoParams, 6> default_servos();
};

// One control cycle as a recorder sees it, after the controller's step. `bus` is the
// simulated bus (its drives' true positions) only on the Simulated path, else nullptr.
struct LxCycleView {
  u64 time_us;
  const LxController& controller;
  const lingxtend::SimulatedBus* bus;
  lingxtend::BasePose base;
};

class VirtualLingxtend : public link::Device {
 public:
  // Builds the bus and the drives, brings the bus up (std::runtime_error with the master's
  // sentence when it fails), powers the controller up and runs until every drive is enabled
  // (on the SlcanPty path, in wall time); now_us() tells how long that took.
  explicit VirtualLingxtend(VirtualLingxtendOptions options = {});
  ~VirtualLingxtend() override;
  VirtualLingxtend(const VirtualLingxtend&) = delete;
  VirtualLingxtend& operator=(const VirtualLingxtend&) = delete;

  // --- link::Device ---
  void feed(const char* bytes, std::size_t n, u64 now_us) override;
  void tick(u64 now_us) override { advance_to(now_us); }
  std::size_t drain(char* out, std::size_t cap) override;

  // Runs every control cycle due up to now_us (us since power-up); never goes back in time.
  // On the SlcanPty path a call more than two loop periods late runs one cycle, late, instead
  // of all the missed ones (their SYNCs would reach the wall-clock bus in one burst). Only
  // the bytes fed count as the host's activity (the controller's link timeout).
  void advance_to(u64 now_us);
  // Runs for dt_s with the caller as the host: the link counts as alive on every cycle.
  void run_for(double dt_s);
  u64 now_us() const { return now_us_; }

  void send_line(const std::string& line);
  const std::string& pending_output() const { return out_; }
  // Takes all output so far.
  std::string take_output();

  void on_cycle(std::function<void(const LxCycleView&)> f) { on_cycle_ = std::move(f); }

  // Runs `f` on the simulated bus (fault injection, inspection): directly on the Simulated
  // path, with the adapter's thread held off on the SlcanPty path.
  void with_bus(const std::function<void(lingxtend::SimulatedBus&)>& f);
  // The SLCAN adapter's pty (SlcanPty path), "" otherwise.
  std::string slcan_path() const;
  // Every drive in "operation enabled" (read from the simulated drives).
  bool all_enabled();

  // The base's pose now, and the tool tip in the world (m): the base's pose applied to the
  // forward kinematics of the measured inputs.
  lingxtend::BasePose base_pose() const;
  Vec3<double> world_tip() const;

  LxController& controller() { return *controller_; }
  const LxController& controller() const { return *controller_; }
  can::ServoBusMaster& master() { return *master_; }
  const can::Bus& can_bus() const { return *can_bus_; }
  const VirtualLingxtendOptions& options() const { return options_; }

 private:
  struct Sink {
    VirtualLingxtend* arm;
    void write(const char* s, usize n);
  };
  using LxSession = protocol::Session<double, LxController, Sink, protocol::lx::Grammar<double>>;

  void cycle();
  // Runs the arm (in simulated time, or paced to the wall clock on the SlcanPty path) until
  // done() or for max_s; done()'s last verdict.
  bool settle_until(const std::function<bool()>& done, double max_s);
  void feed_base(u32 t);
  void run_bus_to(u64 now_us);
  double base_time_s(u64 now_us) const { return static_cast<double>(now_us) * 1e-6; }

  VirtualLingxtendOptions options_;
  std::unique_ptr<lingxtend::SimulatedBus> sim_bus_;
  std::unique_ptr<lingxtend::SlcanAdapter> adapter_;
  std::unique_ptr<can::Bus> slcan_bus_;
  can::Bus* can_bus_ = nullptr;
  std::unique_ptr<can::ServoBusMaster> master_;
  std::unique_ptr<LxController> controller_;
  Sink sink_{this};
  std::unique_ptr<LxSession> session_;
  std::string out_;
  u64 now_us_ = 0;
  u64 next_cycle_us_ = 0;
  u64 next_base_us_ = 0;
  u64 bus_offset_us_ = 0;  // Simulated: the bus's time at controller power-up
  bool host_here_ = false;  // run_for(): the caller is the host, alive every cycle
  std::function<void(const LxCycleView&)> on_cycle_;
};

}  // namespace tendril::sim
