// DeviceServer: tick counts and device times (simulated and paced), input and output paths,
// clients coming and going, stopping. No assertion depends on how fast the machine is.
#include "tendril/link/device_server.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "script_stream.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/signal_stop.hpp"

namespace tendril::link {
namespace {

using namespace std::chrono_literals;
using test::ScriptStream;

// Records what the server does to it; optionally says `per_tick` each tick.
class Recorder : public Device {
 public:
  std::vector<u64> ticks;
  std::vector<std::pair<u64, std::string>> fed;
  std::vector<std::pair<bool, u64>> connections;
  std::vector<std::string> log;  // "tick K" and "feed TEXT" in the order they happened
  std::string per_tick;
  std::function<void(u64 tick_index)> on_tick;
  std::atomic<u64> tick_count{0};

  std::size_t feed(const char* bytes, std::size_t n, u64 now_us) override {
    fed.emplace_back(now_us, std::string(bytes, n));
    log.push_back("feed " + std::string(bytes, n));
    return n;
  }
  void tick(u64 now_us) override {
    log.push_back("tick " + std::to_string(ticks.size()));
    ticks.push_back(now_us);
    out_ += per_tick;
    if (on_tick) on_tick(ticks.size() - 1);
    ++tick_count;
  }
  std::size_t drain(char* out, std::size_t cap) override {
    const std::size_t n = std::min(cap, out_.size());
    out_.copy(out, n);
    out_.erase(0, n);
    return n;
  }
  void connection_changed(bool connected, u64 now_us) override {
    connections.emplace_back(connected, now_us);
  }

 private:
  std::string out_;
};

TEST(DeviceServer, FastModeTicksAtExactDeviceTimes) {
  Recorder dev;
  ScriptStream s;
  DeviceServer server(dev, s, {.tick_hz = 1000, .fast = true, .max_ticks = 10000});
  server.run();
  ASSERT_EQ(dev.ticks.size(), 10000u);
  for (std::size_t k = 0; k < dev.ticks.size(); ++k) ASSERT_EQ(dev.ticks[k], k * 1000) << k;
  const DeviceServerStats st = server.stats();
  EXPECT_EQ(st.ticks, 10000u);
  EXPECT_EQ(st.now_us, 9999000u);
  EXPECT_EQ(st.overruns, 0u);
  EXPECT_EQ(st.skipped_ticks, 0u);
  EXPECT_EQ(server.period_ns(), 1000000u);
}

TEST(DeviceServer, RatesThatDoNotDivideASecondDoNotDrift) {
  Recorder dev;
  ScriptStream s;
  DeviceServer server(dev, s, {.tick_hz = 3000, .fast = true, .max_ticks = 9001});
  server.run();
  ASSERT_EQ(dev.ticks.size(), 9001u);
  EXPECT_EQ(dev.ticks[1], 333u);
  EXPECT_EQ(dev.ticks[2], 666u);
  EXPECT_EQ(dev.ticks[3], 1000u);
  EXPECT_EQ(dev.ticks[3000], 1000000u);  // a whole second after 3000 ticks, not 999000
  EXPECT_EQ(dev.ticks[9000], 3000000u);
  for (std::size_t k = 1; k < dev.ticks.size(); ++k) {
    const u64 step = dev.ticks[k] - dev.ticks[k - 1];
    ASSERT_TRUE(step == 333 || step == 334) << k;
  }
}

TEST(DeviceServer, FastModeFeedsInputBeforeTheTickWithItsTime) {
  Recorder dev;
  ScriptStream s;
  s.add("ab");
  s.add("c");
  dev.on_tick = [&](u64 k) {
    if (k == 4) s.add("late");  // arrives after tick 4: fed at tick 5's time
  };
  DeviceServer server(dev, s, {.tick_hz = 100, .fast = true, .max_ticks = 10});
  server.run();
  ASSERT_EQ(dev.fed.size(), 3u);
  EXPECT_EQ(dev.fed[0], (std::pair<u64, std::string>{0, "ab"}));
  EXPECT_EQ(dev.fed[1], (std::pair<u64, std::string>{0, "c"}));
  EXPECT_EQ(dev.fed[2], (std::pair<u64, std::string>{50000, "late"}));
  EXPECT_EQ(server.stats().bytes_in, 7u);
}

TEST(DeviceServer, OutputGoesOutOnlyWhileAClientIsThere) {
  Recorder dev;
  dev.per_tick = "x";
  ScriptStream s;
  dev.on_tick = [&](u64 k) {
    if (k == 9) s.peer = false;  // the client hangs up after tick 9 ...
    if (k == 19) s.peer = true;  // ... and another comes after tick 19
  };
  DeviceServer server(dev, s, {.tick_hz = 1000, .fast = true, .max_ticks = 30});
  server.run();
  // Ticks 0-9 and 20-29 reach a client; ticks 10-19 say it to nobody.
  EXPECT_EQ(s.written, std::string(20, 'x'));
  const DeviceServerStats st = server.stats();
  EXPECT_EQ(st.bytes_out, 20u);
  EXPECT_EQ(st.bytes_discarded, 10u);
  EXPECT_EQ(st.connects, 2u);
  EXPECT_EQ(st.disconnects, 1u);
  EXPECT_TRUE(st.connected);
  EXPECT_EQ(dev.connections,
            (std::vector<std::pair<bool, u64>>{{true, 0}, {false, 10000}, {true, 20000}}));
}

TEST(DeviceServer, OutputForASlowClientWaitsInTheDeviceAndNoneIsDropped) {
  Recorder dev;
  dev.per_tick = std::string(100, 'y');
  ScriptStream s;
  s.accept = 0;  // the client reads nothing ...
  dev.on_tick = [&](u64 k) {
    if (k != 500) return;
    s.accept = SIZE_MAX;  // ... until after tick 500
    dev.per_tick = "";
  };
  DeviceServer server(dev, s,
                      {.tick_hz = 1000, .fast = true, .max_ticks = 1000, .max_pending = 4096});
  server.run();
  // 4096 bytes waited in the server, the rest in the device; all of the 501 chunks go out.
  EXPECT_EQ(s.written, std::string(50100, 'y'));
  const DeviceServerStats st = server.stats();
  EXPECT_EQ(st.bytes_out, 50100u);
  EXPECT_EQ(st.bytes_discarded, 0u);
  EXPECT_EQ(st.bytes_dropped, 0u);
}

// Answers every byte with a numbered 100-byte line, and takes input only while it holds less
// than `capacity` bytes of output: a device with a reply buffer.
class Echo : public Device {
 public:
  std::size_t capacity = 1000;
  u64 answered = 0;
  u64 dropped = 0;
  std::function<void(u64 tick_index)> on_tick;

  std::size_t feed(const char*, std::size_t n, u64) override {
    std::size_t took = 0;
    for (; took < n && out_.size() < capacity; ++took) {
      std::string line = "reply " + std::to_string(answered++);
      line.resize(99, '.');
      out_ += line + "\n";
    }
    return took;
  }
  void tick(u64) override {
    if (on_tick) on_tick(ticks_);
    ++ticks_;
  }
  std::size_t drain(char* out, std::size_t cap) override {
    const std::size_t n = std::min(cap, out_.size());
    out_.copy(out, n);
    out_.erase(0, n);
    return n;
  }
  u64 output_dropped() const override { return dropped; }
  bool urgent(char byte) const override { return byte == '!'; }
  void feed_urgent(char byte, u64) override { urgent_seen += byte; }
  std::string urgent_seen;  // urgent bytes taken ahead of held input

 private:
  std::string out_;
  u64 ticks_ = 0;
};

TEST(DeviceServer, InputWaitsWhileTheDeviceCannotTakeItAndEveryReplyArrives) {
  Echo dev;
  ScriptStream s;
  for (int i = 0; i < 30; ++i) s.add(std::string(100, '?'));  // 3000 requests, pipelined
  s.accept = 0;                                               // the client reads nothing ...
  std::size_t unread_while_stalled = 0;
  u64 waits_while_stalled = 0;
  DeviceServer server(
      dev, s,
      {.tick_hz = 1000, .fast = true, .max_ticks = 400, .max_pending = 4096, .max_held = 512});
  dev.on_tick = [&](u64 k) {
    if (k != 200) return;
    unread_while_stalled = s.unread_chunks();
    waits_while_stalled = server.stats().input_waits;
    s.accept = SIZE_MAX;  // ... until tick 200
  };
  server.run();
  // While nothing was read, the server stopped reading: most of the input was still unread
  // (4096 bytes of replies wait in the server, 1000 in the device: 51 requests answered, and
  // 512 bytes of requests read on and held).
  EXPECT_GE(unread_while_stalled, 20u);
  EXPECT_GT(waits_while_stalled, 0u);
  // Then every request got its reply, in order.
  EXPECT_EQ(s.unread_chunks(), 0u);
  EXPECT_EQ(dev.answered, 3000u);
  ASSERT_EQ(s.written.size(), 3000u * 100u);
  for (u64 i = 0; i < 3000; ++i) {
    const std::string head = "reply " + std::to_string(i) + ".";
    ASSERT_EQ(s.written.compare(i * 100, head.size(), head), 0) << "reply " << i;
  }
  EXPECT_EQ(server.stats().bytes_discarded, 0u);
  EXPECT_EQ(server.stats().bytes_in, 3000u);
}

TEST(DeviceServer, UrgentBytesPassInputHeldBack) {
  Echo dev;
  ScriptStream s;
  for (int i = 0; i < 5; ++i) s.add(std::string(100, '?'));
  s.add("!");    // the emergency stop, behind 500 requests
  s.accept = 0;  // the client reads nothing
  DeviceServer server(dev, s,
                      {.tick_hz = 1000, .fast = true, .max_ticks = 100, .max_pending = 4096});
  server.run();
  EXPECT_LT(dev.answered, 500u) << "the requests are held back";
  EXPECT_EQ(dev.urgent_seen, "!") << "the urgent byte is not";
  EXPECT_EQ(server.stats().urgent_bytes, 1u);
}

TEST(DeviceServer, LostOutputIsTold) {
  // Discarded while no client was there: told once, when one connects.
  Recorder dev;
  dev.per_tick = "x";
  ScriptStream s;
  s.peer = false;
  std::vector<std::pair<u64, bool>> told;
  dev.on_tick = [&](u64 k) {
    if (k == 9) s.peer = true;
  };
  DeviceServerOptions o{.tick_hz = 1000, .fast = true, .max_ticks = 20};
  o.on_output_lost = [&](u64 bytes, bool connected) { told.emplace_back(bytes, connected); };
  DeviceServer server(dev, s, o);
  server.run();
  EXPECT_EQ(told, (std::vector<std::pair<u64, bool>>{{10, false}}));
  EXPECT_EQ(server.stats().bytes_discarded, 10u);
  EXPECT_EQ(s.written, std::string(10, 'x'));

  // Dropped by the device while a client was connected: told the tick it happens.
  Echo echo;
  ScriptStream s2;
  told.clear();
  DeviceServerOptions o2{.tick_hz = 1000, .fast = true, .max_ticks = 5};
  o2.on_output_lost = o.on_output_lost;
  echo.dropped = 7;  // before the server existed: nobody to tell
  DeviceServer server2(echo, s2, o2);
  echo.dropped = 107;
  server2.run();
  EXPECT_EQ(told, (std::vector<std::pair<u64, bool>>{{100, true}}));
  EXPECT_EQ(server2.stats().bytes_dropped, 100u);
}

TEST(DeviceServer, RealTimeModeCountsTicksOnDeadlines) {
  Recorder dev;
  ScriptStream s;
  s.peer = false;  // nobody connected: the server sleeps to each deadline
  DeviceServer server(dev, s, {.tick_hz = 1000, .max_ticks = 50});
  server.run();
  ASSERT_EQ(dev.ticks.size(), 50u);
  EXPECT_EQ(dev.ticks[0], 0u);
  for (std::size_t k = 1; k < dev.ticks.size(); ++k) {
    // Device time is the tick's deadline: whole periods, always forward (skips allowed under
    // heavy load, so only >).
    ASSERT_EQ(dev.ticks[k] % 1000, 0u) << k;
    ASSERT_GT(dev.ticks[k], dev.ticks[k - 1]) << k;
  }
  const DeviceServerStats st = server.stats();
  EXPECT_EQ(st.ticks, 50u);
  EXPECT_EQ(dev.ticks.back(), 49000u + st.skipped_ticks * 1000u);
}

TEST(DeviceServer, RealTimeModeReadsInputBetweenTicks) {
  Recorder dev;
  ScriptStream s;
  dev.on_tick = [&](u64 k) {
    if (k == 3) s.add("hello");
  };
  DeviceServer server(dev, s, {.tick_hz = 1000, .max_ticks = 10});
  server.run();
  ASSERT_EQ(dev.fed.size(), 1u);
  EXPECT_EQ(dev.fed[0].second, "hello");
  // Stamped with the time it was read: after tick 3, never after tick 4 however late.
  EXPECT_GE(dev.fed[0].first, dev.ticks[3]);
  EXPECT_LE(dev.fed[0].first, dev.ticks[4]);
  // Fed before tick 4, even if the ticks ran late and back to back.
  ASSERT_EQ(dev.log.size(), 11u);
  EXPECT_EQ(dev.log[3], "tick 3");
  EXPECT_EQ(dev.log[4], "feed hello");
  EXPECT_EQ(dev.log[5], "tick 4");
}

TEST(DeviceServer, ALongTickIsReportedAsAnOverrun) {
  Recorder dev;
  dev.on_tick = [](u64 k) {
    if (k == 5) std::this_thread::sleep_for(3ms);  // tick 6 then starts >= 2 ms late
  };
  ScriptStream s;
  s.peer = false;
  std::vector<std::pair<u64, u64>> overruns;
  DeviceServer server(dev, s,
                      {.tick_hz = 1000, .max_ticks = 20, .on_overrun = [&](u64 k, u64 late_us) {
                         overruns.emplace_back(k, late_us);
                       }});
  server.run();
  const auto it =
      std::find_if(overruns.begin(), overruns.end(), [](const auto& o) { return o.first == 6; });
  ASSERT_NE(it, overruns.end());
  EXPECT_GE(it->second, 2000u);
  const DeviceServerStats st = server.stats();
  EXPECT_EQ(st.overruns, overruns.size());
  EXPECT_GE(st.max_late_us, 2000u);
  EXPECT_EQ(st.ticks, 20u);
}

TEST(DeviceServer, FarBehindItSkipsAheadInsteadOfRacing) {
  Recorder dev;
  dev.on_tick = [](u64 k) {
    if (k == 5) std::this_thread::sleep_for(150ms);  // 150 periods behind, more than 100
  };
  ScriptStream s;
  s.peer = false;
  DeviceServer server(dev, s, {.tick_hz = 1000, .max_ticks = 10, .max_late_ticks = 100});
  server.run();
  ASSERT_EQ(dev.ticks.size(), 10u);
  EXPECT_EQ(dev.ticks[5], 5000u);
  // The next tick is the one due when the long one ended: at least 150 ms of device time on.
  EXPECT_GE(dev.ticks[6], 155000u);
  const DeviceServerStats st = server.stats();
  EXPECT_GE(st.skipped_ticks, 149u);
  EXPECT_EQ(dev.ticks.back(), 9000u + st.skipped_ticks * 1000u);
}

// Waits (generously) until `done` holds; false if it never did.
template <typename F>
bool eventually(F done) {
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(DeviceServer, StopEndsARunFromAnotherThread) {
  Recorder dev;
  ScriptStream s;
  s.peer = false;
  DeviceServer server(dev, s, {.tick_hz = 1000});
  std::thread t([&] { server.run(); });
  EXPECT_TRUE(eventually([&] { return dev.tick_count.load() >= 5; }));
  server.stop();
  t.join();
  EXPECT_TRUE(server.stop_requested());
  EXPECT_EQ(server.stats().ticks, dev.tick_count.load());
}

TEST(DeviceServer, ASecondStopFlagEndsItToo) {
  Recorder dev;
  ScriptStream s;
  std::atomic<bool> flag{false};
  dev.on_tick = [&](u64 k) {
    if (k == 99) flag.store(true);
  };
  DeviceServer server(dev, s, {.tick_hz = 1000, .fast = true, .stop_also = &flag});
  server.run();
  EXPECT_EQ(dev.ticks.size(), 100u);
}

TEST(DeviceServer, SigtermStopsItThroughSignalStop) {
  SignalStop signals;
  EXPECT_THROW(SignalStop second, LinkError);
  EXPECT_FALSE(SignalStop::requested());
  Recorder dev;
  ScriptStream s;
  s.peer = false;
  DeviceServer server(dev, s, {.tick_hz = 1000, .stop_also = &SignalStop::flag()});
  std::thread t([&] { server.run(); });
  EXPECT_TRUE(eventually([&] { return dev.tick_count.load() >= 5; }));
  kill(getpid(), SIGTERM);
  t.join();
  EXPECT_TRUE(SignalStop::requested());
  EXPECT_EQ(SignalStop::signal_number(), SIGTERM);
}

TEST(DeviceServer, RefusesAZeroRate) {
  Recorder dev;
  ScriptStream s;
  try {
    DeviceServer server(dev, s, {.tick_hz = 0});
    FAIL() << "accepted 0 Hz";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.status(), Status::InvalidArgument);
    EXPECT_STREQ(e.what(), "device server on script: tick rate 0 Hz is outside 1 ... 1000000 Hz");
  }
}

}  // namespace
}  // namespace tendril::link
