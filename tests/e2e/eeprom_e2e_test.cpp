// `--eeprom FILE` end to end: tendril-sim (and tendril-hil, the firmware on the simulated
// Mega) as child processes on real pseudo-terminals, parameters set with the `tendril`
// program, the simulator killed with SIGKILL (a crash: nothing of it runs at exit) and
// started again on the same file. What the controller answered as stored is there; an empty
// file is a first start said on the console; an image cut short is 516.
//
// Every wait is for an outcome with a generous limit; nothing asserts a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"
#include "sim_process.hpp"
#include "support/temp_dir.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/controller/param_store.hpp"

namespace tendril::e2e {
namespace {

using cli_test::CliRun;
using cli_test::run_tendril;
using test::file_bytes;
using test::put_file;
using test::TempDir;

CliRun arm(const SimProcess& sim, std::vector<std::string> args) {
  args.push_back("--port");
  args.push_back(sim.port());
  return run_tendril(args);
}

// The value of parameter `name` as the controller reports it (`tendril params NAME`).
double param(const SimProcess& sim, const std::string& name) {
  const CliRun r = arm(sim, {"params", name, "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.json()["params"][0]["value"].get<double>();
}

std::string fault(const SimProcess& sim) {
  const CliRun r = arm(sim, {"status", "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.json()["fault"].get<std::string>();
}

// The parameters of the stored image in `path`; false while it does not parse.
bool stored_params(const std::string& path, controller::Params<float>& p) {
  const std::string bytes = file_bytes(path);
  if (bytes.size() < controller::k_param_image_size) return false;
  u8 img[controller::k_param_image_size];
  std::copy_n(bytes.begin(), controller::k_param_image_size, img);
  const auto r = controller::parse_params(img, true, worm3dof::default_model<float>(), p);
  return r.outcome == controller::LoadOutcome::Loaded;
}

// Waits (up to 60 s) until the image in `path` holds speed_mm_s and joint_speed_deg_s.
bool wait_stored(const std::string& path, float speed_mm_s, float joint_speed_deg_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (true) {
    controller::Params<float> p;
    if (stored_params(path, p) && p[controller::ParamId::SpeedMmS] == speed_mm_s &&
        p[controller::ParamId::JointSpeedDegS] == joint_speed_deg_s) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

struct Simulator {
  const char* name;
  std::string program;
};

class EepromFileEndToEnd : public ::testing::TestWithParam<Simulator> {
 protected:
  SimProcessOptions options() const { return {GetParam().program, true}; }
  bool hil() const { return std::string(GetParam().name) == "Hil"; }
};

TEST_P(EepromFileEndToEnd, WhatWasStoredSurvivesAKill) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  {
    SimProcess sim({"--eeprom", f}, options());
    ASSERT_FALSE(sim.port().empty());
    EXPECT_NE(sim.err().find("no EEPROM image " + f + " yet: a first start"), std::string::npos)
        << sim.err();
    ASSERT_EQ(param(sim, "speed_mm_s"), 100);
    CliRun r = arm(sim, {"params", "speed_mm_s", "55"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = arm(sim, {"params", "joint_speed_deg_s", "7"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (hil()) {
      // The board answers at once and writes its EEPROM in the background (3.4 ms a byte):
      // wait until the file holds what the board's EEPROM holds, as a power cut would find it.
      ASSERT_TRUE(wait_stored(f, 55, 7)) << "the file never followed the board's EEPROM";
    }
    sim.crash();
  }
  SimProcess again({"--eeprom", f}, options());
  ASSERT_FALSE(again.port().empty());
  EXPECT_EQ(again.err().find("first start"), std::string::npos) << again.err();
  EXPECT_EQ(param(again, "speed_mm_s"), 55);
  EXPECT_EQ(param(again, "joint_speed_deg_s"), 7);
  EXPECT_EQ(fault(again), "none");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"params.eeprom"}) << "no temporary file left";
}

TEST_P(EepromFileEndToEnd, AnEmptyFileIsAFirstStartSaidOnTheConsole) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  put_file(f, "");
  SimProcess sim({"--eeprom", f}, options());
  ASSERT_FALSE(sim.port().empty());
  EXPECT_NE(sim.err().find("the EEPROM image " + f + " is empty: a first start on the defaults"),
            std::string::npos)
      << sim.err();
  EXPECT_EQ(fault(sim), "none");
  EXPECT_EQ(param(sim, "speed_mm_s"), 100);
}

// The first two bytes of an image (its magic) and nothing else: cut short, so corrupt (516),
// not an image of another version (517).
TEST_P(EepromFileEndToEnd, AnImageCutShortIsCorrupt516) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  put_file(f, "TW");
  SimProcess sim({"--eeprom", f}, options());
  ASSERT_FALSE(sim.port().empty());
  EXPECT_EQ(fault(sim), "params_corrupt");
  const std::string err = sim.err();
  EXPECT_NE(err.find("holds 2 bytes, less than the 4096-byte EEPROM"), std::string::npos) << err;
  EXPECT_NE(err.find("event boot worm3dof 0.1.0 516 params_corrupt"), std::string::npos) << err;
  EXPECT_EQ(param(sim, "speed_mm_s"), 100) << "the defaults";
  EXPECT_EQ(file_bytes(f), "TW") << "left as found until the alarm is cleared";
}

INSTANTIATE_TEST_SUITE_P(, EepromFileEndToEnd,
                         ::testing::Values(Simulator{"Sim", TENDRIL_SIM}
#ifdef TENDRIL_HIL
                                           ,
                                           Simulator{"Hil", TENDRIL_HIL}
#endif
                                           ),
                         [](const ::testing::TestParamInfo<Simulator>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace tendril::e2e
