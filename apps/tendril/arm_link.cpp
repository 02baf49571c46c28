// ArmLink (arm_link.hpp): the port or the in-process simulated arm, replies turned into
// CliErrors, the arm's clock and the link watchdog kept fed.
#include "arm_link.hpp"

#include <algorithm>
#include <thread>

#include "output.hpp"
#include "tendril/link/line_format.hpp"
#include "tendril/sim/in_process_stream.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::cli {

namespace {

using SteadyClock = std::chrono::steady_clock;

// How often a waiting host sends '?': well inside the controller's 1000 ms link watchdog.
constexpr double k_keep_alive_s = 0.25;

link::Nanoseconds to_ns(double s) {
  return std::chrono::duration_cast<link::Nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace

int exit_code_for(int code) {
  if (code == 0) return k_exit_ok;
  if (code == k_code_interrupted) return k_exit_interrupted;
  if (code == 920) return k_exit_link;
  if (code == 900 || code == 910) return k_exit_model;
  if (code >= 100 && code < 200) return k_exit_input;
  if (code >= 200 && code < 400) return k_exit_kinematics;
  if (code == 400 || code == 401 || code == 402 || code == 406) return k_exit_input;
  if (code >= 403 && code < 700) return k_exit_refused;
  return k_exit_internal;
}

CliError coded_error(int code, const std::string& name, const std::string& message) {
  return CliError(code, name, message, exit_code_for(code));
}

CliError link_failure(const link::LinkError& e) {
  return coded_error(e.code(), e.name(), e.what());
}

// ---- the in-process stream: simulated time, or paced to the wall clock --------------------

// Simulated time is InProcessStream's; real time runs the arm up to the wall clock's present
// before every read and write, and sleeps in between.
struct ArmLink::Stream : link::ByteStream {
  explicit Stream(sim::VirtualArm& a) : arm(a), fast(a, "the built-in simulated arm") {}

  void close() override { fast.close(); }
  bool is_open() const override { return fast.is_open(); }
  const std::string& name() const override { return fast.name(); }

  void set_real_time(bool on) {
    real_time = on;
    wall_origin = SteadyClock::now();
    arm_origin_us = arm.now_us();
  }
  // Runs the arm up to the wall clock's present.
  void catch_up() {
    const auto elapsed =
        std::chrono::duration_cast<std::chrono::microseconds>(SteadyClock::now() - wall_origin);
    const u64 target = arm_origin_us + static_cast<u64>(std::max<i64>(0, elapsed.count()));
    if (target > arm.now_us()) arm.advance_to(target);
  }

  void write_all(const void* data, std::size_t n, link::Nanoseconds timeout) override {
    if (real_time) catch_up();
    fast.write(data, n, timeout);
  }
  std::size_t write_some(const void* data, std::size_t n) override {
    if (real_time) catch_up();
    return fast.try_write(data, n);
  }
  std::size_t read_some(void* buf, std::size_t cap, link::Nanoseconds timeout) override {
    if (!real_time) return fast.read(buf, cap, timeout);
    const auto deadline = SteadyClock::now() + timeout;
    while (true) {
      catch_up();
      if (arm.has_output()) return fast.read(buf, cap, link::Nanoseconds::zero());
      const auto now = SteadyClock::now();
      if (now >= deadline) return 0;
      // Output appears at control cycles; a few milliseconds of latency is invisible.
      std::this_thread::sleep_until(std::min(deadline, now + std::chrono::milliseconds(4)));
    }
  }

  sim::VirtualArm& arm;
  sim::InProcessStream fast;
  bool real_time = false;
  SteadyClock::time_point wall_origin{};
  u64 arm_origin_us = 0;
};

// ---- ArmStatus --------------------------------------------------------------------------

ArmStatus ArmStatus::from(const link::StatusFields& f) {
  const auto vec3 = [&](const char* key) {
    const std::vector<double> v = f.numbers(key, 3);
    return std::array<double, 3>{v[0], v[1], v[2]};
  };
  try {
    ArmStatus s;
    s.state = f.text("state");
    s.calibrated = f.flag("cal");
    s.q_deg = vec3("q");
    s.p_mm = vec3("p");
    s.target_q_deg = vec3("tq");
    s.target_p_mm = vec3("tp");
    s.fault = f.text("fault");
    s.queue = static_cast<int>(f.number("queue"));
    s.hold = f.flag("hold");
    s.reduced = f.flag("reduced");
    s.grip = f.text("grip");
    s.t_s = f.number("t");
    return s;
  } catch (const link::LinkError& e) {
    throw coded_error(920, "link_error", std::string("unreadable status report: ") + e.what());
  }
}

// ---- ArmLink ----------------------------------------------------------------------------

std::unique_ptr<ArmLink> ArmLink::open(const PortOptions& opt) {
  if (!(opt.timeout_s > 0))
    throw CliError::input("--timeout " + num(opt.timeout_s) + " s: must be > 0");
  if (opt.port.empty()) {
    sim::VirtualArmOptions vo;
    vo.calibrated = true;
    return std::unique_ptr<ArmLink>(new ArmLink(std::make_unique<sim::VirtualArm>(vo), opt));
  }
  try {
    link::SerialOptions so;
    so.baud = opt.baud;
    return std::unique_ptr<ArmLink>(
        new ArmLink(std::make_unique<link::SerialPort>(opt.port, so), opt));
  } catch (const link::LinkError& e) {
    throw link_failure(e);
  }
}

ArmLink::ArmLink(sim::VirtualArm& arm, const PortOptions& opt) : options_(opt), arm_(&arm) {
  auto s = std::make_unique<Stream>(arm);
  sim_stream_ = s.get();
  port_ = std::move(s);
  name_ = "the built-in simulated arm";
  start(opt);
}

ArmLink::ArmLink(std::unique_ptr<sim::VirtualArm> owned, const PortOptions& opt)
    : options_(opt), owned_arm_(std::move(owned)), arm_(owned_arm_.get()) {
  auto s = std::make_unique<Stream>(*arm_);
  sim_stream_ = s.get();
  port_ = std::move(s);
  name_ = "the built-in simulated arm";
  start(opt);
}

ArmLink::ArmLink(std::unique_ptr<link::ByteStream> port, const PortOptions& opt)
    : options_(opt), port_(std::move(port)) {
  name_ = port_->name();
  start(opt);
  try {
    // An empty line ends whatever half line an earlier client left in the controller's
    // buffer; it gets no reply.
    port_->write(std::string_view("\n"), to_ns(opt.timeout_s));
  } catch (const link::LinkError& e) {
    fail(e);
  }
}

ArmLink::~ArmLink() {
  // Drop the handlers first: they point at this object.
  if (client_) {
    client_->on_status(nullptr);
    client_->on_event(nullptr);
  }
}

void ArmLink::start(const PortOptions& opt) {
  wall_origin_ = SteadyClock::now();
  link::LineClientOptions lo;
  lo.checksum = opt.checksum;
  lo.default_timeout = to_ns(opt.timeout_s);
  client_ = std::make_unique<link::LineClient>(*port_, lo);
  client_->on_status([this](const link::StatusFields& f) { on_status(f); });
  client_->on_event([this](const std::string& line) { on_event(line); });
  client_->on_other([](const std::string&) {});  // noise: counted by the client, not kept
  if (arm_ != nullptr) {
    // The simulated arm has just powered up: take its `event boot` now.
    client_->poll(link::Nanoseconds::zero());
  }
}

void ArmLink::fail(const link::LinkError& e) const {
  throw link_failure(e);
}

void ArmLink::set_real_time(bool on) {
  if (sim_stream_ != nullptr) sim_stream_->set_real_time(on);
}

bool ArmLink::real_time() const {
  return sim_stream_ == nullptr || sim_stream_->real_time;
}

double ArmLink::now_s() const {
  if (arm_ != nullptr) return static_cast<double>(arm_->now_us()) * 1e-6;
  return std::chrono::duration<double>(SteadyClock::now() - wall_origin_).count();
}

link::Response ArmLink::request(std::string_view line) {
  for (int attempt = 0;; ++attempt) {
    try {
      last_sent_s_ = now_s();
      link::Response r = client_->request(line);
      answered_ = true;
      return r;
    } catch (const link::LinkError& e) {
      // A controller that starts as the link opens (the Mega resets when its port is opened)
      // may announce its boot while the first request waits: that request is sent again.
      const bool restarted = e.kind() == link::LinkError::Kind::Protocol && e.code() == 920;
      if (answered_ || !restarted || attempt > 0) fail(e);
    }
  }
}

link::Response ArmLink::command(std::string_view line) {
  link::Response r = request(line);
  if (!r.ok) {
    std::string message = r.message.empty() ? r.line : r.message;
    throw coded_error(r.code, r.name, std::string(line) + ": " + message);
  }
  return r;
}

void ArmLink::realtime(char byte) {
  try {
    last_sent_s_ = now_s();
    client_->send_realtime(static_cast<u8>(byte));
  } catch (const link::LinkError& e) {
    fail(e);
  }
}

ArmStatus ArmLink::status() {
  try {
    last_sent_s_ = now_s();
    const link::StatusFields f = client_->query_status(to_ns(options_.timeout_s));
    answered_ = true;
    return ArmStatus::from(f);
  } catch (const link::LinkError& e) {
    fail(e);
  }
}

std::optional<ArmStatus> ArmLink::last_status() const {
  if (!last_status_) return std::nullopt;
  return ArmStatus::from(*last_status_);
}

void ArmLink::pump(double wait_s, bool keep_alive) {
  try {
    if (keep_alive && now_s() - last_sent_s_ >= k_keep_alive_s) {
      last_sent_s_ = now_s();
      client_->send_realtime('?');
    }
    client_->poll(to_ns(std::max(0.0, wait_s)));
  } catch (const link::LinkError& e) {
    fail(e);
  }
}

bool ArmLink::wait_for(double seconds, const std::function<bool()>& interrupted) {
  // Within a microsecond counts as there: the simulated arm's clock counts whole microseconds.
  const double end = now_s() + seconds - 1e-6;
  while (now_s() < end) {
    if (interrupted && interrupted()) return false;
    pump(std::clamp(end - now_s(), 1e-3, 0.05));
  }
  return true;
}

int ArmLink::add_status_listener(StatusListener f) {
  status_listeners_[next_listener_] = std::move(f);
  return next_listener_++;
}

int ArmLink::add_event_listener(EventListener f) {
  event_listeners_[next_listener_] = std::move(f);
  return next_listener_++;
}

void ArmLink::remove_listener(int id) {
  status_listeners_.erase(id);
  event_listeners_.erase(id);
}

void ArmLink::on_status(const link::StatusFields& f) {
  last_status_ = f;
  // A copy: a listener may remove itself.
  const auto listeners = status_listeners_;
  for (const auto& [id, l] : listeners) l(f);
}

void ArmLink::on_event(const std::string& line) {
  // The controller announces its start once, when it powers up (the simulated arm with the
  // link; the Mega when opening its port resets it): not news until a request was answered.
  if (!answered_ && link::first_word(link::after_first_word(line)) == "boot") return;
  events_.push_back(line);
  while (events_.size() > 256) events_.pop_front();
  const auto listeners = event_listeners_;
  for (const auto& [id, l] : listeners) l(line);
}

}  // namespace tendril::cli
