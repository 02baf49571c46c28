// End to end over a real pseudo-terminal: tendril-sim (the controller on the simulated plant,
// in real time) as a child process, driven by the `tendril` program with --port, and a stream
// of random garbage lines through SerialPort and LineClient.
//
// Every wait is for something to happen (a line, a reply, the child's exit) with a generous
// limit, never a sleep: the tests hold on a loaded machine.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "cli_runner.hpp"
#include "sim_process.hpp"
#include "support/sweep.hpp"
#include "tendril/link/line_client.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::e2e {
namespace {

using cli_test::CliRun;
using cli_test::run_tendril;

// `tendril ARGS... --port PORT`.
CliRun arm(const SimProcess& sim, std::vector<std::string> args) {
  args.push_back("--port");
  args.push_back(sim.port());
  return run_tendril(args);
}

nlohmann::json status(const SimProcess& sim) {
  const CliRun r = arm(sim, {"status", "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "no notice: the port was given";
  return r.json();
}

double dist_to(const nlohmann::json& v, double x, double y, double z) {
  const double dx = v[0].get<double>() - x, dy = v[1].get<double>() - y,
               dz = v[2].get<double>() - z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

TEST(EndToEnd, CalibrateMoveCircleAlarmAndClear) {
  SimProcess sim({});
  ASSERT_FALSE(sim.port().empty());

  nlohmann::json s = status(sim);
  EXPECT_EQ(s["state"], "uncalibrated");
  EXPECT_FALSE(s["simulated"].get<bool>());  // to the program it is a serial port
  EXPECT_EQ(s["link"], sim.port());

  cli_test::expect_error(arm(sim, {"move", "400", "0", "500"}), 405, "not_calibrated", 5,
                         {"calibrate"});

  CliRun r = arm(sim, {"calibrate", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["status"]["state"], "idle");

  r = arm(sim, {"move", "400", "0", "500", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_LT(r.json()["distance_mm"].get<double>(), 1.0);
  s = status(sim);
  EXPECT_EQ(s["state"], "idle");
  EXPECT_LT(dist_to(s["endpoint_mm"], 400, 0, 500), 1.0) << s.dump();

  r = arm(sim, {"run", "circle", "xy", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_GT(r.json()["time_s"].get<double>(), 2.0);
  s = status(sim);
  EXPECT_EQ(s["state"], "idle");
  EXPECT_EQ(s["fault"], "none");

  // The unreachable target: the controller's code (along the line a joint range ends it
  // first, else the reach), nothing moves.
  const nlohmann::json before = s["endpoint_mm"];
  r = arm(sim, {"move", "2000", "0", "0", "--json"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const int code = r.json()["error"]["code"].get<int>();
  EXPECT_TRUE(code == 200 || code == 201) << r.err;

  // An alarm latches until cleared.
  r = arm(sim, {"estop", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["status"]["fault"], "emergency_stop");
  cli_test::expect_error(arm(sim, {"joints", "0", "90", "-90"}), 500, "alarm_latched", 5,
                         {"emergency_stop"});
  r = arm(sim, {"clear", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["status"]["state"], "idle");
  s = status(sim);
  EXPECT_EQ(s["fault"], "none");
  EXPECT_LT(dist_to(s["endpoint_mm"], before[0].get<double>(), before[1].get<double>(),
                    before[2].get<double>()),
            0.5);

  // Scripts: raw lines and their replies.
  r = arm(sim, {"send", "get speed_mm_s"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "param speed_mm_s 100 mm/s [1, 1500]\nok\n");
  EXPECT_TRUE(sim.running());
}

TEST(EndToEnd, RecordOverThePortAtTheReportRate) {
  SimProcess sim({"--calibrated"});
  ASSERT_FALSE(sim.port().empty());
  cli_test::TempFile csv("", ".csv");
  const CliRun r = run_tendril({"record", "--port", sim.port(), "--out", csv.path(), "--rate", "20",
                                "--json", "--", "move", "450", "0", "550"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["source"], "status_report");
  // At least the reports of the motion's duration at 20 Hz (and the replies to the queries).
  const double seconds = j["duration_s"].get<double>();
  EXPECT_GE(j["rows"].get<double>(), std::floor(seconds * 20 * 0.5)) << j.dump();
}

// A line of random bytes the LineClient accepts: printable ASCII, tabs and bytes 0x80-0xFF,
// never a real-time byte, at least one non-blank; now and then longer than the controller's
// 96 characters.
std::string garbage_line(std::mt19937& rng) {
  std::uniform_int_distribution<int> len_short(1, 96), len_long(97, 180), pick(0, 99), byte(0, 255);
  const int n = pick(rng) < 5 ? len_long(rng) : len_short(rng);
  std::string s;
  while (static_cast<int>(s.size()) < n) {
    const int c = byte(rng);
    if ((c < 0x20 && c != '\t') || c == 0x7F) continue;  // the client refuses control bytes
    if (c == '?' || c == '!' || c == '~') continue;      // real-time bytes act, not reply
    s.push_back(static_cast<char>(c));
  }
  if (s.find_first_not_of(" \t") == std::string::npos) s[0] = '#';
  return s;
}

TEST(EndToEnd, GarbageGetsOneReplyPerLineAndNothingMoves) {
  SimProcess sim({"--calibrated"});
  ASSERT_FALSE(sim.port().empty());
  link::SerialPort port(sim.port());
  link::LineClientOptions o;
  o.max_request = 200;  // let over-long lines through: the controller must answer them too
  o.default_timeout = std::chrono::seconds(30);
  link::LineClient client(port, o);
  const link::StatusFields before = client.query_status(std::chrono::seconds(30));

  std::mt19937 rng(test::sweep_seed());
  const long count = test::sweep_count(10000);
  long errors = 0, overlong = 0;
  for (long i = 0; i < count; ++i) {
    const std::string line = garbage_line(rng);
    const link::Response r = client.request(line);  // throws on a missing reply
    errors += r.ok ? 0 : 1;
    if (r.code == 402) ++overlong;
    ASSERT_TRUE(r.data.empty()) << "line " << i << ": " << r.line;
  }
  EXPECT_EQ(client.owed_replies(), 0u);
  EXPECT_EQ(client.unexpected_lines(), 0u) << "replies nobody asked for";
  EXPECT_EQ(errors, count) << "a random line was taken for a command";
  EXPECT_GT(overlong, 0);

  const link::StatusFields after = client.query_status(std::chrono::seconds(30));
  EXPECT_EQ(after.text("state"), "idle");
  EXPECT_EQ(after.text("q"), before.text("q"));
  EXPECT_EQ(after.text("p"), before.text("p"));
  EXPECT_EQ(after.text("tp"), before.text("tp"));
  EXPECT_EQ(after.text("fault"), "none");
}

// A joint jogged into its soft limit cannot be crept further out by jogging and clearing
// again: past its range it may only be jogged back, and `joints` brings it back in.
TEST(EndToEnd, ASoftLimitCannotBeCreptPastWithJogAndClear) {
  SimProcess sim({"--calibrated"});
  ASSERT_FALSE(sim.port().empty());
  CliRun r = arm(sim, {"params", "j1_max_deg", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double first_trip = 0;
  for (int round = 0; round < 8; ++round) {
    r = arm(sim, {"jog", "1", "+", "--duty", "50"});
    if (round > 0) {
      // Past the range: refused, naming the joint and the limit, and nothing turns.
      EXPECT_EQ(r.exit_code, 5) << r.out << r.err;
      EXPECT_NE(r.err.find("510 soft_limit"), std::string::npos) << r.err;
      EXPECT_NEAR(status(sim)["joints_deg"][0].get<double>(), first_trip, 0.1);
      continue;
    }
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json s = status(sim);
    for (int i = 0; i < 400 && s["state"] != "alarm"; ++i) s = status(sim);
    ASSERT_EQ(s["fault"], "soft_limit") << s.dump();
    for (int i = 0; i < 20; ++i) s = status(sim);  // the brake brings it to rest
    first_trip = s["joints_deg"][0].get<double>();
    EXPECT_GT(first_trip, 20.0);
    EXPECT_LT(first_trip, 24.0);
    ASSERT_EQ(arm(sim, {"clear"}).exit_code, 0);
  }
  // Back toward the range is allowed; so is a joint move that brings it inside.
  r = arm(sim, {"jog", "1", "-", "--duty", "50", "--for", "0.2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(status(sim)["joints_deg"][0].get<double>(), first_trip - 0.5);
  r = arm(sim, {"joints", "10", "90", "-90"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json s = status(sim);
  EXPECT_NEAR(s["joints_deg"][0].get<double>(), 10, 0.5) << s.dump();
  EXPECT_EQ(s["fault"], "none");
}

}  // namespace
}  // namespace tendril::e2e
