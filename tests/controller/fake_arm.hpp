// A rig that runs the worm-arm controller on the fake HAL and plant of worm_fake_hal.hpp.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "tendril/controller/worm_controller.hpp"
#include "worm_fake_hal.hpp"

namespace tendril::controller::test {

// The controller on the fake plant with a clock and a host that keeps the link alive.
template <typename T>
struct Rig {
  FakeHal hal;
  WormController<T, FakeHal> ctl{hal};
  std::uint32_t now = 0;
  bool host_alive = true;  // send '?' every 100 ms
  std::uint32_t last_poll = 0;
  std::vector<protocol::Event<T>> events;

  explicit Rig(std::uint32_t start_us = 0) : now(start_us) {}

  void begin() {
    ctl.begin(now);
    last_poll = now;
    drain();
  }

  void drain() {
    protocol::Event<T> e;
    while (ctl.poll_event(e)) events.push_back(e);
  }

  // One loop period: the plant moves under the last commands, then the controller cycles.
  void cycle() {
    const std::uint32_t p = ctl.loop_period_us();
    hal.advance(p * 1e-6);
    now += p;
    if (host_alive && now - last_poll >= 100000u) {
      ctl.realtime(protocol::Realtime::StatusQuery, now);
      last_poll = now;
    }
    ctl.step(now);
    drain();
  }

  void run(double seconds) {
    const long n = std::lround(seconds * 1e6 / ctl.loop_period_us());
    for (long k = 0; k < n; ++k) cycle();
  }

  // Runs until pred() holds or `limit_s` passes; returns whether it held.
  template <typename F>
  bool run_until(F pred, double limit_s) {
    const long n = std::lround(limit_s * 1e6 / ctl.loop_period_us());
    for (long k = 0; k < n; ++k) {
      if (pred()) return true;
      cycle();
    }
    return pred();
  }

  protocol::Reply<T> send(protocol::Verb v, std::initializer_list<double> args = {},
                          u8 selector = 0, i8 direction = 0, const char* name = "") {
    protocol::Request<T> r{};
    r.verb = v;
    r.selector = selector;
    r.direction = direction;
    r.argc = 0;
    for (double a : args) r.arg[r.argc++] = static_cast<T>(a);
    for (usize i = 0; name[i] != 0 && i < protocol::k_max_name; ++i) r.name[i] = name[i];
    const protocol::Reply<T> rep = ctl.handle(r, now);
    drain();
    return rep;
  }

  protocol::Reply<T> set(const char* name, double value) {
    return send(protocol::Verb::Set, {value}, 0, 0, name);
  }

  // Power-up, a moment at rest, calibration at the canonical posture.
  void calibrated() {
    begin();
    run(0.15);
    send(protocol::Verb::Calibrate);
  }

  bool idle() const { return ctl.state() == protocol::State::Idle; }

  long count(protocol::EventKind k) const {
    long n = 0;
    for (const auto& e : events) n += e.kind == k;
    return n;
  }

  // Measured endpoint (m) from the plant's true axis angles.
  Vec3<double> true_endpoint() const {
    const auto m = worm3dof::default_model<double>();
    const Vec3<double> a{{hal.axis[0].theta, hal.axis[1].theta, hal.axis[2].theta}};
    return worm3dof::forward(m, worm3dof::joints_from_control(m, worm3dof::control_from_axis(a)))
        .p_m;
  }
};

using Scalars = ::testing::Types<float, double>;

}  // namespace tendril::controller::test
