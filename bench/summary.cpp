#include "summary.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "benchmarks.hpp"
#include "dataset.hpp"

namespace tendril::bench {

RecordingReporter::RecordingReporter(std::unique_ptr<benchmark::BenchmarkReporter> display)
    : display_(std::move(display)) {}

bool RecordingReporter::ReportContext(const Context& context) {
  return display_->ReportContext(context);
}

void RecordingReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& r : runs) {
    if (r.error_occurred) continue;
    // Per-call time as the display shows it, converted to nanoseconds.
    const double ns = r.GetAdjustedCPUTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
    if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
      ns_per_call_[r.run_name.function_name].push_back(ns);
    } else if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
      // The only record of the repetitions under --benchmark_report_aggregates_only.
      median_ns_[r.run_name.function_name] = ns;
    }
  }
  display_->ReportRuns(runs);
}

void RecordingReporter::Finalize() {
  display_->Finalize();
}

double RecordingReporter::cpu_ns_per_call(const std::string& name) const {
  const auto m = median_ns_.find(name);
  if (m != median_ns_.end()) return m->second;
  const auto it = ns_per_call_.find(name);
  if (it == ns_per_call_.end() || it->second.empty()) return -1;
  std::vector<double> v = it->second;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

void time_line(std::ostream& out, const RecordingReporter& rec, const char* name) {
  const double ns = rec.cpu_ns_per_call(name);
  char buf[96];
  if (ns < 0) {
    std::snprintf(buf, sizeof buf, "  %-36s    (not run)\n", name);
  } else if (ns < 1e4) {
    std::snprintf(buf, sizeof buf, "  %-36s%10.1f ns\n", name, ns);
  } else {
    std::snprintf(buf, sizeof buf, "  %-36s%10.2f us\n", name, ns / 1e3);
  }
  out << buf;
}

void success_line(std::ostream& out, const char* name, const SolverAccuracy& a) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %-36s%4zu/%zu = %6.2f %%  (error < %.0e m; largest %.1e m)\n",
                name, a.solved, a.total, 100 * a.rate(), a.tolerance_m, a.max_error_m);
  out << buf;
}

}  // namespace

bool print_summary(std::ostream& out, const RecordingReporter& rec, const Accuracy& acc) {
  out << "\nSummary: CPU time per call (median of the repetitions), " << kSampleCount
      << " seeded in-range configurations and their endpoints, cycled\n";
  for (const char* n : {Names<double>::forward, Names<double>::pose, Names<double>::inverse,
                        Names<double>::jacobian, Names<float>::forward, Names<float>::pose,
                        Names<float>::inverse, Names<float>::jacobian, kKdlLmaName})
    time_line(out, rec, n);

  out << "IK success on the " << kSampleCount
      << " reachable targets (endpoint of the returned angles by KDL's FK):\n";
  success_line(out, Names<double>::inverse, acc.ours_double);
  success_line(out, Names<float>::inverse, acc.ours_float);
  success_line(out, "KDL LMA (return code >= 0)", acc.kdl_lma);
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "  KDL LMA: %.1f LM iterations on average. Of its %zu solutions, %zu have "
                "theta1..3 inside the joint ranges\n           and %zu keep "
                "theta2 + theta3 + theta4 = theta_end, as the parallelogram does.\n",
                acc.kdl_lma.mean_iterations, acc.kdl_lma.solved, acc.kdl_lma.in_ranges,
                acc.kdl_lma.on_linkage);
  out << buf;

  const double kdl_ns = rec.cpu_ns_per_call(kKdlLmaName);
  out << "Speed-up of worm3dof::inverse over KDL LMA (KDL time / ours):";
  bool any = false, met = true;
  const char* sep = " ";
  for (const auto& [label, name] :
       {std::pair{"double", Names<double>::inverse}, std::pair{"float", Names<float>::inverse}}) {
    const double ours_ns = rec.cpu_ns_per_call(name);
    out << sep << label;
    sep = ", ";
    if (kdl_ns < 0 || ours_ns < 0) {
      out << " not measured (" << (kdl_ns < 0 ? kKdlLmaName : name) << " did not run)";
      continue;
    }
    const double ratio = kdl_ns / ours_ns;
    out << format(" %.0fx", ratio);
    any = true;
    met = met && ratio >= kTargetSpeedup;
  }
  if (any) out << format("; target >= %.0fx: ", kTargetSpeedup) << (met ? "met" : "NOT met");
  out << "\nNote: with position-only weights KDL's LMA solves an easier, redundant problem: "
         "theta4 is free for it (the parallelogram and the joint ranges are not imposed).\n";

  const bool ours_ok = acc.ours_double.rate() == 1 && acc.ours_float.rate() == 1;
  if (!ours_ok) out << "FAILED: worm3dof::inverse missed reachable targets\n";

  const bool lingxtend_ok = print_lingxtend_summary(out, rec);
  return ours_ok && lingxtend_ok;
}

}  // namespace tendril::bench
