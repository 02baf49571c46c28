// What every `tendril plan` prints and writes: the sampled trajectory as CSV, the peak rates
// against the limits (text and JSON), and the sentence for a check that refused a plan.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "error.hpp"
#include "lingxtend_input.hpp"
#include "output.hpp"
#include "plan_commands.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "tendril/arms/lingxtend_trajectory.hpp"
#include "units.hpp"

namespace tendril::cli {

using LxCheck = lingxtend::MotionCheck<double>;
using LxLimits = lingxtend::InputLimits<double>;

// Throws CliError (100) for --csv - with --json, or a rate outside (0, 1e6] Hz.
void check_plan_output_options(const PlanCommon& p);

// Throws CliError (201 joint_limit, or 200 out_of_reach when the links cannot close) when q is
// outside the limits: "<what> is outside the limits: <the limit>".
void require_within_limits(const lingxtend::Model<double>& m, const LxInputs& q,
                           const std::string& what);

// The CSV header: t_s, the inputs (s1_mm ... theta4_deg), their rates (s1_mm_s ...
// theta4_deg_s), the tool tip (tip_x_mm, tip_y_mm, tip_z_mm), then `extra` columns.
std::string plan_csv_header(const std::vector<std::string>& extra);

// One CSV row.
std::string plan_csv_row(const lingxtend::Model<double>& m, double t,
                         const lingxtend::Sample<double>& s, const std::vector<double>& extra);

// Writes the trajectory sampled at rate_hz from 0 to its duration (the last row at the end) to
// p.csv ('-': stdout). `extra(t, sample)` gives the extra columns. Returns the rows written
// (0 when no CSV was asked for). Throws CliError (100) when the file cannot be written.
template <typename Traj, typename Extra>
std::size_t write_plan_csv(const PlanCommon& p, const lingxtend::Model<double>& m, const Traj& traj,
                           const std::vector<std::string>& extra_names, Extra extra) {
  if (p.csv.empty()) return 0;
  std::ofstream file;
  const bool to_stdout = p.csv == "-";
  if (!to_stdout) {
    file.open(p.csv);
    if (!file) throw CliError::input("cannot write the CSV file '" + p.csv + "'");
  }
  std::ostream& out = to_stdout ? std::cout : file;
  out << plan_csv_header(extra_names);
  const double duration = traj.duration(), dt = 1.0 / p.rate_hz;
  const long last = static_cast<long>(std::ceil(duration / dt - 1e-9));
  std::size_t rows = 0;
  for (long k = 0; k <= last; ++k) {
    const double t = std::min(static_cast<double>(k) * dt, duration);
    const lingxtend::Sample<double> s = traj.sample(t);
    out << plan_csv_row(m, t, s, extra(t, s));
    ++rows;
  }
  if (!to_stdout && !file) throw CliError::input("writing the CSV file '" + p.csv + "' failed");
  return rows;
}

// The peak rates and accelerations of the inputs against their limits.
void add_peaks_text(Text& t, const LxCheck& c, const LxLimits& lim);
Json peaks_json(const LxCheck& c, const LxLimits& lim);

// {"step_s", "samples", "status"} of the check that passed.
Json check_json(const LxCheck& c);

// {"path", "rate_hz", "rows"} or null.
Json csv_json(const PlanCommon& p, std::size_t rows);

// "at t = 1.234 s, slider 1 would move at 1600 mm/s, above its limit of 1500 mm/s": the first
// offending sample of a check, for any quantity but Clearance.
std::string check_failure(const LxCheck& c);

// The check's violation for scripts: {"time_s", "quantity", "constraint", "input",
// "input_name", "value_<unit>", "min_<unit>", "max_<unit>"}.
Json check_failure_details(const LxCheck& c);

}  // namespace tendril::cli
