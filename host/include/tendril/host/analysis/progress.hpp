// A progress bar for long analyses, drawn on stderr only when stderr is a terminal.
//
// Redirected to a file or a pipe (a test, a CI log) it prints nothing, so logs and captured
// output stay clean. On a terminal it appears once a run has taken half a second, redraws at
// most ten times a second on one line, and clears that line when the run ends.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace tendril::host::analysis {

class ProgressBar {
 public:
  // `what` names the work ("workspace samples"). Draws only if stderr is a terminal.
  explicit ProgressBar(std::string what);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Reports `done` of `total` units; the signature of WorkspaceOptions::progress.
  void update(std::uint64_t done, std::uint64_t total);
  // Clears the bar's line (also done by the destructor).
  void finish();

  bool enabled() const { return enabled_; }

 private:
  std::string what_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace tendril::host::analysis
