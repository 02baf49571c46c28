// The virtual LingXtend arm (virtual_lingxtend.hpp): the bus path, bring-up, the cycle order.
#include "tendril/sim/virtual_lingxtend.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "tendril/can/slcan_bus.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/sim/lingxtend/slcan_adapter.hpp"

namespace tendril::sim {

namespace {
// The controller takes a wrapping 32-bit microsecond clock.
u32 wrap_us(u64 t_us) {
  return static_cast<u32>(t_us & 0xffffffffu);
}

protocol::lx::Request<double> request(protocol::lx::Verb v) {
  protocol::lx::Request<double> r{};
  r.verb = v;
  return r;
}
}  // namespace

std::array<lingxtend::ServoParams, 6> VirtualLingxtendOptions::default_servos() {
  std::array<lingxtend::ServoParams, 6> p;
  for (int i = 0; i < 6; ++i) p[static_cast<std::size_t>(i)] = lingxtend::paper_servo_params(i);
  return p;
}

void VirtualLingxtend::Sink::write(const char* s, usize n) {
  arm->out_.append(s, n);
  if (arm->out_.size() > arm->options_.max_output) {
    // Nobody is reading: keep the newest output, from a line start.
    const std::size_t cut = arm->out_.size() - arm->options_.max_output / 2;
    const std::size_t nl = arm->out_.find('\n', cut);
    arm->out_.erase(0, nl == std::string::npos ? arm->out_.size() : nl + 1);
  }
}

VirtualLingxtend::VirtualLingxtend(VirtualLingxtendOptions options) : options_(std::move(options)) {
  std::array<lingxtend::ServoParams, 6> servos = options_.servos;
  for (std::size_t i = 0; i < 6; ++i) servos[i].initial_position = options_.power_up[i];
  lingxtend::BusConfig bc;
  bc.bitrate = options_.bitrate;
  const bool pty = options_.bus_path == LxBusPath::SlcanPty;
  if (options_.drive_sync_timeout_us != 0) {
    bc.drive_timing.sync_timeout_us = options_.drive_sync_timeout_us;
  } else if (pty) {
    bc.drive_timing.sync_timeout_us = 500'000;
  }
  sim_bus_ = std::make_unique<lingxtend::SimulatedBus>(servos, bc);

  if (pty) {
    adapter_ = std::make_unique<lingxtend::SlcanAdapter>(*sim_bus_, options_.slcan_link, 1.0);
    slcan_bus_ = can::SlcanBus::open(adapter_->client_path(), options_.bitrate);
    can_bus_ = slcan_bus_.get();
  } else {
    can_bus_ = sim_bus_.get();
  }

  can::MasterConfig mc;
  mc.sync_period = can::Microseconds{options_.sync_period_us != 0 ? options_.sync_period_us
                                     : pty                        ? 16667u
                                                                  : 5000u};
  mc.comm_loss_ms = options_.drive_comm_loss_ms != 0 ? options_.drive_comm_loss_ms
                    : pty                             ? 300
                                                      : canopen::lingxtend_bus::k_comm_loss_ms;
  master_ = std::make_unique<can::ServoBusMaster>(*can_bus_, mc);
  const can::MasterResult up = master_->bring_up(options_.bring_up_timeout);
  if (!up.ok()) {
    throw std::runtime_error("virtual LingXtend: bus bring-up on " + can_bus_->name() +
                             " failed: " + up.message);
  }
  if (options_.bus_path == LxBusPath::Simulated) bus_offset_us_ = sim_bus_->now_us();

  controller_ = std::make_unique<LxController>(*master_);
  session_ = std::make_unique<LxSession>(*controller_, sink_);
  if (options_.loop_hz > 0) {
    protocol::lx::Request<double> r = request(protocol::lx::Verb::Set);
    r.argc = 1;
    r.arg[0] = options_.loop_hz;
    const char name[] = "loop_hz";
    std::copy(name, name + sizeof(name), r.name);
    const protocol::Reply<double> reply = controller_->handle(r, 0);
    if (reply.status != Status::Ok) {
      throw std::invalid_argument("virtual LingXtend: loop_hz " + std::to_string(options_.loop_hz) +
                                  " refused: " + status_name(reply.status));
    }
  }
  controller_->begin(0);
  next_cycle_us_ = 0;
  next_base_us_ = 0;

  // The drives enable one CiA 402 step per sync: wait for all of them, so that the arm is
  // ready for commands when the constructor returns.
  if (!settle_until([this] { return all_enabled(); }, 2.0)) {
    std::string which;
    with_bus([&](lingxtend::SimulatedBus& bus) {
      for (u8 i = 0; i < 6; ++i) {
        const canopen::cia402::State st = bus.drive(i).state();
        if (st == canopen::cia402::State::OperationEnabled) continue;
        which += std::string(which.empty() ? "" : ", ") + "axis " + std::to_string(i + 1) + " " +
                 canopen::cia402::state_name(st);
      }
    });
    throw std::runtime_error(
        "virtual LingXtend: the drives did not all reach operation enabled within 2 s of "
        "bring-up on " +
        can_bus_->name() + " (" + which + "); the master: " + master_->last_fault_message());
  }
  // The controller reads the enabled statuswords: the next TPDOs, the next cycles.
  settle_until([] { return false; },
               3e-6 * (static_cast<double>(master_->config().sync_period.count()) +
                       static_cast<double>(controller_->loop_period_us())));
  if (options_.calibrated) {
    const protocol::Reply<double> reply =
        controller_->handle(request(protocol::lx::Verb::Calibrate), wrap_us(now_us_));
    if (reply.status != Status::Ok) {
      throw std::runtime_error(std::string("virtual LingXtend: calibration at power-up refused: ") +
                               status_name(reply.status));
    }
  }
}

bool VirtualLingxtend::settle_until(const std::function<bool()>& done, double max_s) {
  const u64 end_us = now_us_ + static_cast<u64>(max_s * 1e6);
  if (options_.bus_path == LxBusPath::Simulated) {
    while (now_us_ < end_us) {
      if (done()) return true;
      run_for(0.001);
    }
    return done();
  }
  // The bus runs on the wall clock: so does the controller.
  const auto wall0 = std::chrono::steady_clock::now();
  const u64 t0 = now_us_;
  while (now_us_ < end_us) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    const double dt_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0).count();
    advance_to(t0 + static_cast<u64>(dt_us));
  }
  return done();
}

VirtualLingxtend::~VirtualLingxtend() {
  session_.reset();
  controller_.reset();
  master_.reset();
  slcan_bus_.reset();  // closes the channel while the adapter still serves
  adapter_.reset();
}

void VirtualLingxtend::feed(const char* bytes, std::size_t n, u64 now_us) {
  advance_to(now_us);
  controller_->link_activity(wrap_us(now_us_));
  session_->receive(reinterpret_cast<const u8*>(bytes), n, wrap_us(now_us_));
}

void VirtualLingxtend::send_line(const std::string& line) {
  const std::string text = line + "\n";
  feed(text.data(), text.size(), now_us_);
}

std::size_t VirtualLingxtend::drain(char* out, std::size_t cap) {
  const std::size_t n = std::min(cap, out_.size());
  std::copy_n(out_.data(), n, out);
  out_.erase(0, n);
  return n;
}

std::string VirtualLingxtend::take_output() {
  std::string s;
  s.swap(out_);
  return s;
}

bool VirtualLingxtend::all_enabled() {
  bool all = true;
  with_bus([&](lingxtend::SimulatedBus& bus) {
    for (u8 i = 0; i < 6; ++i) {
      all = all && bus.drive(i).state() == canopen::cia402::State::OperationEnabled;
    }
  });
  return all;
}

void VirtualLingxtend::run_bus_to(u64 now_us) {
  if (options_.bus_path == LxBusPath::Simulated) sim_bus_->advance_to(now_us + bus_offset_us_);
}

void VirtualLingxtend::feed_base(u32 t) {
  const lingxtend::BasePose b = base_pose();
  protocol::lx::Request<double> r = request(protocol::lx::Verb::Base);
  r.argc = 3;
  r.arg[0] = b.x_m * 1e3;
  r.arg[1] = b.y_m * 1e3;
  r.arg[2] = math::rad_to_deg(b.yaw_rad);
  controller_->handle(r, t);
}

void VirtualLingxtend::cycle() {
  const u32 t = wrap_us(now_us_);
  if (options_.feed_base && now_us_ >= next_base_us_) {
    feed_base(t);
    next_base_us_ = now_us_ + std::max<u32>(1, options_.base_update_us);
  }
  if (host_here_) controller_->link_activity(t);
  controller_->step(t);
  session_->tick(t);
  if (on_cycle_) {
    on_cycle_(LxCycleView{now_us_, *controller_,
                          options_.bus_path == LxBusPath::Simulated ? sim_bus_.get() : nullptr,
                          base_pose()});
  }
  next_cycle_us_ = now_us_ + std::max<u32>(1, controller_->loop_period_us());
}

void VirtualLingxtend::advance_to(u64 now_us) {
  if (options_.bus_path == LxBusPath::SlcanPty &&
      next_cycle_us_ + 2 * controller_->loop_period_us() <= now_us) {
    // Late (the process was not scheduled): a real-time loop runs its next cycle now, it does
    // not race through the missed ones; the bus on the wall clock would see their SYNCs in a
    // burst and the drives' answers to none of them.
    next_cycle_us_ = now_us;
  }
  while (next_cycle_us_ <= now_us) {
    if (next_cycle_us_ > now_us_) now_us_ = next_cycle_us_;
    run_bus_to(now_us_);
    cycle();
  }
  if (now_us > now_us_) {
    now_us_ = now_us;
    run_bus_to(now_us_);
  }
}

void VirtualLingxtend::run_for(double dt_s) {
  if (!(dt_s >= 0)) throw std::invalid_argument("virtual LingXtend: run_for needs dt_s >= 0");
  const bool was = host_here_;
  host_here_ = true;
  advance_to(now_us_ + static_cast<u64>(dt_s * 1e6 + 0.5));
  host_here_ = was;
}

void VirtualLingxtend::with_bus(const std::function<void(lingxtend::SimulatedBus&)>& f) {
  if (adapter_) {
    adapter_->with_bus(f);
  } else {
    f(*sim_bus_);
  }
}

std::string VirtualLingxtend::slcan_path() const {
  return adapter_ ? adapter_->client_path() : std::string();
}

lingxtend::BasePose VirtualLingxtend::base_pose() const {
  return options_.base.pose_at(base_time_s(now_us_));
}

Vec3<double> VirtualLingxtend::world_tip() const {
  const Vec3<double> p =
      ::tendril::lingxtend::forward(controller_->model(), controller_->measured()).p_m;
  const lingxtend::PlanePoint w = lingxtend::base_to_world(base_pose(), {p[0], p[1]});
  return Vec3<double>{{w.x_m, w.y_m, p[2]}};
}

}  // namespace tendril::sim
