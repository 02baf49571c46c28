// The experiments' bench (bench.hpp): a calibrated virtual arm, its lines and its records.
#include "tendril/host/experiments/bench.hpp"

#include <cstdlib>

#include "tendril/arms/worm3dof_drive.hpp"

namespace tendril::host::experiments {

namespace {

Vec3d v3(const Vec3<double>& v) {
  return {v[0], v[1], v[2]};
}

bool starts_with(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

}  // namespace

int line_code(const std::string& line) {
  const char* rest = nullptr;
  if (starts_with(line, "error ")) rest = line.c_str() + 6;
  if (starts_with(line, "event alarm ")) rest = line.c_str() + 12;
  return rest ? std::atoi(rest) : 0;
}

Bench::Bench(const sim::PlantParams& plant) {
  sim::VirtualArmOptions o;
  o.plant = plant;
  o.calibrated = true;
  arm_ = std::make_unique<sim::VirtualArm>(o);
  arm_->on_cycle([this](const sim::CycleView& v) { record(v); });
  collect_output();  // the boot event
}

Bench::~Bench() {
  arm_->on_cycle(nullptr);
}

double Bench::now_s() const {
  return static_cast<double>(arm_->now_us()) * 1e-6;
}

double Bench::period_s() const {
  return static_cast<double>(arm_->controller().loop_period_us()) * 1e-6;
}

void Bench::record(const sim::CycleView& v) {
  if (!recording_) return;
  const sim::ArmController& c = v.controller;
  const sim::PlantState& s = v.plant.state();
  static const worm3dof::Model<double> model = worm3dof::default_model<double>();
  CycleRecord r;
  r.t_s = static_cast<double>(v.time_us) * 1e-6;
  r.state = c.state();
  r.fault_code = c.state() == protocol::State::Alarm ? static_cast<int>(c.fault().status) : 0;
  r.target_m = v3(c.endpoint_target_m());
  r.true_m = v3(s.endpoint_m);
  const Vec3<double>& a = c.axis_measured_rad();
  r.encoder_m = v3(
      worm3dof::forward(model, worm3dof::joints_from_control(model, worm3dof::control_from_axis(a)))
          .p_m);
  r.true_m_s = v3(s.endpoint_m_s);
  r.axis_set_rad = v3(c.axis_setpoint_rad());
  r.axis_enc_rad = v3(a);
  for (std::size_t i = 0; i < 3; ++i) {
    r.axis_true_rad[i] = s.axis[i].axis_rad;
    r.axis_true_rad_s[i] = s.axis[i].axis_rad_s;
    r.current_a[i] = s.axis[i].current_a;
    r.motor_rad_s[i] = s.axis[i].motor_rad_s;
    r.residual_v[i] = c.collision_residual_v(i);
  }
  r.motor_v = v3(c.motor_voltage_v());
  r.contact_n = v3(s.contact_force_n);
  r.supply_on = s.supply_on;
  records_.push_back(r);
}

void Bench::collect_output() {
  char buf[4096];
  for (std::size_t n; (n = arm_->drain(buf, sizeof buf)) > 0;) partial_.append(buf, n);
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string l = partial_.substr(start, nl - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (starts_with(l, "ok") || starts_with(l, "error")) {
      replies_.push_back(l);
    } else if (starts_with(l, "event")) {
      events_.push_back(l);
      if (starts_with(l, "event alarm")) last_alarm_ = l;
    } else if (starts_with(l, "status")) {
      last_status_ = l;
    } else if (starts_with(l, "param ")) {
      last_param_ = l;
    }
  }
  partial_.erase(0, start);
}

std::string Bench::send(const std::string& line) {
  collect_output();
  replies_.clear();
  arm_->send_line(line);
  collect_output();
  // Replies come within the line's own feed; a few cycles more cover anything that queues.
  for (int k = 0; k < 10 && replies_.empty(); ++k) {
    arm_->run_for(period_s());
    collect_output();
  }
  if (replies_.empty()) throw ExperimentError("no reply to '" + line + "'");
  const std::string r = replies_.back();
  replies_.clear();
  return r;
}

void Bench::send_ok(const std::string& line) {
  const std::string r = send(line);
  if (r != "ok") throw ExperimentError("the controller refused '" + line + "': " + r);
}

double Bench::param(const std::string& name) {
  last_param_.clear();
  send_ok("get " + name);
  // "param NAME VALUE UNIT [MIN, MAX]"
  const std::string prefix = "param " + name + " ";
  if (last_param_.rfind(prefix, 0) != 0)
    throw ExperimentError("'get " + name + "' gave no param line");
  return std::atof(last_param_.c_str() + prefix.size());
}

void Bench::run_for(double dt_s) {
  arm_->run_for(dt_s);
  collect_output();
}

RunEnd Bench::run_until_done(double timeout_s) {
  const double end = now_s() + timeout_s;
  events_taken_ = events_.size();
  while (now_s() < end) {
    arm_->run_for(0.005);
    collect_output();
    for (; events_taken_ < events_.size(); ++events_taken_) {
      const std::string& e = events_[events_taken_];
      if (starts_with(e, "event motion_complete")) {
        ++events_taken_;
        return RunEnd::Complete;
      }
      if (starts_with(e, "event alarm")) {
        ++events_taken_;
        return RunEnd::Alarm;
      }
    }
  }
  return RunEnd::Timeout;
}

}  // namespace tendril::host::experiments
