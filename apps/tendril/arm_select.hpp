// Which arm a command works on: --arm NAME picks a built-in model, --model FILE reads one from
// disk instead.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "tendril/arms/worm3dof_model.hpp"

namespace tendril::cli {

struct ArmOptions {
  std::string arm = "worm3dof";
  std::string model_file;  // empty: the built-in model of `arm`
};

// Adds --arm and --model to a command.
void add_arm_options(CLI::App& cmd, ArmOptions& opt);

// The model a command computes with.
struct Arm {
  std::string name;    // "worm3dof"
  std::string origin;  // "built-in" or the model file's path
  worm3dof::Model<double> model;
};

// Loads the selected arm. Throws CliError: 100 invalid_argument for an unknown arm name,
// 900 model_error for a model file that cannot be read or fails a check (the message names
// the file and the key).
Arm select_arm(const ArmOptions& opt);

}  // namespace tendril::cli
