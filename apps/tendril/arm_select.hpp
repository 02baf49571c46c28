// Which arm a command works on: --arm NAME picks a built-in model, --model FILE reads one from
// disk instead.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/worm3dof_model.hpp"

namespace tendril::cli {

struct ArmOptions {
  std::string arm = "worm3dof";
  std::string model_file;  // empty: the built-in model of `arm`
};

// Adds --arm and --model to a command.
void add_arm_options(CLI::App& cmd, ArmOptions& opt);

// The kinematics the arm's model belongs to.
enum class ArmKind {
  Worm3dof,   // `model`
  Lingxtend,  // `lingxtend`
};

// The model a command computes with: the field of its kind is set, the other is left empty.
struct Arm {
  std::string name;    // "worm3dof" or "lingxtend"
  std::string origin;  // "built-in" or the model file's path
  worm3dof::Model<double> model;
  ArmKind kind = ArmKind::Worm3dof;
  lingxtend::Model<double> lingxtend{};
};

// Loads the selected arm. Throws CliError: 100 invalid_argument for an unknown arm name,
// 900 model_error for a model file that cannot be read or fails a check (the message names
// the file and the key).
Arm select_arm(const ArmOptions& opt);

// Throws CliError (100) unless the arm is of `kind`: "<command> ... works only for --arm X".
void require_kind(const Arm& arm, ArmKind kind, const std::string& command);

}  // namespace tendril::cli
