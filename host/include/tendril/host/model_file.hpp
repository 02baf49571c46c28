// Reading arm models (models/<arm>.yaml) into the core's parameter structs.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tendril/arms/lingxtend_model.hpp"
#include "tendril/arms/worm3dof_model.hpp"

namespace tendril::host {

// A model file that is missing a key, has a value of the wrong type, or fails a check.
// The message names the file and the key.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The text of a model file; ModelError when it is missing, not a regular file or unreadable.
std::string read_model_file(const std::string& path);

// Names of the arms built into this program (their YAML is compiled in).
std::vector<std::string> builtin_arm_names();

// The YAML text of a built-in arm; throws ModelError for an unknown name.
std::string_view builtin_model_text(std::string_view arm);

// Parses a worm3dof model. `origin` names the text in error messages (a path or "built-in").
// Converts to SI and checks lengths > 0, min < max, theta4's range, positive ratios.
worm3dof::Model<double> parse_worm3dof(std::string_view yaml_text, const std::string& origin);

// The built-in worm3dof model, parsed from the embedded models/worm3dof.yaml.
worm3dof::Model<double> builtin_worm3dof();

// Reads and parses a model file from disk.
worm3dof::Model<double> load_worm3dof_file(const std::string& path);

// Parses a lingxtend model. `origin` names the text in error messages (a path or "built-in").
// Converts to SI and checks lengths > 0, min < max, the joint ranges the closed-form IK
// assumes (theta1 at most a turn wide, theta2 within +-180 deg), that the carriages' minimum
// gap keeps the pivots at least e2 apart, and that the rail leaves slider 1 some travel.
lingxtend::Model<double> parse_lingxtend(std::string_view yaml_text, const std::string& origin);

// The built-in lingxtend model, parsed from the embedded models/lingxtend.yaml.
lingxtend::Model<double> builtin_lingxtend();

// Reads and parses a lingxtend model file from disk.
lingxtend::Model<double> load_lingxtend_file(const std::string& path);

}  // namespace tendril::host
