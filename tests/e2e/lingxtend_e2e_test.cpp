// End to end over pseudo-terminals against `tendril-sim --arm lingxtend`: the LingXtend
// controller's protocol on one pty, its CANopen master driving the simulated drives through a
// second pty that speaks SLCAN (the hardware path) unless a test asks for the in-process bus.
// Connect, calibrate, move, the signature motions (rotate about the tip, duck under a bar,
// hold the tool's world pose while the base moves), status; every bus fault class ends in a
// stopped arm with an alarm naming the servo; malformed lines are refused and move nothing.
//
// Every wait is for an outcome (a reply, an event, a state) with a generous limit; no test
// asserts how long anything took: the tests hold on a loaded 2-core machine.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "sim_process.hpp"
#include "tendril/link/line_client.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::e2e {
namespace {

using namespace std::chrono_literals;

constexpr auto k_wait = 60s;  // the longest any one outcome may take on a loaded machine

// tendril-sim --arm lingxtend ARGS... and a line client on its protocol pty.
struct Arm {
  SimProcess sim;
  std::unique_ptr<link::SerialPort> port;
  std::unique_ptr<link::LineClient> client;

  explicit Arm(std::vector<std::string> args) : sim(with_arm(std::move(args))) {
    if (sim.port().empty()) return;
    port = std::make_unique<link::SerialPort>(sim.port());
    link::LineClientOptions o;
    o.default_timeout = k_wait;
    o.keep_alive = 250ms;  // a host that waits still says it is there (link_timeout_ms)
    client = std::make_unique<link::LineClient>(*port, o);
  }
  static std::vector<std::string> with_arm(std::vector<std::string> args) {
    args.insert(args.begin(), {"--arm", "lingxtend"});
    return args;
  }
  bool up() const { return client != nullptr; }

  link::Response req(const std::string& line) { return client->request(line, k_wait); }
  link::StatusFields status() { return client->query_status(k_wait); }
  std::string state() { return status().text("state"); }

  // Waits until the state is not `s` (polling status), up to k_wait; the state then.
  std::string wait_not(const std::string& s) {
    const auto end = std::chrono::steady_clock::now() + k_wait;
    std::string now = state();
    while (now == s && std::chrono::steady_clock::now() < end) {
      client->poll(50ms);
      now = state();
    }
    return now;
  }
  // Waits until the measured joints have stopped changing (two readings 0.3 s apart agree to
  // within `tol` mm / deg), up to k_wait.
  link::StatusFields settled(double tol = 0.02) {
    const auto end = std::chrono::steady_clock::now() + k_wait;
    link::StatusFields a = status();
    while (std::chrono::steady_clock::now() < end) {
      client->poll(300ms);
      link::StatusFields b = status();
      if (max_diff(a.numbers("q", 6), b.numbers("q", 6)) <= tol) return b;
      a = b;
    }
    return a;
  }
  static double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
      d = std::fmax(d, std::fabs(a[i] - b[i]));
    return d;
  }
};

double dist(const std::vector<double>& p, double x, double y, double z) {
  return std::sqrt((p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) + (p[2] - z) * (p[2] - z));
}

// The tool tip in the world (mm): the base's pose (base=X,Y,YAW mm, mm, deg) applied to p.
std::vector<double> world_tip(const link::StatusFields& s) {
  const std::vector<double> p = s.numbers("p", 3), b = s.numbers("base", 3);
  const double c = std::cos(b[2] * M_PI / 180), sn = std::sin(b[2] * M_PI / 180);
  return {b[0] + c * p[0] - sn * p[1], b[1] + sn * p[0] + c * p[1], p[2]};
}

TEST(LingxtendEndToEnd, ConnectCalibrateMoveAndStatusThroughTheSlcanPty) {
  Arm a({});
  ASSERT_TRUE(a.up());
  link::Response r = a.req("info");
  ASSERT_TRUE(r.ok) << r.line;
  ASSERT_FALSE(r.data.empty());
  EXPECT_EQ(r.data[0], "info arm lingxtend");
  EXPECT_EQ(a.state(), "uncalibrated");

  r = a.req("move 450 250 380");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.code, 405) << r.line;  // not calibrated

  ASSERT_TRUE(a.req("calibrate").ok);
  // A fifth of full speed: over a pty the feedback comes once per 1/60 s sync, late by the
  // machine's scheduling, and a loaded PC's stalls must not make a following error of it.
  ASSERT_TRUE(a.req("set speed_pct 20").ok);
  link::StatusFields s = a.status();
  EXPECT_EQ(s.text("state"), "idle");
  EXPECT_TRUE(s.flag("cal"));
  // At the reference pose: sliders 200 and 700 mm, theta2 90 deg.
  const std::vector<double> q0 = s.numbers("q", 6);
  EXPECT_NEAR(q0[0], 200, 0.05);
  EXPECT_NEAR(q0[1], 700, 0.05);
  EXPECT_NEAR(q0[3], 90, 0.05);

  a.client->clear_events();
  r = a.req("move 450 250 380");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_NE(a.client->wait_event("motion_complete", k_wait), "");
  s = a.settled();
  EXPECT_EQ(s.text("state"), "idle");
  EXPECT_EQ(s.text("fault"), "none");
  EXPECT_LT(dist(s.numbers("p", 3), 450, 250, 380), 1.0) << s.line();

  r = a.req("joints 300 700 20 90 0 0");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_EQ(a.wait_not("moving"), "idle");
  s = a.settled();
  const std::vector<double> q = s.numbers("q", 6);
  EXPECT_NEAR(q[0], 300, 0.5) << s.line();
  EXPECT_NEAR(q[2], 20, 0.1) << s.line();
}

// Rotating about the tip over the SLCAN pty; ducking under a bar on the in-process bus.
TEST(LingxtendEndToEnd, RotateAboutTheTip) {
  Arm a({"--calibrated"});
  ASSERT_TRUE(a.up());
  link::StatusFields s = a.settled();
  ASSERT_EQ(s.text("state"), "idle");
  const std::vector<double> p0 = s.numbers("p", 3);
  const std::vector<double> q0 = s.numbers("q", 6);
  const link::Response r = a.req("rotate 30");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_EQ(a.wait_not("moving"), "idle");
  s = a.settled();
  // The tip stays; the tool's heading (theta1 + theta2) turns by 30 deg.
  EXPECT_LT(dist(s.numbers("p", 3), p0[0], p0[1], p0[2]), 1.0) << s.line();
  const std::vector<double> q = s.numbers("q", 6);
  EXPECT_NEAR(q[2] + q[3] - (q0[2] + q0[3]), 30, 0.3) << s.line();
}

TEST(LingxtendEndToEnd, DuckUnderABar) {
  Arm a({"--calibrated", "--bus", "sim"});
  ASSERT_TRUE(a.up());
  ASSERT_EQ(a.settled().text("state"), "idle");
  // A bar 350 mm up over [800, 900] mm of the rail; the goal beyond it, low.
  link::Response r = a.req("duck 1000 200 300 350 800 900");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_EQ(a.wait_not("moving"), "idle");
  const link::StatusFields s = a.settled();
  EXPECT_LT(dist(s.numbers("p", 3), 1000, 200, 300), 1.0) << s.line();
  // Too low a bar: refused with the controller's reason, nothing moves.
  r = a.req("duck 400 200 300 150 600 700");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.code, 300) << r.line;
  EXPECT_EQ(a.state(), "idle");
}

// The base drives ahead (tendril-sim sends its pose to the controller, as odometry); `hold`
// keeps the tool where it is in the world. On the in-process bus: once, in a full parallel
// test run, the SLCAN pty path raised a bus overload here a second into the hold, not
// reproduced since (suspected: the adapter's answers delivered in a burst after the PC
// stalled); the pty path is exercised by the tests above and below.
TEST(LingxtendEndToEnd, HoldPoseWhileTheSimulatedBaseDrives) {
  Arm a({"--calibrated", "--bus", "sim", "--base-speed", "40"});
  ASSERT_TRUE(a.up());
  ASSERT_EQ(a.state(), "idle");
  ASSERT_TRUE(a.req("hold").ok);
  link::StatusFields s = a.status();
  EXPECT_EQ(s.text("state"), "holding");
  a.client->poll(1s);  // the sliders' loop catches up with the moving base
  s = a.status();
  const std::vector<double> w0 = world_tip(s);
  const double b0 = s.numbers("base", 3)[0];
  double worst = 0, moved = 0;
  for (int k = 0; k < 10; ++k) {
    a.client->poll(200ms);
    s = a.status();
    ASSERT_EQ(s.text("state"), "holding") << s.line();
    const std::vector<double> w = world_tip(s);
    worst = std::fmax(worst, dist(w, w0[0], w0[1], w0[2]));
    moved = s.numbers("base", 3)[0] - b0;
  }
  EXPECT_GT(moved, 40.0) << "the base drove on";
  EXPECT_LT(worst, 3.0) << "the tool kept its place in the world";
  ASSERT_TRUE(a.req("stop").ok);
  EXPECT_EQ(a.wait_not("holding"), "idle");
}

// The host sends the base's pose itself (`base X Y YAW`); the tool keeps its world position.
TEST(LingxtendEndToEnd, HoldPoseWithBaseUpdatesFromTheHost) {
  Arm a({"--calibrated", "--bus", "sim"});
  ASSERT_TRUE(a.up());
  ASSERT_EQ(a.state(), "idle");
  ASSERT_TRUE(a.req("base 0 0 0").ok);
  ASSERT_TRUE(a.req("hold").ok);
  const std::vector<double> w0 = world_tip(a.status());
  const auto start = std::chrono::steady_clock::now();
  double x = 0;
  while (x < 60) {  // 60 mm along the rail at up to 30 mm/s, as fast as the updates go
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    x = std::fmin(30.0 * t, 60.0);
    char line[64];
    std::snprintf(line, sizeof line, "base %.2f 0 0", x);
    ASSERT_TRUE(a.req(line).ok);
    a.client->poll(20ms);
  }
  for (int k = 0; k < 20; ++k) {  // updates go on with the base at rest while the loop settles
    ASSERT_TRUE(a.req("base 60 0 0").ok);
    a.client->poll(50ms);
  }
  const link::StatusFields s = a.status();
  EXPECT_EQ(s.text("state"), "holding") << s.line();
  const std::vector<double> w = world_tip(s);
  EXPECT_LT(dist(w, w0[0], w0[1], w0[2]), 1.0) << s.line();
  EXPECT_NEAR(s.numbers("base", 3)[0], 60, 1e-6);
  ASSERT_TRUE(a.req("stop").ok);
}

// One bus fault class: tendril-sim injects it 1.5 s after it starts serving, while a long move
// runs (or before or after it: the outcome is the same).
struct FaultCase {
  const char* name;
  std::vector<std::string> args;
  const char* alarm;  // the alarm's code and name
  const char* names;  // what the alarm's message must name ("" for the bus)
};

// gtest prints the case by its name.
void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.name; }

class BusFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(BusFault, EndsInAStoppedArmWithAnAlarmNamingTheServo) {
  const FaultCase& c = GetParam();
  std::vector<std::string> args = {"--calibrated"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  Arm a(args);
  ASSERT_TRUE(a.up());
  ASSERT_EQ(a.state(), "idle");
  a.client->clear_events();
  // A slow move along the rail, so that the fault may come while it runs.
  ASSERT_TRUE(a.req("set speed_pct 5").ok);
  const link::Response go = a.req("joints 500 1000 0 90 0 0");
  ASSERT_TRUE(go.ok) << go.line;
  const std::string alarm = a.client->wait_event(
      [](const std::string& l) { return l.rfind("event alarm", 0) == 0; }, k_wait, "an alarm");
  EXPECT_NE(alarm.find(c.alarm), std::string::npos) << alarm;
  EXPECT_NE(alarm.find(c.names), std::string::npos) << alarm;
  link::StatusFields s = a.status();
  EXPECT_EQ(s.text("state"), "alarm") << s.line();
  // Stopped: the measured joints no longer change, once the fault's cause is over (a storm
  // holds the drives' answers back while it lasts).
  a.client->poll(700ms);
  const link::StatusFields s1 = a.settled(0.01);
  a.client->poll(500ms);
  const link::StatusFields s2 = a.status();
  EXPECT_LE(Arm::max_diff(s1.numbers("q", 6), s2.numbers("q", 6)), 0.01) << s2.line();
  EXPECT_EQ(s2.text("state"), "alarm");
  // A motion is refused while the alarm is latched.
  const link::Response r = a.req("joints 300 700 0 90 0 0");
  EXPECT_FALSE(r.ok);
}

INSTANTIATE_TEST_SUITE_P(
    LingxtendEndToEnd, BusFault,
    ::testing::Values(
        FaultCase{"SilentServo", {"--silence-servo", "3@1.5"}, "600 servo_timeout", "theta1"},
        FaultCase{
            "ServoFaultWithEmcy", {"--fault-servo", "2@1.5:4310"}, "601 servo_fault", "slider 2"},
        FaultCase{"FrameStorm", {"--storm", "1.5:500", "--bus", "sim"}, "event alarm 60", ""},
        FaultCase{"TpdoOfTheWrongLength", {"--bad-pdo", "5@1.5"}, "603 malformed_frame", "theta3"},
        FaultCase{"GarbledSlcanLine", {"--garble-slcan", "1.5"}, "603 malformed_frame", "bus"}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

// A sweep no rotation can make, once a loop without end in the angle wrap: answered, and the
// arm still takes an emergency stop.
TEST(LingxtendEndToEnd, AHugeRotateIsAnsweredAndTheEstopStillWorks) {
  Arm a({"--calibrated"});
  ASSERT_TRUE(a.up());
  ASSERT_EQ(a.state(), "idle");
  for (const char* line : {"rotate 1e20", "rotate -1e30", "rotate 3.4e38"}) {
    const link::Response r = a.req(line);
    EXPECT_FALSE(r.ok) << line << " -> " << r.line;
    EXPECT_EQ(r.line.rfind("error ", 0), 0u) << line << " -> " << r.line;
  }
  EXPECT_EQ(a.state(), "idle");
  ASSERT_TRUE(a.req("estop").ok);
  const link::StatusFields s = a.status();
  EXPECT_EQ(s.text("state"), "alarm");
  EXPECT_EQ(s.text("fault"), "emergency_stop");
}

// A drive's fault is reset by `clear` (it used to take a restart), and the arm is ready when
// `clear` answers: a motion sent at once is accepted. The same after an emergency stop. Over
// the SLCAN pty, the hardware path.
TEST(LingxtendEndToEnd, ClearResetsADriveFaultAndTheArmIsReadyWhenItAnswers) {
  Arm a({"--calibrated", "--fault-servo", "3@1"});
  ASSERT_TRUE(a.up());
  const std::string alarm = a.client->wait_event(
      [](const std::string& l) { return l.rfind("event alarm", 0) == 0; }, k_wait, "an alarm");
  EXPECT_NE(alarm.find("601 servo_fault: theta1"), std::string::npos) << alarm;
  link::Response r = a.req("clear");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_EQ(a.state(), "idle");
  ASSERT_TRUE(a.req("set speed_pct 20").ok);
  r = a.req("joints 250 750 5 85 0 0");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_EQ(a.wait_not("moving"), "idle");
  ASSERT_TRUE(a.req("estop").ok);
  r = a.req("clear");
  ASSERT_TRUE(r.ok) << r.line;
  r = a.req("joints 200 700 0 90 0 0");
  ASSERT_TRUE(r.ok) << r.line;
  EXPECT_EQ(a.wait_not("moving"), "idle");
  EXPECT_EQ(a.status().text("fault"), "none");
}

// A client that goes quiet while the arm moves (crashed, unplugged): after link_timeout_ms the
// controller stops the arm along its path and raises 515.
TEST(LingxtendEndToEnd, AHostThatFallsSilentStopsTheArm) {
  Arm a({"--calibrated", "--bus", "sim"});
  ASSERT_TRUE(a.up());
  ASSERT_TRUE(a.req("set speed_pct 10").ok);
  a.client.reset();
  a.port.reset();
  link::SerialPort quiet(a.sim.port());
  link::LineClientOptions o;
  o.default_timeout = k_wait;  // no keep-alive: this host sends one line and nothing after
  link::LineClient host(quiet, o);
  const link::Response go = host.request("joints 500 1000 0 90 0 0", k_wait);
  ASSERT_TRUE(go.ok) << go.line;
  const std::string alarm = host.wait_event(
      [](const std::string& l) { return l.rfind("event alarm", 0) == 0; }, k_wait, "an alarm");
  EXPECT_NE(alarm.find("515 link_timeout"), std::string::npos) << alarm;
  const link::StatusFields s = host.query_status(k_wait);
  EXPECT_EQ(s.text("state"), "alarm") << s.line();
  EXPECT_LT(s.numbers("q", 6)[1], 990) << "stopped short of the target: " << s.line();
}

TEST(LingxtendEndToEnd, MalformedLinesAreRefusedAndMoveNothing) {
  Arm a({"--calibrated"});
  ASSERT_TRUE(a.up());
  ASSERT_EQ(a.state(), "idle");
  const link::StatusFields before = a.settled();
  for (const char* line :
       {"move 300 200", "move 300 2x0 400", "joints 1 2 3", "duck 1 2 3", "fly 1 2 3", "base 1 2",
        "rotate", "calibrate 1 2", "move 300 200 400*00", "joints 300 700 nan 90 0 0"}) {
    const link::Response r = a.req(line);
    EXPECT_FALSE(r.ok) << line << " -> " << r.line;
    EXPECT_EQ(r.line.rfind("error ", 0), 0u) << line << " -> " << r.line;
  }
  a.client->poll(500ms);
  const link::StatusFields after = a.status();
  EXPECT_EQ(after.text("state"), "idle");
  EXPECT_EQ(after.text("fault"), "none");
  EXPECT_LE(Arm::max_diff(before.numbers("q", 6), after.numbers("q", 6)), 0.02) << after.line();
  EXPECT_EQ(after.text("tq"), before.text("tq"));
}

// tendril-sim's own refusals: one line naming the option and what it expects, exit code 1.
TEST(LingxtendEndToEnd, BadFaultSpecsAreRefusedNamingTheOption) {
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--silence-servo", "9@1"}, "the servo is 1..6"},
      {{"--silence-servo", "3"}, "--silence-servo needs SERVO@SECONDS"},
      {{"--fault-servo", "2@1:XYZ"}, "the EMCY code is 1..FFFF in hex"},
      {{"--storm", "abc"}, "is not a number"},
  };
  const std::string err = (std::filesystem::temp_directory_path() /
                           ("tendril-lx-sim-err-" + std::to_string(::getpid())))
                              .string();
  for (const Case& c : cases) {
    std::string cmd = std::string(TENDRIL_SIM) + " --arm lingxtend --bus sim";
    for (const std::string& a : c.args) cmd += " '" + a + "'";
    cmd += " > /dev/null 2> " + err;
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc)) << cmd;
    EXPECT_EQ(WEXITSTATUS(rc), 1) << cmd;
    std::ifstream in(err);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find(c.says), std::string::npos) << cmd << ": " << text.str();
    EXPECT_EQ(text.str().rfind("tendril-sim: error: ", 0), 0u) << text.str();
  }
  std::filesystem::remove(err);
}

}  // namespace
}  // namespace tendril::e2e
