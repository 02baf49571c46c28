// Drawing figures with gnuplot, run as a separate program on a script and data files.
//
// The figures are gnuplot scripts written next to their data (CSV) in the output directory, so
// anyone can edit and rerun them (`gnuplot workspace.gp`). gnuplot comes from the Debian package
// gnuplot-nox, which has the pngcairo and svg terminals and needs no display.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace tendril::host::analysis {

// gnuplot is missing or failed on a script. The message names the package to install, or the
// script and gnuplot's first complaint.
class ToolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The Debian package that provides gnuplot without a display.
inline constexpr const char* k_gnuplot_package = "gnuplot-nox";

// Runs `gnuplot <script>` with `dir` as its working directory, so the script names its data
// and output files relative to it. Waits for it and checks its exit status. Throws ToolError
// when gnuplot is not on the PATH or exits with an error (its messages are in
// dir/<script>.log then).
void run_gnuplot(const std::filesystem::path& dir, const std::string& script);

// Whether a program named gnuplot is on the PATH.
bool gnuplot_on_path();

}  // namespace tendril::host::analysis
