// The arm commands for tuning and scripting, in this process on the simulated arm: params,
// send, record (a row per control cycle) and teleop driven by a scripted key stream.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "cli_arm_support.hpp"

namespace tendril::cli_test {
namespace {

// A temporary file name, removed at the end of the test.
class TempPath {
 public:
  explicit TempPath(const std::string& suffix) {
    path_ = (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) +
            "tendril_arm_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++) +
            suffix;
  }
  ~TempPath() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::string path_;
};

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    for (char c : line) {
      if (c == ',') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(CliArmParams, GetSetAndRefusals) {
  SimArm sim;
  const ArmRun g = sim.run({"params", "speed_mm_s", "--json"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const nlohmann::json p = g.json()["params"];
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0]["name"], "speed_mm_s");
  EXPECT_EQ(p[0]["unit"], "mm/s");
  EXPECT_DOUBLE_EQ(p[0]["value"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(p[0]["min"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p[0]["max"].get<double>(), 1500.0);

  const ArmRun s = sim.run({"params", "speed_mm_s", "42.5", "--json"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(s.json()["set"], "speed_mm_s");
  EXPECT_DOUBLE_EQ(s.json()["params"][0]["value"].get<double>(), 42.5);
  const ArmRun t = sim.run({"params", "speed_mm_s"});
  EXPECT_NE(t.out.find("speed_mm_s"), std::string::npos);
  EXPECT_NE(t.out.find("42.5  mm/s"), std::string::npos) << t.out;

  expect_arm_error(sim.run({"params", "speed_mm_s", "5000"}), 100, "invalid_argument", 1,
                   {"5000", "1500"});
  expect_arm_error(sim.run({"params", "speed_mm_s", "fast"}), 100, "invalid_argument", 1, {"fast"});
  expect_arm_error(sim.run({"params", "no_such_param"}), 406, "unknown_parameter", 1,
                   {"no_such_param"});
  // The refused values changed nothing.
  EXPECT_DOUBLE_EQ(
      sim.run({"params", "speed_mm_s", "--json"}).json()["params"][0]["value"].get<double>(), 42.5);
}

TEST(CliArmParams, ListsThemAll) {
  SimArm sim;
  const ArmRun r = sim.run({"params", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json p = r.json()["params"];
  EXPECT_EQ(p.size(), static_cast<std::size_t>(sim.arm().controller().param_count()));
  bool found = false;
  for (const auto& e : p) found = found || e["name"] == "collision_v";
  EXPECT_TRUE(found);
  const ArmRun text = sim.run({"params"});
  EXPECT_EQ(text.out.rfind("name ", 0), 0u) << text.out;
  EXPECT_NE(text.out.find("loop_hz"), std::string::npos);
}

TEST(CliArmSend, PrintsEveryReplyLine) {
  SimArm sim;
  const ArmRun r = sim.run({"send", "get speed_mm_s", "status"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("param speed_mm_s 100 mm/s [1, 1500]\nok\nstatus state=idle", 0), 0u)
      << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - 3), "ok\n") << r.out;
  const ArmRun q = sim.run({"send", "?"});
  EXPECT_EQ(q.out.rfind("status state=idle ", 0), 0u) << q.out;
}

TEST(CliArmSend, StopsAtTheFirstError) {
  SimArm sim;
  const ArmRun r = sim.run({"send", "fly 1 2", "gripper close"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "error 400 unknown_command: 'fly' is not a command (help lists them)\n");
  EXPECT_EQ(r.err_lines().size(), 1u);
  EXPECT_NE(r.err.find("tendril: error 400 unknown_command: fly 1 2: "), std::string::npos);
  EXPECT_EQ(sim.status()["gripper"], "open");  // the second line was not sent
}

TEST(CliArmRecord, OneRowPerControlCycle) {
  SimArm sim;
  TempPath csv(".csv");
  const ArmRun r =
      sim.run({"record", "--out", csv.path(), "--json", "--", "move", "450", "20", "550"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["source"], "control_cycle");
  EXPECT_LT(j["command"]["distance_mm"].get<double>(), 1.0);

  const auto rows = read_csv(csv.path());
  ASSERT_GT(rows.size(), 100u);
  const std::vector<std::string> header = {
      "t_s",         "state",  "target_q1_deg", "target_q2_deg", "target_q3_deg",
      "q1_deg",      "q2_deg", "q3_deg",        "target_x_mm",   "target_y_mm",
      "target_z_mm", "x_mm",   "y_mm",          "z_mm"};
  EXPECT_EQ(rows[0], header);
  EXPECT_EQ(static_cast<long>(rows.size() - 1), j["rows"].get<long>());
  // 1 kHz: consecutive rows are one control period apart, none missing.
  double prev = std::stod(rows[1][0]);
  for (std::size_t i = 2; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), header.size()) << "row " << i;
    const double t = std::stod(rows[i][0]);
    ASSERT_NEAR(t - prev, 0.001, 1e-9) << "row " << i;
    prev = t;
  }
  // Commanded and measured agree at the end, on the target.
  const auto& last = rows.back();
  EXPECT_EQ(last[1], "idle");
  EXPECT_NEAR(std::stod(last[8]), 450, 0.01);
  EXPECT_NEAR(std::stod(last[11]), 450, 1.0);
  EXPECT_NEAR(std::stod(last[12]), 20, 1.0);
  EXPECT_NEAR(std::stod(last[13]), 550, 1.0);
  // Somewhere on the way it moved.
  bool moving = false;
  for (std::size_t i = 1; i < rows.size(); ++i) moving = moving || rows[i][1] == "moving";
  EXPECT_TRUE(moving);
}

TEST(CliArmRecord, ForSecondsWithoutACommand) {
  SimArm sim;
  TempPath csv(".csv");
  const ArmRun r = sim.run({"record", "--out", csv.path(), "--for", "0.25"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = read_csv(csv.path());
  EXPECT_NEAR(static_cast<double>(rows.size() - 1), 250.0, 1.0);
  EXPECT_NE(r.out.find("every control cycle"), std::string::npos) << r.out;
  expect_arm_error(sim.run({"record", "--out", csv.path()}), 100, "invalid_argument", 1, {"--for"});
  expect_arm_error(sim.run({"record", "--out", csv.path(), "--", "teleop"}), 100,
                   "invalid_argument", 1, {"teleop"});
}

TEST(CliArmRecord, TheCommandsErrorEndsTheRecording) {
  SimArm sim;
  TempPath csv(".csv");
  expect_arm_error(sim.run({"record", "--out", csv.path(), "--", "joints", "0", "90", "-30"}), 201,
                   "joint_limit", 2);
  EXPECT_EQ(read_csv(csv.path()).front().front(), "t_s");
  // Recording stopped: cycles run after it leave the file alone.
  const std::size_t rows = read_csv(csv.path()).size();
  sim.arm().run_for(0.1);
  EXPECT_EQ(read_csv(csv.path()).size(), rows);
}

std::vector<std::string> keys_then_wait(std::vector<std::string> keys, int turns) {
  for (int i = 0; i < turns; ++i) keys.push_back("");
  return keys;
}

TEST(CliArmTeleop, ScriptedKeysStepTheTarget) {
  SimArm sim;
  // +x by the default 5 mm twice (w, then the up arrow split across two reads), the 20 mm
  // step and +y once (a), the 1 mm step and -z once (PgDn), then quit.
  std::vector<std::string> script = keys_then_wait({"w"}, 60);
  script.push_back("\x1b[");
  script.push_back("A");
  script = keys_then_wait(script, 60);
  script.push_back("3a");
  script = keys_then_wait(script, 100);
  script.push_back("1\x1b[6~");
  script = keys_then_wait(script, 100);
  script.push_back("c");
  script = keys_then_wait(script, 10);
  script.push_back("q");
  cli::ScriptedKeys keys(script);
  const ArmRun r = sim.run({"teleop", "--json"}, nullptr, &keys);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::size_t brace = r.out.find("\n{");
  ASSERT_NE(brace, std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(brace + 1));
  EXPECT_EQ(j["commands"], 5);  // point x 5, point x 5, point y 20, point z -1, gripper close
  EXPECT_EQ(j["refused"], 0);
  const auto target = vec3(j["status"]["target_endpoint_mm"]);
  // Quitting stops point mode with a controlled stop: the target ends within a fraction of a
  // millimetre of the stepped one.
  EXPECT_NEAR(target[0], 485.0, 0.2);
  EXPECT_NEAR(target[1], 20.0, 0.2);
  EXPECT_NEAR(target[2], 599.0, 0.2);
  EXPECT_EQ(j["status"]["gripper"], "closed");
  EXPECT_NE(j["status"]["state"], "holding");  // quit left point mode
  // The status lines the loop drew, one per action when not on a terminal.
  EXPECT_NE(r.out.find("point x 5: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("point y 20: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("point z -1: ok"), std::string::npos) << r.out;
}

TEST(CliArmTeleop, RefusedStepsAreShownNotFatal) {
  SimArm sim;
  // 20 mm steps up until the arm cannot reach any farther, then quit.
  std::vector<std::string> script = {"3"};
  for (int i = 0; i < 30; ++i) script.push_back("r");
  script.push_back("q");
  cli::ScriptedKeys keys(script);
  const ArmRun r = sim.run({"teleop"}, nullptr, &keys);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("point z 20: error 20"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("refused"), std::string::npos);
}

}  // namespace
}  // namespace tendril::cli_test
