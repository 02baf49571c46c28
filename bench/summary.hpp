// A reporter that records every benchmark's time while another reporter (console, JSON or CSV,
// as --benchmark_format asks) displays it, and the summary printed from those records: time per
// call, the speed-up of our IK over KDL's, and the IK success rates.
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "accuracy.hpp"

namespace tendril::bench {

// The speed-up of worm3dof::inverse over KDL's LMA that the project aims for.
inline constexpr double kTargetSpeedup = 200;

class RecordingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit RecordingReporter(std::unique_ptr<benchmark::BenchmarkReporter> display);

  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

  // CPU time per iteration (ns) of the named benchmark: the median over its repetitions
  // (--benchmark_repetitions), robust to a neighbour's burst of load; negative when it did not
  // run.
  double cpu_ns_per_call(const std::string& name) const;

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> display_;
  std::map<std::string, std::vector<double>> ns_per_call_;  // one entry per repetition
  std::map<std::string, double> median_ns_;  // Google Benchmark's own median, when it made one
};

// Writes the summary. Returns false when our IK missed a target (a correctness failure, not a
// timing one: timings never fail the run).
bool print_summary(std::ostream& out, const RecordingReporter& rec, const Accuracy& acc);

// The LingXtend section of the summary (bench/lingxtend_bench.cpp): times, the closed-form IK
// family's speed-up over the paper's 1 mm sweep, and their agreement on the same targets.
// Returns false when they disagree.
bool print_lingxtend_summary(std::ostream& out, const RecordingReporter& rec);

}  // namespace tendril::bench
