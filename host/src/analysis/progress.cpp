// The terminal progress bar: "[#####.....]  45%  4.5e+07 of 1e+08 workspace samples  3.2 s".
#include "tendril/host/analysis/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace tendril::host::analysis {

namespace {

constexpr int k_bar_width = 30;
constexpr double k_delay_s = 0.5;  // runs shorter than this draw nothing

}  // namespace

ProgressBar::ProgressBar(std::string what)
    : what_(std::move(what)),
      enabled_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
  finish();
}

void ProgressBar::update(std::uint64_t done, std::uint64_t total) {
  if (!enabled_ || total == 0) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < k_delay_s) return;
  const double f = static_cast<double>(done) / static_cast<double>(total);
  char bar[k_bar_width + 1];
  const int filled = static_cast<int>(f * k_bar_width + 0.5);
  for (int i = 0; i < k_bar_width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[k_bar_width] = '\0';
  std::fprintf(stderr, "\r[%s] %3d%%  %.3g of %.3g %s  %.1f s\033[K", bar,
               static_cast<int>(100.0 * f), static_cast<double>(done), static_cast<double>(total),
               what_.c_str(), elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace tendril::host::analysis
