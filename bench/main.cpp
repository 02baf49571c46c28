// tendril_bench: Google Benchmark's flags, plus a summary after the run.
//
// The summary (time per call, the IK speed-up over KDL, the success rates) follows the table
// on stdout with the console format; with --benchmark_format=json or csv it goes to stderr, so
// stdout stays machine-readable. It is skipped when no benchmark ran (--benchmark_list_tests,
// or a filter matching nothing). Exit status 1 when our IK misses a reachable target; timings
// never fail the run.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "accuracy.hpp"
#include "benchmarks.hpp"
#include "summary.hpp"

namespace {

// The value of --name=value (or -name=value; a bare --name is "true"), the last one winning as
// in Google Benchmark's own parser. Read before benchmark::Initialize removes the flags.
std::string flag(int argc, char** argv, const char* name, std::string value) {
  const std::size_t n = std::strlen(name);
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (a[0] != '-') continue;
    a += a[1] == '-' ? 2 : 1;
    if (std::strncmp(a, name, n) != 0) continue;
    if (a[n] == '=')
      value = a + n + 1;
    else if (a[n] == '\0')
      value = "true";
  }
  return value;
}

bool truthy(const std::string& v) {
  for (const char* t : {"1", "t", "true", "y", "yes", "on", "T", "TRUE", "Y", "YES", "ON", "True"})
    if (v == t) return true;
  return false;
}

bool color_terminal() {
  const char* term = std::getenv("TERM");
  return isatty(STDOUT_FILENO) && term && *term && std::strcmp(term, "dumb") != 0;
}

// The display reporter Google Benchmark would have made from the same flags.
std::unique_ptr<benchmark::BenchmarkReporter> display_reporter(const std::string& format,
                                                               const std::string& color,
                                                               bool tabular) {
  if (format == "json") return std::make_unique<benchmark::JSONReporter>();
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  if (format == "csv") return std::make_unique<benchmark::CSVReporter>();
#pragma GCC diagnostic pop
  int opts = benchmark::ConsoleReporter::OO_None;
  if (color == "auto" ? color_terminal() : truthy(color))
    opts |= benchmark::ConsoleReporter::OO_Color;
  if (tabular) opts |= benchmark::ConsoleReporter::OO_Tabular;
  return std::make_unique<benchmark::ConsoleReporter>(
      static_cast<benchmark::ConsoleReporter::OutputOptions>(opts));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string format = flag(argc, argv, "benchmark_format", "console");
  const std::string color = flag(argc, argv, "benchmark_color", "auto");
  const bool tabular = truthy(flag(argc, argv, "benchmark_counters_tabular", "false"));
  const bool listing = truthy(flag(argc, argv, "benchmark_list_tests", "false"));

  benchmark::Initialize(&argc, argv);  // exits on --help or a bad flag value
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  tendril::bench::register_benchmarks();

  tendril::bench::RecordingReporter recorder(display_reporter(format, color, tabular));
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks(&recorder);
  benchmark::Shutdown();
  if (ran == 0 || listing) return 0;

  const tendril::bench::Accuracy acc = tendril::bench::measure_accuracy();
  std::ostream& out = format == "console" ? std::cout : std::cerr;
  std::cout.flush();
  const bool ok = tendril::bench::print_summary(out, recorder, acc);
  out.flush();
  return ok ? 0 : 1;
}
