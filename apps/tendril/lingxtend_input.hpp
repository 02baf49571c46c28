// The LingXtend arm's six inputs on the command line and in messages: "S1 S2 T1 T2 T3 T4" (mm,
// deg) as positionals or one comma-separated list, the names and units of the inputs, and the
// sentences and JSON details that name a limit (lingxtend::LimitViolation) with its numbers.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "output.hpp"
#include "tendril/arms/lingxtend.hpp"

namespace tendril::cli {

using LxInputs = lingxtend::Inputs<double>;
using LxViolation = lingxtend::LimitViolation<double>;

// "slider 1 (s1)", "theta3 (pitch)"; `input` is 1-based, 1..6.
std::string lx_input_name(int input);

// "mm" for the sliders, "deg" for the joints; rates add "/s", accelerations "/s^2".
std::string lx_unit(int input);

// SI (m, rad) to the CLI's unit of an input (mm, deg), and back.
double lx_to_user(int input, double si);
double lx_from_user(int input, double user);

// The inputs as the CLI prints them: s1, s2 in mm, theta1..theta4 in deg.
std::vector<double> lx_user_values(const LxInputs& q);

// "(s1, s2) = (200, 416) mm, theta = (0, 0, 0, 0) deg".
std::string lx_config_text(const LxInputs& q);

// {"s_mm": [s1, s2], "theta_deg": [theta1..theta4]}.
Json lx_config_json(const LxInputs& q);

// Reads six numbers (mm, mm, deg x 4) into inputs in SI; `what` names them in errors. Throws
// CliError (100) for a wrong count or a value that is not a finite number.
LxInputs lx_parse_inputs(const std::vector<std::string>& tokens, const std::string& what);

// The same from one comma-separated token ("200,416,0,0,0,0").
LxInputs lx_parse_config(const std::string& token, const std::string& what);

// A list of `n` comma-separated numbers ("300,550,650"); `names` says what each is.
std::vector<double> parse_list(const std::string& token, const std::vector<std::string>& names,
                               const std::string& what);

// The sentence that names a limit violation of a configuration, e.g. "slider 1 = -10 mm is
// before the start of the rail (slider 1 travels [0, 800] mm)". Reach here means the sliders
// too far apart for the links to close (as enforce_limits() reports it).
std::string lx_limit_message(const LxViolation& v);

// The limit for scripts: {"constraint", "input", "input_name", "value_<unit>", "min_<unit>",
// "max_<unit>"} with mm for the sliders, the gap and reach, deg for angles.
Json lx_limit_details(const LxViolation& v);

// Whether the violation's numbers are lengths (mm) rather than angles (deg).
bool lx_is_length(const LxViolation& v);

}  // namespace tendril::cli
