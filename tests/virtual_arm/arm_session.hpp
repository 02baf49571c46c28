// A host session with the virtual arm in simulated time, for the end-to-end tests: lines in,
// lines out, a host that keeps the link alive, and what the tests measure on every cycle.
//
// ArmSession wraps a VirtualArm (the controller on the drive-train plant behind the line
// protocol). send() types one line and returns the lines that came back within 2 ms (the
// reply first); run() lets the arm run, sending '?' every 50 ms as a polling host does (the
// link watchdog needs it while the arm moves) unless the host is told to be silent. Every
// cycle records the collision residuals, and while the arm tracks a stored shape the distance
// between the commanded endpoint and the plant's true endpoint (m).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tendril/sim/virtual_arm.hpp"

namespace tendril::sim::test {

inline VirtualArmOptions options(bool calibrated) {
  VirtualArmOptions o;
  o.calibrated = calibrated;
  return o;
}

inline double norm3(const Vec3<double>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

class ArmSession {
 public:
  explicit ArmSession(double payload_kg = 0, bool calibrated = true) : arm_(options(calibrated)) {
    arm_.plant().set_payload_kg(payload_kg);
    arm_.on_cycle([this](const CycleView& v) { record(v); });
    collect();
  }

  VirtualArm& arm() { return arm_; }
  Plant& plant() { return arm_.plant(); }
  const PlantState& state() const { return arm_.plant().state(); }
  ArmController& controller() { return arm_.controller(); }
  double now_s() const { return static_cast<double>(arm_.now_us()) * 1e-6; }

  // Types `line`, runs 2 ms, returns the lines that came back (the reply first).
  std::vector<std::string> send(const std::string& line) {
    const std::size_t from = lines_.size();
    arm_.send_line(line);
    arm_.run_for(0.002);
    collect();
    return std::vector<std::string>(lines_.begin() + static_cast<long>(from), lines_.end());
  }

  // The final reply to `line`: "ok" or "error CODE ...".
  std::string reply(const std::string& line) {
    for (const std::string& l : send(line)) {
      if (l == "ok" || l.rfind("error", 0) == 0) return l;
    }
    return "";
  }

  // Real-time bytes ('!', '~', '?', 0x18).
  void realtime(char c) {
    arm_.feed(&c, 1, arm_.now_us());
    collect();
  }

  // Runs for `seconds`, the host polling every 50 ms unless silent.
  void run(double seconds) {
    const double end = now_s() + seconds;
    while (now_s() < end - 1e-9) {
      if (!silent) realtime('?');
      arm_.run_for(std::min(0.05, end - now_s()));
      collect();
    }
  }

  // Runs until a line starting with `prefix` arrives (true) or `limit_s` has passed.
  bool run_until(const std::string& prefix, double limit_s) {
    const std::size_t from = lines_.size();
    const double end = now_s() + limit_s;
    while (now_s() < end) {
      run(0.05);
      for (std::size_t i = from; i < lines_.size(); ++i) {
        if (lines_[i].rfind(prefix, 0) == 0) return true;
      }
    }
    return false;
  }

  // The last alarm event ("event alarm CODE NAME: ..."), or "".
  std::string last_alarm() const {
    for (auto it = lines_.rbegin(); it != lines_.rend(); ++it) {
      if (it->rfind("event alarm", 0) == 0) return *it;
    }
    return "";
  }
  long count(const std::string& prefix) const {
    return std::count_if(lines_.begin(), lines_.end(),
                         [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
  }

  // No bridge drives: no armature current on any motor.
  bool bridges_off() const {
    for (const AxisState& a : state().axis) {
      if (a.current_a != 0 || a.mean_current_a != 0) return false;
    }
    return true;
  }
  bool motors_still() const {
    for (const AxisState& a : state().axis) {
      if (a.motor_rad_s != 0) return false;
    }
    return true;
  }

  // Measurements since the last reset_stats().
  void reset_stats() {
    peak_residual_v = 0;
    sum_sq_m2 = 0;
    samples = 0;
    max_error_m = 0;
  }
  double rmse_mm() const { return samples > 0 ? std::sqrt(sum_sq_m2 / samples) * 1e3 : 0.0; }
  double max_error_mm() const { return max_error_m * 1e3; }

  bool silent = false;         // the host sends nothing (link watchdog tests)
  double peak_residual_v = 0;  // largest |collision residual| of any motor
  double sum_sq_m2 = 0;        // squared endpoint errors while tracking
  long samples = 0;
  double max_error_m = 0;
  std::vector<std::string> lines_;  // everything the arm sent

 private:
  void collect() {
    char buf[4096];
    for (std::size_t n; (n = arm_.drain(buf, sizeof buf)) > 0;) pending_.append(buf, n);
    std::size_t start = 0;
    for (std::size_t nl; (nl = pending_.find('\n', start)) != std::string::npos; start = nl + 1) {
      std::string l = pending_.substr(start, nl - start);
      if (!l.empty() && l.back() == '\r') l.pop_back();
      lines_.push_back(l);
    }
    pending_.erase(0, start);
  }

  void record(const CycleView& v) {
    for (usize i = 0; i < 3; ++i) {
      peak_residual_v = std::max(peak_residual_v, std::fabs(v.controller.collision_residual_v(i)));
    }
    if (v.controller.state() == protocol::State::Tracking) {
      const double e = norm3(v.controller.endpoint_target_m() - v.plant.state().endpoint_m);
      sum_sq_m2 += e * e;
      ++samples;
      max_error_m = std::max(max_error_m, e);
    }
  }

  VirtualArm arm_;
  std::string pending_;
};

}  // namespace tendril::sim::test
