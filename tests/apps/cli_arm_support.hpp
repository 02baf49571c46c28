// A simulated arm that several `tendril` arm commands run on in turn, in this process and in
// simulated time, with what each printed and its exit code.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "arm_commands.hpp"
#include "arm_teleop.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::cli_test {

struct ArmRun {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr

  // stdout as JSON (a test failure and null when it is not).
  nlohmann::json json() const {
    nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "stdout is not JSON:\n" << out << "\nstderr:\n" << err;
    return j.is_discarded() ? nlohmann::json() : j;
  }
  // The stderr lines.
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
};

class SimArm {
 public:
  explicit SimArm(bool calibrated = true)
      : arm_(options(calibrated)), link_(arm_, cli::PortOptions{}) {}

  // Runs `tendril ARGS...` on this arm. `interrupted` stands for Ctrl-C; `keys` for teleop.
  ArmRun run(const std::vector<std::string>& args, std::function<bool()> interrupted = nullptr,
             cli::KeySource* keys = nullptr) {
    std::ostringstream out, err;
    cli::ArmIo io;
    io.out = &out;
    io.err = &err;
    io.interrupted = std::move(interrupted);
    io.keys = keys;
    ArmRun r;
    r.exit_code = cli::run_arm_command_line(args, link_, io);
    r.out = out.str();
    r.err = err.str();
    return r;
  }

  // `status --json`, checked to succeed.
  nlohmann::json status() {
    const ArmRun r = run({"status", "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.json();
  }

  sim::VirtualArm& arm() { return arm_; }
  cli::ArmLink& link() { return link_; }

 private:
  static sim::VirtualArmOptions options(bool calibrated) {
    sim::VirtualArmOptions o;
    o.calibrated = calibrated;
    return o;
  }
  sim::VirtualArm arm_;
  cli::ArmLink link_;
};

// Checks a failed run: exit code, and one error line "tendril: error CODE NAME: ..." on stderr
// that mentions every string of `mentions`.
inline void expect_arm_error(const ArmRun& r, int code, const std::string& name, int exit_code,
                             const std::vector<std::string>& mentions = {}) {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  const std::string head = "tendril: error " + std::to_string(code) + " " + name + ": ";
  EXPECT_EQ(lines[0].rfind(head, 0), 0u) << lines[0];
  for (const std::string& m : mentions)
    EXPECT_NE(lines[0].find(m), std::string::npos) << "'" << m << "' not in: " << lines[0];
}

// The three numbers of a JSON array.
inline std::array<double, 3> vec3(const nlohmann::json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

}  // namespace tendril::cli_test
