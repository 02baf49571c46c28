#include "arm_select.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "error.hpp"
#include "numbers.hpp"
#include "tendril/host/model_file.hpp"

namespace tendril::cli {

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

void add_arm_options(CLI::App& cmd, ArmOptions& opt) {
  cmd.add_option("--arm", opt.arm,
                 "Arm to compute for; built in: " + joined(host::builtin_arm_names()))
      ->type_name("NAME")
      ->capture_default_str();
  cmd.add_option("--model", opt.model_file,
                 "Read the arm's model from this YAML file instead of the built-in one "
                 "(format of models/<arm>.yaml)")
      ->type_name("FILE");
}

Arm select_arm(const ArmOptions& opt) {
  const std::string name = unguard(opt.arm);
  const std::vector<std::string> known = host::builtin_arm_names();
  if (std::find(known.begin(), known.end(), name) == known.end())
    throw CliError::input("unknown arm '" + name + "' (known arms: " + joined(known) + ")");
  // The commands implement worm3dof's and lingxtend's kinematics; a new arm needs its own.
  if (name != "worm3dof" && name != "lingxtend")
    throw CliError::input("arm '" + name +
                          "' is built in, but these commands know only worm3dof and lingxtend");
  const std::string path = unguard(opt.model_file);
  std::error_code ec;
  if (!path.empty() && std::filesystem::is_directory(path, ec))
    throw CliError::model("cannot load the model: " + path + ": is a directory, not a file");
  try {
    if (name == "lingxtend") {
      Arm a{name, path.empty() ? "built-in" : path, {}, ArmKind::Lingxtend};
      a.lingxtend = path.empty() ? host::builtin_lingxtend() : host::load_lingxtend_file(path);
      return a;
    }
    if (path.empty()) return Arm{name, "built-in", host::builtin_worm3dof()};
    return Arm{name, path, host::load_worm3dof_file(path)};
  } catch (const host::ModelError& e) {
    throw CliError::model(std::string("cannot load the model: ") + e.what());
  } catch (const std::exception& e) {
    // Anything else the YAML reader lets through is still a bad model, not a crash.
    const std::string where = opt.model_file.empty() ? "built-in " + name : opt.model_file;
    throw CliError::model("cannot load the model: " + where + ": " + e.what());
  }
}

void require_kind(const Arm& arm, ArmKind kind, const std::string& command) {
  if (arm.kind == kind) return;
  const std::string want = kind == ArmKind::Lingxtend ? "lingxtend" : "worm3dof";
  throw CliError::input(command + " works only for --arm " + want + ", not for '" + arm.name + "'");
}

}  // namespace tendril::cli
