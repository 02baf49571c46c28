// The virtual worm-drive arm: the controller that runs on the Arduino Mega, running on the PC
// against the simulated drive train, behind the same line protocol a real board speaks.
//
//   bytes in --> protocol::Session --> controller::WormController<double, PlantHal>
//                                           | HAL: encoder counts, currents, bridges, servo, EEPROM
//   bytes out <-- lines                     v
//                                       sim::Plant (motors, worms, belts, links, loads)
//
// Time is the arm's own: advance_to(t) runs every control cycle due up to t (the controller's
// loop_hz, 1 kHz by default, 100 Hz for the paper's loop) and integrates the plant between
// cycles with the bridge commands of the last one held, as the PWM timers hold them on the
// board. Nothing reads a clock, so a run is reproducible and can go faster than real time;
// tendril-sim paces it to the wall clock. As a link::Device it plugs into the DeviceServer
// (a pty, in real time) and into InProcessStream (simulated time, for the CLI and tests).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tendril/controller/worm_controller.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/port/types.hpp"
#include "tendril/protocol/session.hpp"
#include "tendril/sim/plant_hal.hpp"

namespace tendril::sim {

using ArmController = controller::WormController<double, PlantHal>;

struct VirtualArmOptions {
  PlantParams plant = paper_plant_params();
  std::vector<u8> eeprom;   // stored-parameter image to power up with (empty: erased EEPROM)
  bool calibrated = false;  // start calibrated at the canonical posture (no `calibrate` needed)
  // The reply buffer (bytes): while it holds this much output nobody has taken, the arm takes
  // no input and pushes no status reports or events (they wait), as the board does while its
  // transmit ring is full; nothing is dropped. A reply may take it past this by one reply.
  std::size_t output_capacity = 1 << 16;
};

// One control cycle as the recorder sees it: after the controller's step and before the
// plant moves on.
struct CycleView {
  u64 time_us;
  const ArmController& controller;
  const Plant& plant;
};

class VirtualArm : public link::Device {
 public:
  explicit VirtualArm(VirtualArmOptions options = {});
  ~VirtualArm() override;
  VirtualArm(const VirtualArm&) = delete;
  VirtualArm& operator=(const VirtualArm&) = delete;

  // --- link::Device ---
  // Takes bytes until the reply buffer is full (output_capacity); returns how many.
  std::size_t feed(const char* bytes, std::size_t n, u64 now_us) override;
  void tick(u64 now_us) override { advance_to(now_us); }
  std::size_t drain(char* out, std::size_t cap) override;
  // The emergency stop, feed hold and resume act even while the reply buffer is full.
  bool urgent(char byte) const override;
  void feed_urgent(char byte, u64 now_us) override;

  // Runs every control cycle due up to now_us (us since power-up); never goes back in time.
  void advance_to(u64 now_us);
  // Runs for dt seconds of arm time.
  void run_for(double dt_s);
  // Arm time (us since power-up) and the next control cycle's time.
  u64 now_us() const { return now_us_; }
  u64 next_cycle_us() const { return next_cycle_us_; }

  // Sends one line (the newline is added) as if the host had typed it, whatever the reply
  // buffer holds.
  void send_line(const std::string& line);
  // Output not yet drained, without draining it.
  const std::string& pending_output() const { return out_; }
  bool has_output() const { return !out_.empty(); }
  // Takes all output so far.
  std::string take_output() { return std::exchange(out_, std::string()); }
  // True while the reply buffer is full (see output_capacity).
  bool output_full() const { return out_.size() >= options_.output_capacity; }

  // A reset of the controller board (the reset button, or the watchdog): the controller starts
  // again from power-up with its stored parameters; the plant and its EEPROM carry on.
  void restart_controller();

  // Called after every control cycle (for recording); pass nullptr to stop.
  void on_cycle(std::function<void(const CycleView&)> f) { on_cycle_ = std::move(f); }

  ArmController& controller() { return *controller_; }
  const ArmController& controller() const { return *controller_; }
  Plant& plant() { return hal_.plant(); }
  const Plant& plant() const { return hal_.plant(); }
  PlantHal& hal() { return hal_; }

 private:
  struct Sink {
    VirtualArm* arm;
    void write(const char* s, usize n);
  };
  using ArmSession = protocol::Session<double, ArmController, Sink>;

  void boot();
  void cycle();

  VirtualArmOptions options_;
  PlantHal hal_;
  Sink sink_{this};
  std::unique_ptr<ArmController> controller_;
  std::unique_ptr<ArmSession> session_;
  std::string out_;
  u64 now_us_ = 0;         // the plant's time
  u64 next_cycle_us_ = 0;  // when the next control cycle runs
  std::function<void(const CycleView&)> on_cycle_;
};

}  // namespace tendril::sim
