// Reading numbers from the command line, and keeping negative numbers away from CLI11's
// option matching.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tendril::cli {

// Parses a whole token as a finite decimal number ("90", "-0.5", "1e3").
// Throws CliError (100 invalid_argument) naming `what` and the token when it is not a number,
// has trailing characters, or is not finite ("nan", "inf", "1e999").
double parse_number(std::string_view token, std::string_view what);

// Parses every token of `tokens`; `names` gives what each position means (same length or
// longer).
std::vector<double> parse_numbers(const std::vector<std::string>& tokens,
                                  const std::vector<std::string>& names);

// True when the whole token reads as a number with a leading minus sign, "-inf" and "-nan"
// included.
bool is_negative_number(std::string_view token);

// The command line with every negative-number token guarded so that CLI11 takes it for a
// value, never for an option. CLI11 2.1.2 already passes "-90" through when no option "-9"
// exists, but takes "-.5", "-inf" and "-nan" for short options. A guarded token gets one
// leading space, which no option name can start with and parse_number() ignores.
std::vector<std::string> guard_negative_numbers(int argc, const char* const* argv);

// Undoes guard_negative_numbers() for a token that is not read as a number (a file name, an
// arm name): "-5" stays "-5", " -5" becomes "-5".
std::string unguard(std::string token);

// Removes leading and trailing white space.
std::string_view trim(std::string_view s);

}  // namespace tendril::cli
