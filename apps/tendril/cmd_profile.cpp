// `tendril profile`: jerk-limited S-curve profiles for one or more axes (motion/otg.hpp).
//
// Each axis is given as key=value pairs: p0 v0 a0 (start state, default 0), pf vf (target
// position and velocity; vf defaults to 0) and vmax amax jmax (limits), in the axis's own
// units (m or rad, per s, s^2, s^3). Or a JSON file with the same keys. Prints the duration
// and every axis's seven phases; --csv writes the profile sampled at --rate.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "numbers.hpp"
#include "tendril/motion/otg.hpp"

namespace tendril::cli {

namespace {

constexpr std::size_t k_max_axes = 8;
const char* const k_keys[] = {"p0", "v0", "a0", "pf", "vf", "vmax", "amax", "jmax"};

struct AxisSpec {
  double p0 = 0, v0 = 0, a0 = 0, pf = 0, vf = 0, vmax = 0, amax = 0, jmax = 0;
};

struct ProfileState {
  CommonOptions common;
  std::vector<std::string> axes;
  std::string file;
  bool no_sync = false;
  std::string csv;
  double rate_hz = 1000;
};

// Sets one key of an axis; throws naming the axis, the key and the value.
void set_key(AxisSpec& a, const std::string& key, double v, std::size_t axis) {
  std::map<std::string, double*> fields = {{"p0", &a.p0},     {"v0", &a.v0},     {"a0", &a.a0},
                                           {"pf", &a.pf},     {"vf", &a.vf},     {"vmax", &a.vmax},
                                           {"amax", &a.amax}, {"jmax", &a.jmax}};
  auto it = fields.find(key);
  if (it == fields.end())
    throw CliError::input("axis " + std::to_string(axis) + ": unknown key '" + key +
                          "' (keys: p0 v0 a0 pf vf vmax amax jmax)");
  *it->second = v;
}

void require(const std::vector<std::string>& seen, std::size_t axis) {
  for (const char* k : {"pf", "vmax", "amax", "jmax"})
    if (std::find(seen.begin(), seen.end(), k) == seen.end())
      throw CliError::input("axis " + std::to_string(axis) + ": '" + k +
                            "' is missing (every axis needs pf, vmax, amax and jmax)");
}

AxisSpec parse_axis(const std::string& spec, std::size_t axis) {
  AxisSpec a;
  std::vector<std::string> seen;
  std::stringstream ss(std::string(trim(spec)));
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::string kv(trim(item));
    if (kv.empty()) continue;
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw CliError::input("axis " + std::to_string(axis) + ": '" + kv +
                            "' is not key=value (as in --axis pf=1,vmax=1,amax=2,jmax=10)");
    const std::string key(trim(kv.substr(0, eq)));
    const double v = parse_number(kv.substr(eq + 1), "axis " + std::to_string(axis) + " " + key);
    set_key(a, key, v, axis);
    seen.push_back(key);
  }
  require(seen, axis);
  return a;
}

std::vector<AxisSpec> parse_file(const std::string& path, bool& synchronize) {
  std::ifstream in(path);
  if (!in) throw CliError::input("cannot read the profile file '" + path + "'");
  Json j;
  try {
    j = Json::parse(in);
  } catch (const std::exception& e) {
    throw CliError::input(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("axes") || !j["axes"].is_array())
    throw CliError::input(path + ": expected an object with an \"axes\" array");
  if (j.contains("synchronize")) {
    if (!j["synchronize"].is_boolean())
      throw CliError::input(path + ": \"synchronize\" must be true or false");
    synchronize = j["synchronize"].get<bool>();
  }
  std::vector<AxisSpec> axes;
  for (std::size_t i = 0; i < j["axes"].size(); ++i) {
    const Json& o = j["axes"][i];
    const std::size_t axis = i + 1;
    if (!o.is_object()) throw CliError::input(path + ": axis " + std::to_string(axis) + " is not an object");
    AxisSpec a;
    std::vector<std::string> seen;
    for (auto it = o.begin(); it != o.end(); ++it) {
      if (!it.value().is_number())
        throw CliError::input(path + ": axis " + std::to_string(axis) + ": '" + it.key() +
                              "' must be a number");
      set_key(a, it.key(), it.value().get<double>(), axis);
      seen.push_back(it.key());
    }
    require(seen, axis);
    axes.push_back(a);
  }
  return axes;
}

// Why an axis's input was refused, with the numbers.
std::string fault_sentence(motion::AxisFault f, const AxisSpec& a) {
  switch (f) {
    case motion::AxisFault::NotFinite:
      return "a value is not finite";
    case motion::AxisFault::LimitNotPositive:
      return "limits must be positive (vmax = " + num(a.vmax) + ", amax = " + num(a.amax) +
             ", jmax = " + num(a.jmax) + ")";
    case motion::AxisFault::StartVelocityAboveLimit:
      return "start velocity v0 = " + num(a.v0) + " is above its limit vmax = " + num(a.vmax);
    case motion::AxisFault::StartAccelerationAboveLimit:
      return "start acceleration a0 = " + num(a.a0) + " is above its limit amax = " + num(a.amax);
    case motion::AxisFault::TargetVelocityAboveLimit:
      return "target velocity vf = " + num(a.vf) + " is above its limit vmax = " + num(a.vmax);
    case motion::AxisFault::StartOvershoots:
      return "from v0 = " + num(a.v0) + " accelerating at a0 = " + num(a.a0) +
             ", even braking at once reaches v0 + a0|a0|/(2 jmax) = " +
             num(a.v0 + a.a0 * std::fabs(a.a0) / (2 * a.jmax)) + ", past vmax = " + num(a.vmax);
    case motion::AxisFault::NoProfile:
      return "no profile meets the common duration";
    case motion::AxisFault::None:
      break;
  }
  return "invalid input";
}

template <usize N>
Output solve(const std::vector<AxisSpec>& axes, bool synchronize, const ProfileState& st) {
  motion::Input<double, N> in{};
  in.synchronize = synchronize;
  for (usize i = 0; i < N; ++i) {
    const AxisSpec& a = axes[i];
    in.current_position[i] = a.p0;
    in.current_velocity[i] = a.v0;
    in.current_acceleration[i] = a.a0;
    in.target_position[i] = a.pf;
    in.target_velocity[i] = a.vf;
    in.max_velocity[i] = a.vmax;
    in.max_acceleration[i] = a.amax;
    in.max_jerk[i] = a.jmax;
  }
  motion::Trajectory<double, N> tr{};
  const motion::CalculationError e = motion::calculate(in, tr);
  if (e.status != Status::Ok) {
    const std::size_t axis = e.axis + 1u;
    Json d = Json::object();
    d["axis"] = axis;
    d["fault"] = motion::axis_fault_text(e.fault);
    throw CliError::from_status(
        e.status, "axis " + std::to_string(axis) + ": " + fault_sentence(e.fault, axes[e.axis]), d);
  }

  // Sampled profile, written before anything is printed.
  if (!st.csv.empty()) {
    std::ofstream file;
    const bool to_stdout = st.csv == "-";
    if (!to_stdout) {
      file.open(st.csv);
      if (!file) throw CliError::input("cannot write the CSV file '" + st.csv + "'");
    }
    std::ostream& out = to_stdout ? std::cout : file;
    out << "t_s";
    for (usize i = 0; i < N; ++i)
      out << ",p" << i + 1 << ",v" << i + 1 << ",a" << i + 1;
    out << '\n';
    const double dt = 1.0 / st.rate_hz;
    const long samples = static_cast<long>(std::ceil(tr.duration / dt - 1e-9));
    double p[N], v[N], a[N];
    char buf[64];
    for (long k = 0; k <= samples; ++k) {
      const double t = std::min(static_cast<double>(k) * dt, tr.duration);
      tr.at_time(t, p, v, a);
      std::snprintf(buf, sizeof buf, "%.6f", t);
      out << buf;
      for (usize i = 0; i < N; ++i) {
        std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g", p[i], v[i], a[i]);
        out << buf;
      }
      out << '\n';
    }
    if (!to_stdout && !file) throw CliError::input("writing the CSV file '" + st.csv + "' failed");
  }

  Output out;
  Json& j = out.json = Json::object();
  j["schema"] = "tendril.profile/1";
  j["synchronized"] = synchronize;
  j["duration_s"] = json_number(tr.duration);
  Json ja = Json::array();
  Text t;
  t.field("axes", std::to_string(N) + (synchronize ? ", synchronised" : ", each as fast as it can"));
  t.field("duration", fixed(tr.duration, 6) + " s");
  for (usize i = 0; i < N; ++i) {
    const motion::AxisProfile<double>& pr = tr.axis[i];
    double vm, am;
    pr.extremes(vm, am);
    Json o = Json::object();
    o["axis"] = i + 1;
    o["duration_s"] = json_number(pr.duration);
    Json ph = Json::array(), jk = Json::array();
    std::vector<double> phases, jerks;
    for (usize k = 0; k < motion::AxisProfile<double>::k_phases; ++k) {
      ph.push_back(json_number(pr.t[k]));
      jk.push_back(json_number(pr.j[k]));
      phases.push_back(pr.t[k]);
      jerks.push_back(pr.j[k]);
    }
    o["phase_durations_s"] = ph;
    o["phase_jerks"] = jk;
    o["peak_velocity"] = json_number(vm);
    o["peak_acceleration"] = json_number(am);
    const motion::AxisState<double>& end = pr.knot[motion::AxisProfile<double>::k_phases];
    o["end"] = {{"p", json_number(end.p)}, {"v", json_number(end.v)}, {"a", json_number(end.a)}};
    ja.push_back(o);

    t.blank();
    t.field("axis " + std::to_string(i + 1),
            num(axes[i].p0) + " -> " + num(axes[i].pf) + " in " + fixed(pr.duration, 6) +
                " s; peak |v| " + num(vm) + " of " + num(axes[i].vmax) + ", peak |a| " + num(am) +
                " of " + num(axes[i].amax));
    t.numbers("  phase durations t1..t7", phases, 6, "s");
    t.numbers("  phase jerks j1..j7", jerks, 4, "");
  }
  j["axes"] = ja;
  out.text = st.csv == "-" ? std::string() : t.str();
  return out;
}

template <usize... Ns>
Output dispatch(const std::vector<AxisSpec>& axes, bool sync, const ProfileState& st,
                std::index_sequence<Ns...>) {
  Output out;
  const bool done = ((axes.size() == Ns + 1 ? (out = solve<Ns + 1>(axes, sync, st), true) : false) || ...);
  if (!done) throw CliError::internal("unsupported axis count");
  return out;
}

Output run_profile(const ProfileState& st) {
  if (!st.file.empty() && !st.axes.empty())
    throw CliError::input("give the axes either with --axis or with --file, not both");
  if (st.csv == "-" && st.common.json)
    throw CliError::input("--csv - and --json both want stdout; write the CSV to a file");
  if (!(std::isfinite(st.rate_hz) && st.rate_hz > 0 && st.rate_hz <= 1e6))
    throw CliError::input("--rate must be a sample rate in Hz between 0 and 1e6 (is " +
                          num(st.rate_hz) + ")");
  bool sync = !st.no_sync;
  std::vector<AxisSpec> axes;
  if (!st.file.empty()) {
    axes = parse_file(st.file, sync);
    if (st.no_sync) sync = false;
  } else {
    for (std::size_t i = 0; i < st.axes.size(); ++i) axes.push_back(parse_axis(st.axes[i], i + 1));
  }
  if (axes.empty()) throw CliError::input("no axis given (use --axis KEY=VALUE,... or --file)");
  if (axes.size() > k_max_axes)
    throw CliError::input(std::to_string(axes.size()) + " axes given; at most " +
                          std::to_string(k_max_axes) + " are supported");
  return dispatch(axes, sync, st, std::make_index_sequence<k_max_axes>{});
}

}  // namespace

Command add_profile_command(CLI::App& app) {
  auto st = std::make_shared<ProfileState>();
  CLI::App* cmd = app.add_subcommand(
      "profile",
      "Jerk-limited time-optimal S-curve for one or more axes (synchronised by default)");
  cmd->add_option("--axis", st->axes,
                  "One axis as KEY=VALUE,...: p0 v0 a0 (start, default 0), pf vf (target; vf "
                  "default 0), vmax amax jmax (limits), in the axis's units; repeat per axis")
      ->type_name("SPEC")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_option("--file", st->file,
                  "JSON file {\"synchronize\": true, \"axes\": [{\"pf\": 1, \"vmax\": 1, ...}]}")
      ->type_name("PATH");
  cmd->add_flag("--no-sync", st->no_sync, "Let every axis finish as fast as it can");
  cmd->add_option("--csv", st->csv, "Write the profile sampled at --rate as CSV ('-': stdout)")
      ->type_name("PATH");
  cmd->add_option("--rate", st->rate_hz, "Sample rate of --csv in Hz")
      ->type_name("HZ")
      ->capture_default_str();
  // No --arm or --model: a profile is in the axis's own units and needs no arm.
  cmd->add_flag("--json", st->common.json, "Print one JSON object on stdout (schema in docs/cli.md)");
  return Command{cmd, std::shared_ptr<CommonOptions>(st, &st->common),
                 [st](const Arm&) { return run_profile(*st); }};
}

}  // namespace tendril::cli
