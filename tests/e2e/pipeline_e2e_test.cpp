// A client that pipelines: thousands of requests written to the simulator's pty without
// waiting for replies, nothing read for a while, then every reply read. tendril-sim (the worm arm
// and the LingXtend arm) as child processes on real pseudo-terminals; the replies (hundreds of
// kilobytes, far more than any buffer on the way holds) must all arrive, each exactly once:
// the simulator stops reading while its output cannot be written, as a serial line with
// hardware handshake would, and drops nothing while the client is connected.
//
// Every wait is for an outcome with a generous limit; nothing asserts a time.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "sim_process.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::e2e {
namespace {

using namespace std::chrono_literals;

struct Counts {
  long status = 0;  // `status ...` lines: replies to `?`
  long param = 0;   // `param NAME ...` lines of `get NAME`
  long info = 0;    // `info ...` lines
  long ok = 0;
  long other = 0;  // anything else (a cut line, an error)
  std::vector<std::string> others;
};

// Reads lines from `port` until `oks` ok lines have come (or 120 s have passed), then for
// another half second in case anything follows.
Counts read_replies(link::SerialPort& port, long oks, const std::string& param_prefix) {
  Counts c;
  std::string buf;
  const auto end = std::chrono::steady_clock::now() + 120s;
  auto quiet_until = std::chrono::steady_clock::time_point::max();
  while (std::chrono::steady_clock::now() < std::min(end, quiet_until)) {
    char chunk[4096];
    const std::size_t n = port.read(chunk, sizeof chunk, 100ms);
    buf.append(chunk, n);
    for (std::size_t nl; (nl = buf.find('\n')) != std::string::npos;) {
      std::string line = buf.substr(0, nl);
      buf.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.rfind("status ", 0) == 0) {
        ++c.status;
      } else if (line.rfind(param_prefix, 0) == 0) {
        ++c.param;
      } else if (line.rfind("info ", 0) == 0) {
        ++c.info;
      } else if (line == "ok") {
        ++c.ok;
      } else {
        ++c.other;
        if (c.others.size() < 5) c.others.push_back(line);
      }
    }
    if (c.ok >= oks && quiet_until == std::chrono::steady_clock::time_point::max()) {
      quiet_until = std::chrono::steady_clock::now() + 500ms;
    }
  }
  return c;
}

// Writes `requests` to `port` from a thread of its own, as a client that pipelines does: the
// writes wait in the kernel while the simulator reads nothing (back-pressure); reading the
// replies lets them through. Then sleeps `late` before reading (the reader is slow) and returns
// what was read; `wrote` tells whether every byte went out.
Counts pipeline(link::SerialPort& port, const std::string& requests, std::chrono::seconds late,
                long oks, bool& wrote) {
  std::atomic<bool> ok{false};
  std::thread writer([&] {
    try {
      port.write(requests, 120s);
      ok = true;
    } catch (const std::exception&) {
    }
  });
  std::this_thread::sleep_for(late);  // the client reads nothing for a while
  const Counts c = read_replies(port, oks, "param ");
  writer.join();
  wrote = ok;
  return c;
}

std::string first_others(const Counts& c) {
  std::string s;
  for (const std::string& l : c.others) s += "\n  '" + l + "'";
  return s;
}

// 1500 status queries and 1500 `get` lines, interleaved, then one more `get` as the last
// request: 3001 replies, about 330 kB.
TEST(PipelinedEndToEnd, WormArmAnswersEveryRequestOfAPipelineReadLate) {
  SimProcess sim({"--calibrated"}, {TENDRIL_SIM, true});
  ASSERT_FALSE(sim.port().empty());
  link::SerialPort port(sim.port());
  std::string requests;
  for (int i = 0; i < 1500; ++i) requests += "?get speed_mm_s\n";
  requests += "get joint_speed_deg_s\n";
  bool wrote = false;
  const Counts c = pipeline(port, requests, 2s, 1501, wrote);
  EXPECT_TRUE(wrote);
  EXPECT_EQ(c.status, 1500);
  EXPECT_EQ(c.param, 1501);
  EXPECT_EQ(c.ok, 1501);
  EXPECT_EQ(c.other, 0) << first_others(c);
  EXPECT_TRUE(sim.running());
  EXPECT_EQ(sim.err().find("lost"), std::string::npos) << sim.err();
}

// 3000 status queries, then `info`: 3001 replies, about 600 kB.
TEST(PipelinedEndToEnd, LingxtendArmAnswersEveryRequestOfAPipelineReadLate) {
  SimProcess sim({"--arm", "lingxtend", "--bus", "sim", "--calibrated"}, {TENDRIL_SIM, true});
  ASSERT_FALSE(sim.port().empty());
  link::SerialPort port(sim.port());
  bool wrote = false;
  const Counts c = pipeline(port, std::string(3000, '?') + "info\n", 2s, 1, wrote);
  EXPECT_TRUE(wrote);
  EXPECT_EQ(c.status, 3000);
  EXPECT_GT(c.info, 0);
  EXPECT_EQ(c.ok, 1);
  EXPECT_EQ(c.other, 0) << first_others(c);
  EXPECT_TRUE(sim.running());
  EXPECT_EQ(sim.err().find("lost"), std::string::npos) << sim.err();
}

}  // namespace
}  // namespace tendril::e2e
