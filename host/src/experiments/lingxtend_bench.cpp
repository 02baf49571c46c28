// The LingXtend experiments' bench (lingxtend_bench.hpp).
#include "lingxtend_bench.hpp"

#include <cmath>
#include <sstream>

#include "tendril/arms/lingxtend.hpp"

namespace tendril::host::experiments::lx {

namespace {

sim::VirtualLingxtendOptions bench_options(double loop_hz, std::uint32_t sync_us) {
  sim::VirtualLingxtendOptions o;
  o.loop_hz = loop_hz;
  o.sync_period_us = sync_us;
  o.bus_path = sim::LxBusPath::Simulated;
  o.calibrated = true;
  return o;
}

Vec3d tip_of(const ::tendril::lingxtend::Model<double>& m, const std::array<double, 6>& q) {
  ::tendril::lingxtend::Inputs<double> in{};
  for (std::size_t i = 0; i < 6; ++i) in[i] = q[i];
  const Vec3<double> p = ::tendril::lingxtend::forward(m, in).p_m;
  return Vec3d{p[0], p[1], p[2]};
}

std::string last_final(const std::string& out) {
  std::istringstream in(out);
  std::string found;
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && (l.back() == '\r' || l.back() == '\n')) l.pop_back();
    if (l == "ok" || l.rfind("error", 0) == 0) found = l;
  }
  return found;
}

}  // namespace

LxBench::LxBench(double loop_hz, std::uint32_t sync_us) : arm_(bench_options(loop_hz, sync_us)) {
  arm_.on_cycle([this](const sim::LxCycleView& v) { on_cycle(v); });
}

void LxBench::on_cycle(const sim::LxCycleView& v) {
  if (v.controller.state() == protocol::State::Alarm && alarm_.empty()) {
    alarm_ = std::string("alarm ") + status_name(v.controller.fault().status) + ": " +
             arm_.master().last_fault_message();
  }
  if (!rec_ || !v.bus) return;
  Sample s;
  s.t_s = static_cast<double>(v.time_us) * 1e-6;
  for (u8 i = 0; i < 6; ++i) {
    const auto& st = v.bus->drive(i).servo().state();
    s.q_true[i] = st.load_position;
    s.qd_true[i] = st.load_velocity;
    s.q_meas[i] = v.controller.measured()[i];
    s.q_set[i] = v.controller.setpoint()[i];
    s.qd_set[i] = v.controller.setpoint_rate()[i];
  }
  s.tip_true = tip_of(v.controller.model(), s.q_true);
  s.tip_set = tip_of(v.controller.model(), s.q_set);
  s.state = static_cast<int>(v.controller.state());
  rec_->push_back(s);
}

std::string LxBench::send(const std::string& line) {
  arm_.take_output();
  arm_.send_line(line);
  for (int i = 0; i < 1000; ++i) {
    const std::string f = last_final(arm_.pending_output());
    if (!f.empty()) return f;
    arm_.run_for(0.001);
  }
  return "no reply";
}

void LxBench::must(const std::string& line) {
  const std::string r = send(line);
  if (r != "ok") throw ExperimentError("'" + line + "' answered '" + r + "'");
}

std::string LxBench::run_until_done(double max_s) {
  alarm_.clear();
  for (double t = 0; t < max_s; t += 0.005) {
    arm_.run_for(0.005);
    if (!alarm_.empty()) return alarm_;
    if (arm_.controller().state() != protocol::State::Moving) return "";
  }
  return "did not finish within " + std::to_string(max_s) + " s";
}

std::array<double, 6> LxBench::true_inputs() {
  std::array<double, 6> q{};
  arm_.with_bus([&](sim::lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 6; ++i) q[i] = bus.drive(i).servo().state().load_position;
  });
  return q;
}

Vec3d LxBench::true_tip() {
  return tip_of(arm_.controller().model(), true_inputs());
}

std::array<double, 6> LxBench::mean_inputs(double s) {
  std::array<double, 6> sum{};
  int n = 0;
  for (double t = 0; t < s; t += 0.001, ++n) {
    arm_.run_for(0.001);
    const std::array<double, 6> q = true_inputs();
    for (std::size_t i = 0; i < 6; ++i) sum[i] += q[i];
  }
  for (double& v : sum) v /= n > 0 ? n : 1;
  return sum;
}

Vec3d LxBench::mean_tip(double s) {
  return tip_of(arm_.controller().model(), mean_inputs(s));
}

}  // namespace tendril::host::experiments::lx
