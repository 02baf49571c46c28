// The line client against a fake controller that a DeviceServer runs in real time on a real
// pseudo-terminal in another thread: the whole host side of the link, as `tendril` will use
// it with `tendril-sim`. Waits are generous and nothing sleeps to synchronise.
#include <gtest/gtest.h>

#include <chrono>
#include <exception>
#include <memory>
#include <thread>

#include "fake_device.hpp"
#include "tendril/link/device_server.hpp"
#include "tendril/link/line_client.hpp"
#include "tendril/link/line_format.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/pty.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::link {
namespace {

using namespace std::chrono_literals;

constexpr auto k_wait = 20s;  // for anything that should come; a loaded machine is slow

class Served : public testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<DeviceServer>(device_, pty_, DeviceServerOptions{.tick_hz = 1000});
    thread_ = std::thread([this] {
      try {
        server_->run();
      } catch (...) {
        failure_ = std::current_exception();
      }
    });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
    if (failure_) std::rethrow_exception(failure_);
  }

  // Waits (generously) until `done` holds.
  template <typename F>
  static bool eventually(F done) {
    const auto deadline = std::chrono::steady_clock::now() + k_wait;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(1ms);
    }
    return true;
  }

  test::FakeDevice device_;
  Pty pty_;
  std::unique_ptr<DeviceServer> server_;
  std::thread thread_;
  std::exception_ptr failure_;
};

TEST_F(Served, RepliesComeInOrder) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  for (int i = 0; i < 10; ++i) {
    const Response ping = client.request("ping", k_wait);
    EXPECT_TRUE(ping.ok) << ping.line;
    const Response bad = client.request("bad", k_wait);
    EXPECT_FALSE(bad.ok);
    EXPECT_EQ(bad.status, Status::JointLimit);
    EXPECT_EQ(bad.code, 201);
    EXPECT_EQ(bad.name, "joint_limit");
    EXPECT_EQ(bad.message, "J3 -33.70 deg outside [-145.00, -35.00] deg");
    const Response params = client.request("params", k_wait);
    EXPECT_TRUE(params.ok);
    EXPECT_EQ(params.data, (std::vector<std::string>{"param a=1 unit=mm", "param b=2.5 unit=deg",
                                                     "param c=-3 unit="}));
    const Response unknown = client.request("frobnicate 3", k_wait);
    EXPECT_EQ(unknown.status, Status::UnknownCommand);
    EXPECT_EQ(unknown.message, "'frobnicate'");
  }
  EXPECT_EQ(client.unexpected_lines(), 0u);
  EXPECT_EQ(device_.lines.load(), 40);
}

TEST_F(Served, ChecksumsArriveAsComputed) {
  SerialPort port(pty_.slave_path());
  LineClient client(port, {.checksum = true});
  const Response r = client.request("echo move 100 0 300", k_wait);
  ASSERT_TRUE(r.ok) << r.line;  // the device checked the sum, or it would answer 401
  ASSERT_EQ(r.data.size(), 1u);
  EXPECT_EQ(r.data[0], "info raw=" + with_checksum("echo move 100 0 300"));
  // The device checksums its lines after a checksummed request; the client checks and strips
  // them ("n=3*5A" would not read as a number).
  EXPECT_GT(client.query_status(k_wait).number("n"), 0.0);
  EXPECT_TRUE(client.request("params", k_wait).ok);
  EXPECT_EQ(client.request("params", k_wait).data.back(), "param c=-3 unit=");
  EXPECT_EQ(client.bad_checksums(), 0u);
  // A wrong sum is refused by the device: the client sends it as text without its own.
  LineClient plain(port);
  const Response wrong = plain.request("ping*00", k_wait);
  EXPECT_EQ(wrong.status, Status::BadChecksum);
  EXPECT_EQ(wrong.message, "line says 00, text gives 10");
}

TEST_F(Served, PushedLinesAreRoutedWhileWaiting) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  std::vector<std::string> statuses;
  client.on_status([&](const StatusFields& f) { statuses.push_back(f.text("n")); });
  const Response r = client.request("slow", k_wait);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.data.empty());
  // The device pushed three statuses and an event before its ok; all were routed by then.
  ASSERT_EQ(statuses.size(), 3u);
  EXPECT_EQ(statuses, (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(client.next_pushed(), "event note");
  EXPECT_EQ(client.next_pushed(), std::nullopt);
  const StatusFields& last = *client.last_status();
  EXPECT_EQ(last.text("state"), "idle");
  EXPECT_EQ(last.numbers("q", 3), (std::vector<double>{0.0, 90.0, -90.0}));
  EXPECT_EQ(last.numbers("p", 3), (std::vector<double>{475.0, 0.0, 600.0}));
}

TEST_F(Served, PeriodicReportsAndTheStatusQuery) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  std::size_t reports = 0;
  client.on_status([&](const StatusFields&) { ++reports; });
  EXPECT_TRUE(client.request("report 5", k_wait).ok);
  const auto deadline = std::chrono::steady_clock::now() + k_wait;
  while (reports < 10 && std::chrono::steady_clock::now() < deadline) client.poll(100ms);
  EXPECT_GE(reports, 10u);
  EXPECT_TRUE(client.request("report 0", k_wait).ok);
  const StatusFields f = client.query_status(k_wait);
  EXPECT_TRUE(f.flag("cal"));
  EXPECT_GE(f.number("t"), 0.0);
}

TEST_F(Served, WaitForMotionComplete) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  for (int i = 0; i < 3; ++i) {
    client.clear_events();
    EXPECT_TRUE(client.request("go", k_wait).ok);
    EXPECT_EQ(client.wait_event("motion_complete", k_wait), "event motion_complete");
  }
  EXPECT_TRUE(client.request("alarm", k_wait).ok);
  try {
    client.wait_event("motion_complete", k_wait);
    FAIL() << "no alarm";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.status(), Status::FollowingError);
    EXPECT_EQ(e.kind(), LinkError::Kind::Protocol);
  }
}

TEST_F(Served, RealTimeBytesPassTheRawLine) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  client.send_realtime('!');
  client.send_realtime('~');
  client.send_realtime(0x18);  // Ctrl-X: an ordinary byte on a raw line, not a signal
  const std::string alarm = client.wait_event("alarm", k_wait);
  EXPECT_EQ(alarm, "event alarm 501 emergency_stop: stopped by the real-time byte 0x18");
  EXPECT_EQ(device_.holds.load(), 1);
  EXPECT_EQ(device_.resumes.load(), 1);
}

TEST_F(Served, PartialAndOverLongLines) {
  SerialPort port(pty_.slave_path());
  LineClient client(port, {.max_line = 1024});
  EXPECT_TRUE(client.request("split", k_wait).ok);  // "o", "k", "\r\n" on different ticks
  const Response r = client.request("long", k_wait);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.data.empty());  // the 2005-character line was discarded whole
  EXPECT_EQ(client.overlong_lines(), 1u);
  std::vector<std::string> other;
  client.on_other([&](const std::string& l) { other.push_back(l); });
  EXPECT_TRUE(client.request("noise", k_wait).ok);
  EXPECT_EQ(other, (std::vector<std::string>{"garbage 1 2 3"}));
}

TEST_F(Served, ATimeoutNamesTheCommandThePortAndTheWait) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  // The device answers after 500 ticks (0.5 s of device time, which cannot pass sooner in
  // real-time mode), so a 100 ms wait times out whatever the load.
  try {
    client.request("delay 500", 100ms);
    FAIL() << "no timeout";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.kind(), LinkError::Kind::Timeout);
    EXPECT_EQ(e.status(), k_link_error);
    EXPECT_EQ(std::string(e.what()),
              "no reply to 'delay 500' from " + pty_.slave_path() + " within 0.100 s");
  }
  // Its late ok is discarded, not taken as the answer to the next request.
  const Response next = client.request("echo after", k_wait);
  EXPECT_TRUE(next.ok);
  EXPECT_EQ(next.data, (std::vector<std::string>{"info raw=echo after"}));
  EXPECT_EQ(client.stale_discarded(), 1u);
  EXPECT_EQ(client.owed_replies(), 0u);
}

TEST_F(Served, ARestartFailsTheRequestInFlight) {
  SerialPort port(pty_.slave_path());
  LineClient client(port);
  try {
    client.request("boot", k_wait);
    FAIL() << "no error";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.kind(), LinkError::Kind::Protocol);
  }
  EXPECT_TRUE(client.request("ping", k_wait).ok);
}

TEST_F(Served, ClientsDisconnectAndReconnect) {
  for (int i = 0; i < 10; ++i) {
    {
      SerialPort port(pty_.client_path());
      LineClient client(port);
      EXPECT_TRUE(client.request("ping", k_wait).ok) << "client " << i;
      // Leave a flood of reports behind, part of it unread, for the next client.
      EXPECT_TRUE(client.request("report 1", k_wait).ok);
      EXPECT_EQ(client.query_status(k_wait).text("state"), "idle");
    }
    // Wait until the server has seen this client go, so every cycle is a real reconnect.
    ASSERT_TRUE(eventually([&] { return server_->stats().disconnects >= static_cast<u64>(i + 1); }))
        << "client " << i;
  }
  EXPECT_EQ(device_.disconnects.load(), 10);
  EXPECT_GE(device_.connects.load(), 10);
  // A last client finds the device answering and nothing of the old flood in its replies.
  SerialPort port(pty_.client_path());
  LineClient client(port);
  const Response r = client.request("params", k_wait);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.data.size(), 3u);
  const DeviceServerStats st = server_->stats();
  EXPECT_EQ(st.connects, st.disconnects + 1);
  EXPECT_TRUE(st.connected);
}

}  // namespace
}  // namespace tendril::link
