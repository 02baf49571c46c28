// The test bench of the experiments: one virtual worm-drive arm (the real controller on the
// simulated plant, sim/virtual_arm), driven by protocol lines as a host would drive the board,
// and recorded at the control rate through VirtualArm::on_cycle, not through the text link.
//
// Every control cycle gives one CycleRecord: what the controller commands and believes (its
// endpoint target, its axis setpoints, the axes as its encoders give them, its voltages and
// collision residuals) beside what the plant really does (the endpoint and axes from its true
// state, currents, contact forces). The plant's state at a cycle is the state the controller
// has just read, before the plant moves on with the new bridge commands.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tendril/host/experiments/metrics.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::host::experiments {

// The controller refused a line the experiment depends on (a setup `set`, a move that should
// be feasible): the experiment cannot go on. The message names the line and the reply.
class ExperimentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One control cycle, SI units. Axis indices 0..2 are drive axes 1..3.
struct CycleRecord {
  double t_s = 0;  // arm time since power-up
  protocol::State state = protocol::State::Uncalibrated;
  int fault_code = 0;     // the latched alarm's code, 0 for none
  Vec3d target_m{};       // the controller's endpoint target this cycle
  Vec3d true_m{};         // the plant's endpoint (its true state)
  Vec3d encoder_m{};      // the endpoint as the controller sees it: FK of its encoder axes
  Vec3d true_m_s{};       // the plant's endpoint velocity
  Vec3d axis_set_rad{};   // the controller's drive-axis setpoints
  Vec3d axis_enc_rad{};   // the drive axes from the encoders (the gearbox side of the belts)
  Vec3d axis_true_rad{};  // the joint pulleys (the plant's true axes)
  Vec3d axis_true_rad_s{};
  Vec3d motor_v{};      // the voltages the controller commands (0 with the outputs off)
  Vec3d current_a{};    // armature currents
  Vec3d motor_rad_s{};  // motor shaft speeds
  Vec3d residual_v{};   // the collision monitor's filtered residuals
  Vec3d contact_n{};    // the obstacles' force on the endpoint
  bool supply_on = true;
};

// The outcome of running until a motion ends.
enum class RunEnd {
  Complete,  // event motion_complete
  Alarm,     // event alarm (the line is in Bench::last_alarm())
  Timeout,   // neither within the time allowed
};

class Bench {
 public:
  // A calibrated arm at rest in the calibration posture on a plant with these parameters.
  explicit Bench(const sim::PlantParams& plant = sim::paper_plant_params());
  ~Bench();
  Bench(const Bench&) = delete;
  Bench& operator=(const Bench&) = delete;

  sim::VirtualArm& arm() { return *arm_; }
  sim::Plant& plant() { return arm_->plant(); }
  double now_s() const;
  double period_s() const;  // the controller's loop period now

  // Sends one line and returns its final reply ("ok" or "error CODE NAME: MESSAGE").
  std::string send(const std::string& line);
  // Sends a line that must be accepted; throws ExperimentError naming the line and the reply.
  void send_ok(const std::string& line);

  // Runs the arm for dt seconds of its time.
  void run_for(double dt_s);
  // Runs until the next motion_complete or alarm event, at most timeout_s.
  RunEnd run_until_done(double timeout_s);

  // Recording (on from the start). Records are kept until clear_records().
  void set_recording(bool on) { recording_ = on; }
  const std::vector<CycleRecord>& records() const { return records_; }
  void clear_records() { records_.clear(); }

  // Every event line seen so far, in order, and the last alarm event ("" if none).
  const std::vector<std::string>& events() const { return events_; }
  const std::string& last_alarm() const { return last_alarm_; }
  // The last status line the arm sent ("" if none).
  const std::string& last_status() const { return last_status_; }
  // A parameter's value as `get NAME` reports it; throws ExperimentError if it is refused.
  double param(const std::string& name);

 private:
  void record(const sim::CycleView& v);
  void collect_output();

  std::unique_ptr<sim::VirtualArm> arm_;
  std::vector<CycleRecord> records_;
  bool recording_ = true;
  std::string partial_;               // output not yet ending in a newline
  std::vector<std::string> replies_;  // final replies not yet taken
  std::vector<std::string> events_;
  std::string last_alarm_;
  std::string last_status_;
  std::string last_param_;
  std::size_t events_taken_ = 0;  // events run_until_done has looked at
};

// The code of an "error CODE ..." or "event alarm CODE ..." line, 0 for anything else.
int line_code(const std::string& line);

}  // namespace tendril::host::experiments
