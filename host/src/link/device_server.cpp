// DeviceServer: the paced tick loop, input between ticks, output, clients coming and going.
#include "tendril/link/device_server.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

constexpr u64 k_ns_per_s = 1000000000ULL;

u64 monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<u64>(ts.tv_sec) * k_ns_per_s + static_cast<u64>(ts.tv_nsec);
}

// Sleeps until the monotonic clock reads `t_ns`; returns early on a signal.
void sleep_until_ns(u64 t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / k_ns_per_s);
  ts.tv_nsec = static_cast<long>(t_ns % k_ns_per_s);
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

void raise_max(std::atomic<u64>& a, u64 v) {
  if (v > a.load(std::memory_order_relaxed)) a.store(v, std::memory_order_relaxed);
}

void add(std::atomic<u64>& a, u64 v) {
  a.fetch_add(v, std::memory_order_relaxed);
}

}  // namespace

DeviceServer::DeviceServer(Device& device, ByteStream& stream, DeviceServerOptions options)
    : device_(device),
      stream_(stream),
      options_(std::move(options)),
      dropped_told_(device.output_dropped()) {
  if (options_.tick_hz == 0 || options_.tick_hz > 1000000) {
    throw LinkError(LinkError::Kind::Refused, Status::InvalidArgument,
                    "device server on " + stream_.name() + ": tick rate " +
                        std::to_string(options_.tick_hz) + " Hz is outside 1 ... 1000000 Hz");
  }
}

bool DeviceServer::stop_requested() const {
  return stop_.load() || (options_.stop_also != nullptr && options_.stop_also->load());
}

DeviceServerStats DeviceServer::stats() const {
  DeviceServerStats s;
  s.ticks = ticks_.load();
  s.overruns = overruns_.load();
  s.max_late_us = max_late_us_.load();
  s.skipped_ticks = skipped_.load();
  s.bytes_in = bytes_in_.load();
  s.bytes_out = bytes_out_.load();
  s.bytes_discarded = bytes_discarded_.load();
  s.bytes_dropped = bytes_dropped_.load();
  s.input_waits = input_waits_.load();
  s.urgent_bytes = urgent_.load();
  s.connects = connects_.load();
  s.disconnects = disconnects_.load();
  s.connected = connected_now_.load();
  s.now_us = now_us_.load();
  return s;
}

u64 DeviceServer::tick_time_ns(u64 k) const {
  // k * 1e9 / hz without overflow for any k the loop can reach (k < 2^64 / 1e9 ~ 1.8e10).
  const u64 hz = options_.tick_hz;
  return (k / hz) * k_ns_per_s + (k % hz) * k_ns_per_s / hz;
}

void DeviceServer::run() {
  stop_.store(false);
  connected_ = false;
  connected_now_.store(false);
  pending_.clear();
  input_.clear();
  if (options_.fast) {
    run_fast();
  } else {
    run_real_time();
  }
  report_discarded();
}

void DeviceServer::update_connection(u64 now_us) {
  const bool now = stream_.connected();
  if (now == connected_) return;
  connected_ = now;
  connected_now_.store(now);
  // Neither a new client nor nobody wants the old output; the requests of a client that has
  // gone are not answered.
  add(bytes_discarded_, pending_.size());
  pending_.clear();
  input_.clear();
  add(now ? connects_ : disconnects_, 1);
  device_.connection_changed(now, now_us);
  if (now) report_discarded();
}

void DeviceServer::report_discarded() {
  const u64 d = bytes_discarded_.load();
  if (d > discard_told_ && options_.on_output_lost)
    options_.on_output_lost(d - discard_told_, false);
  discard_told_ = d;
}

void DeviceServer::feed(const char* bytes, std::size_t n, u64 now_us) {
  input_.append(bytes, n);
  if (!offer_input(now_us)) add(input_waits_, 1);
}

bool DeviceServer::offer_input(u64 now_us) {
  while (!input_.empty()) {
    const std::size_t took =
        std::min(device_.feed(input_.data(), input_.size(), now_us), input_.size());
    add(bytes_in_, took);
    input_.erase(0, took);
    // Answers to real-time bytes go out at once, not at the next tick; draining the device
    // also makes room for the rest of the input.
    const bool drained = flush_output();
    if (took == 0 && !drained) break;
  }
  return input_.empty();
}

void DeviceServer::hold(const char* bytes, std::size_t n, u64 now_us) {
  for (std::size_t i = 0; i < n; ++i) {
    if (device_.urgent(bytes[i])) {
      device_.feed_urgent(bytes[i], now_us);
      add(bytes_in_, 1);
      add(urgent_, 1);
    } else {
      input_.push_back(bytes[i]);
    }
  }
  flush_output();
}

void DeviceServer::do_tick(u64 tick_index) {
  const u64 t_us = tick_time_ns(tick_index) / 1000;
  device_.tick(t_us);
  now_us_.store(t_us);
  add(ticks_, 1);
  flush_output();
  const u64 dropped = device_.output_dropped();
  if (dropped > dropped_told_) {
    add(bytes_dropped_, dropped - dropped_told_);
    if (options_.on_output_lost) options_.on_output_lost(dropped - dropped_told_, connected_);
    dropped_told_ = dropped;
  }
}

bool DeviceServer::flush_output() {
  char buf[1024];
  bool drained = false;
  if (!connected_) {
    while (const std::size_t n = device_.drain(buf, sizeof buf)) {
      add(bytes_discarded_, n);
      drained = true;
    }
    return drained;
  }
  // Up to max_pending bytes wait here for the client; the rest waits in the device, which
  // takes no more input once its own buffer is full (back-pressure, never a silent drop).
  while (pending_.size() < options_.max_pending) {
    const std::size_t room = std::min(sizeof buf, options_.max_pending - pending_.size());
    const std::size_t n = device_.drain(buf, room);
    if (n == 0) break;
    pending_.append(buf, n);
    drained = true;
  }
  if (pending_.empty()) return drained;
  const std::size_t w = stream_.try_write(pending_.data(), pending_.size());
  add(bytes_out_, w);
  pending_.erase(0, w);
  return drained;
}

void DeviceServer::run_fast() {
  char buf[1024];
  for (u64 k = 0; !stop_requested(); ++k) {
    if (options_.max_ticks != 0 && k >= options_.max_ticks) break;
    const u64 t_us = tick_time_ns(k) / 1000;
    update_connection(t_us);
    if (connected_) {
      // Whatever has arrived, then the tick; bounded so a flood cannot stall time. Nothing
      // new is read while the device has not taken what came before.
      for (int i = 0; i < 64; ++i) {
        if (!offer_input(t_us)) {
          // Held back: read on for the urgent bytes only, up to max_held.
          if (input_.size() >= options_.max_held) break;
          const std::size_t room = std::min(sizeof buf, options_.max_held - input_.size());
          const std::size_t n = stream_.read(buf, room, Nanoseconds::zero());
          if (n == 0) break;
          hold(buf, n, t_us);
          continue;
        }
        const std::size_t n = stream_.read(buf, sizeof buf, Nanoseconds::zero());
        if (n == 0) break;
        feed(buf, n, t_us);
      }
    }
    do_tick(k);
  }
}

void DeviceServer::run_real_time() {
  char buf[1024];
  const u64 period = period_ns();
  const u64 t0 = monotonic_ns();
  u64 k = 0;     // index of the next tick (device time k / rate)
  u64 done = 0;  // ticks run by this call
  while (!stop_requested()) {
    if (options_.max_ticks != 0 && done >= options_.max_ticks) break;
    const u64 deadline = t0 + tick_time_ns(k);
    // Input and connection changes until the tick is due; at least one look even when late,
    // so that input is never starved however far behind the ticks are.
    u64 now = monotonic_ns();
    do {
      update_connection((now - t0) / 1000);
      // Stamped when read, but never after the tick that follows: the device's clock must
      // not run backwards between a feed and a tick, however late the loop is.
      const auto stamp = [&] {
        return std::min((monotonic_ns() - t0) / 1000, tick_time_ns(k) / 1000);
      };
      const u64 wait = now < deadline ? deadline - now : 0;
      if (connected_ && !input_.empty() && !offer_input(stamp())) {
        // The device's output is full: read on only for the urgent bytes, up to max_held;
        // the rest waits here and then in the kernel until the ticks have drained it.
        if (input_.size() < options_.max_held) {
          const std::size_t room = std::min(sizeof buf, options_.max_held - input_.size());
          const std::size_t n = stream_.read(buf, room, Nanoseconds(static_cast<long long>(wait)));
          if (n > 0) hold(buf, n, stamp());
        } else if (now < deadline) {
          sleep_until_ns(deadline);
        }
      } else if (connected_) {
        const std::size_t n =
            stream_.read(buf, sizeof buf, Nanoseconds(static_cast<long long>(wait)));
        if (n > 0) feed(buf, n, stamp());
      } else if (now < deadline) {
        sleep_until_ns(deadline);  // nobody to listen to; the device still runs
      }
      now = monotonic_ns();
    } while (now < deadline && !stop_requested());
    if (stop_requested()) break;
    if (now > deadline) {
      const u64 late = now - deadline;
      if (late > period) {
        add(overruns_, 1);
        raise_max(max_late_us_, late / 1000);
        if (options_.on_overrun) options_.on_overrun(k, late / 1000);
      }
      if (late > options_.max_late_ticks * period) {
        // Far behind: resume at the tick due now instead of running the backlog at once.
        const u64 due = k + late / period;
        add(skipped_, due - k);
        k = due;
      }
    }
    do_tick(k);
    ++k;
    ++done;
  }
}

}  // namespace tendril::link
