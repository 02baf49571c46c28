// The emulated SLCAN adapter: Lawicel commands on a pty, frames to and from the simulated bus
// in a serving thread paced by the wall clock (slcan_adapter.hpp).
#include "tendril/sim/lingxtend/slcan_adapter.hpp"

#include <array>
#include <cstdio>

#include "tendril/link/link_error.hpp"

namespace tendril::sim::lingxtend {
namespace {

namespace slcan = can::slcan;
using Clock = std::chrono::steady_clock;

// Longest wait for client bytes per pass: the pace of the simulated time's steps.
constexpr auto k_poll = std::chrono::microseconds(500);
constexpr std::string_view k_ok = "\r";
constexpr std::string_view k_refuse = "\a";

}  // namespace

SlcanAdapter::SlcanAdapter(SimulatedBus& bus, std::string link_path, double speed)
    : bus_(bus),
      speed_(speed > 0 ? speed : 1.0),
      pty_(std::make_unique<link::Pty>(link_path)),
      client_path_(pty_->client_path()) {
  wall_start_ = Clock::now();
  sim_start_us_ = bus_.now_us();
  thread_ = std::thread([this] { serve(); });
}

SlcanAdapter::~SlcanAdapter() {
  stop();
  if (pty_) pty_->close();
}

void SlcanAdapter::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void SlcanAdapter::with_bus(const std::function<void(SimulatedBus&)>& f) {
  std::lock_guard<std::mutex> lock(mutex_);
  f(bus_);
}

SlcanAdapterStats SlcanAdapter::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void SlcanAdapter::serve() {
  std::array<char, 512> buf{};
  while (!stop_) {
    std::size_t n = 0;
    try {
      n = pty_->read(buf.data(), buf.size(), k_poll);
    } catch (const link::LinkError&) {
      return;  // the pty is gone
    }
    if (n == 0 && !pty_->connected()) std::this_thread::sleep_for(k_poll);
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      for (std::size_t i = 0; i < n; ++i) {
        const slcan::LineSplitter::Event e = splitter_.push(buf[i]);
        if (e == slcan::LineSplitter::Event::Line) on_line(splitter_.line());
        if (e == slcan::LineSplitter::Event::TooLong ||
            e == slcan::LineSplitter::Event::Truncated) {
          reply(k_refuse);
          ++stats_.refused;
        }
      }
      step(Clock::now());
    } catch (const can::BusError&) {
      // The bus is disconnected: the adapter is "unplugged", the client's reads fail.
      open_ = false;
      pty_->close();
      return;
    } catch (const link::LinkError&) {
      return;
    }
  }
}

// Runs the bus up to the wall clock and forwards what reached the master's side.
void SlcanAdapter::step(Clock::time_point now) {
  const double wall_us =
      std::chrono::duration<double, std::micro>(now - wall_start_).count() * speed_;
  const std::uint64_t target = sim_start_us_ + static_cast<std::uint64_t>(wall_us);
  if (target > bus_.now_us()) bus_.advance_to(target);
  canopen::Frame f{};
  while (true) {
    const can::RxStatus r = bus_.receive(f, can::Microseconds(0));
    if (r == can::RxStatus::Empty) break;
    if (!open_ || bitrate_ != bus_.bitrate()) continue;  // closed, or deaf at the wrong rate
    if (r == can::RxStatus::Malformed) {
      reply(bus_.malformed_text() + "\r");
      continue;
    }
    slcan::Line line;
    if (!slcan::encode(f, line)) continue;
    std::string text(line.view());
    if (timestamps_) {
      char ts[5];
      std::snprintf(ts, sizeof ts, "%04X", static_cast<unsigned>((bus_.now_us() / 1000u) % 60000u));
      text.insert(text.size() - 1, ts);  // before the CR
    }
    reply(text);
    ++stats_.frames_out;
  }
}

void SlcanAdapter::reply(std::string_view text) {
  if (pty_->connected()) pty_->write(text, std::chrono::milliseconds(200));
}

void SlcanAdapter::on_line(std::string_view line) {
  ++stats_.commands;
  auto refuse = [&] {
    reply(k_refuse);
    ++stats_.refused;
  };
  if (line.empty()) return reply(k_ok);  // a lone CR: Lawicel answers OK
  const char c = line[0];
  if (c == 'S' && line.size() == 2 && line[1] >= '0' && line[1] <= '8') {
    if (open_) return refuse();
    bitrate_ = slcan::k_bitrates[static_cast<std::size_t>(line[1] - '0')];
    return reply(k_ok);
  }
  if (line == "O") {
    if (open_ || bitrate_ == 0) return refuse();
    open_ = true;
    dropped_seen_ = bus_.stats().tx_dropped;
    overruns_seen_ = bus_.stats().rx_overruns;
    return reply(k_ok);
  }
  if (line == "C") {
    if (!open_) return refuse();
    open_ = false;
    return reply(k_ok);
  }
  if (line == "V") return reply("V1013\r");
  if (line == "N") return reply("NSIM1\r");
  if (line == "F") {
    if (!open_) return refuse();
    std::uint8_t flags = 0;
    if (bus_.stats().tx_dropped != dropped_seen_) flags |= slcan::k_flag_tx_fifo_full;
    if (bus_.stats().rx_overruns != overruns_seen_) flags |= slcan::k_flag_data_overrun;
    if (bitrate_ != bus_.bitrate()) flags |= slcan::k_flag_bus_error;
    dropped_seen_ = bus_.stats().tx_dropped;
    overruns_seen_ = bus_.stats().rx_overruns;
    char text[5];
    std::snprintf(text, sizeof text, "F%02X\r", flags);
    return reply(text);
  }
  if (line == "Z0" || line == "Z1") {
    timestamps_ = line[1] == '1';
    return reply(k_ok);
  }
  if (c == 't' || c == 'T' || c == 'r' || c == 'R') {
    const slcan::Decoded d = slcan::decode(line);
    if (d.kind != slcan::Kind::Frame || !open_ || bitrate_ != bus_.bitrate()) return refuse();
    if (!bus_.send(d.frame)) return refuse();
    ++stats_.frames_in;
    return reply(d.frame.extended ? "Z\r" : "z\r");
  }
  refuse();
}

}  // namespace tendril::sim::lingxtend
