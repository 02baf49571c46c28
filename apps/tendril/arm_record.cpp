// `tendril record --out FILE.csv [--for S] [--rate HZ] [-- COMMAND ...]`: a CSV of what the
// arm was told and what it did — time, joint targets, measured joints, endpoint target and
// measured endpoint — while another arm command runs on the same link, or for S seconds.
//
// Over a serial port the rows are the controller's status reports (`report RATE`, plus the
// replies to the status queries the host sends while it waits), so the link's bandwidth sets
// the rate: a report is up to 240 bytes, 2400 bits at 8N1, so 115200 baud carries at most
// 48 reports per second and less while commands share the line. The in-process arm is read
// directly at every control cycle (VirtualArm::on_cycle, 1 kHz): one row per cycle, with the
// measured endpoint computed from the measured joints of that cycle.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>

#include "arm_commands.hpp"
#include "numbers.hpp"
#include "tendril/arms/worm3dof.hpp"
#include "tendril/sim/virtual_arm.hpp"

namespace tendril::cli {

namespace {

// The longest status report (docs/protocol.md) with its CR LF, in bytes; 10 bits each at 8N1.
constexpr double k_report_bits = 240.0 * 10.0;
constexpr double k_default_rate_hz = 20.0;
constexpr double k_max_rate_hz = 100.0;  // the controller's `report` limit

constexpr const char* k_header =
    "t_s,state,target_q1_deg,target_q2_deg,target_q3_deg,q1_deg,q2_deg,q3_deg,"
    "target_x_mm,target_y_mm,target_z_mm,x_mm,y_mm,z_mm";

const char* state_name(protocol::State s) {
  static const char* const names[] = {"uncalibrated", "idle",    "moving", "jogging",
                                      "tracking",     "holding", "alarm"};
  const auto i = static_cast<std::size_t>(s);
  return i < 7 ? names[i] : "unknown";
}

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path) : path_(path), out_(path, std::ios::trunc) {
    if (!out_) throw CliError::input("--out " + path + ": cannot create the file");
    out_ << k_header << '\n';
  }
  void row(double t_s, const std::string& state, const double* tq, const double* q,
           const double* tp, const double* p) {
    out_ << std::fixed << std::setprecision(6) << t_s << ',' << state << std::setprecision(4);
    for (const double* v : {tq, q, tp, p})
      for (int i = 0; i < 3; ++i) out_ << ',' << v[i];
    out_ << '\n';
    ++rows_;
  }
  void finish() {
    out_.flush();
    if (!out_) throw CliError::input("--out " + path_ + ": writing the file failed");
  }
  long rows() const { return rows_; }

 private:
  std::string path_;
  std::ofstream out_;
  long rows_ = 0;
};

struct RecordState {
  ArmCommonOptions opt;
  std::string out_path;
  std::string for_s;
  std::string rate_hz;
  std::vector<std::string> command;  // the inner arm command, after --
};

// Stops recording however the command ends.
struct RecordingGuard {
  ArmLink& link;
  int listener = 0;
  bool reporting = false;
  ~RecordingGuard() {
    if (link.virtual_arm() != nullptr) link.virtual_arm()->on_cycle(nullptr);
    if (listener != 0) link.remove_listener(listener);
    if (reporting) {
      try {
        link.command("report 0");
      } catch (const CliError&) {
        // The command's own failure is the one to report.
      }
    }
  }
};

Output run_inner(const std::vector<std::string>& words, ArmContext& ctx) {
  CLI::App app{"tendril record -- COMMAND", "tendril record --"};
  app.require_subcommand(1);
  const std::vector<ArmCommand> commands = add_arm_commands(app);
  std::vector<const char*> argv = {"tendril"};
  for (const std::string& w : words) argv.push_back(w.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    throw CliError::input("record -- " + words.front() + ": " + e.what());
  }
  for (const ArmCommand& c : commands)
    if (c.app->parsed() && (c.app->get_name() == "record" || c.app->get_name() == "teleop"))
      throw CliError::input("record cannot record '" + c.app->get_name() + "'");
  return run_parsed_arm_command(commands, ctx);
}

Output run_record(const RecordState& st, ArmContext& ctx) {
  ArmLink& link = ctx.link;
  double seconds = 0;
  if (!st.for_s.empty()) {
    seconds = parse_number(st.for_s, "--for S");
    if (!(seconds > 0)) throw CliError::input("--for " + num(seconds) + " s: must be > 0");
  }
  if (st.command.empty() && seconds == 0)
    throw CliError::input("record needs --for S or a command after '--' (or both)");
  double rate = k_default_rate_hz;
  if (!st.rate_hz.empty()) rate = parse_number(st.rate_hz, "--rate HZ");
  if (!(rate > 0) || !(rate <= k_max_rate_hz))
    throw CliError::input("--rate " + num(rate) + " Hz: the controller reports at rates in (0, " +
                          num(k_max_rate_hz) + "] Hz");

  Output out;
  CsvWriter csv(st.out_path);
  RecordingGuard guard{link};
  const double start = link.now_s();
  if (sim::VirtualArm* arm = link.virtual_arm()) {
    if (!st.rate_hz.empty())
      out.warnings.push_back(
          "--rate: the built-in simulated arm is recorded at every control "
          "cycle");
    const worm3dof::Model<double> model = worm3dof::default_model<double>();
    arm->on_cycle([&csv, model](const sim::CycleView& v) {
      const protocol::StatusReport<double> s = v.controller.status();
      const double rad = 3.14159265358979323846 / 180.0;
      const worm3dof::Joints<double> q = worm3dof::complete(
          model, s.joints_deg[0] * rad, s.joints_deg[1] * rad, s.joints_deg[2] * rad);
      const Vec3<double> p = worm3dof::forward(model, q).p_m;
      const double p_mm[3] = {p[0] * 1e3, p[1] * 1e3, p[2] * 1e3};
      csv.row(static_cast<double>(v.time_us) * 1e-6, state_name(s.state), s.target_joints_deg,
              s.joints_deg, s.target_mm, p_mm);
    });
  } else {
    const double capacity = link.options().baud / k_report_bits;
    if (rate > capacity)
      out.warnings.push_back(
          "--rate " + num(rate) + " Hz: at " + std::to_string(link.options().baud) +
          " baud the link carries at most " + fixed(capacity, 0) + " status reports per second");
    guard.listener = link.add_status_listener([&csv](const link::StatusFields& f) {
      const ArmStatus s = ArmStatus::from(f);
      csv.row(s.t_s, s.state, s.target_q_deg.data(), s.q_deg.data(), s.target_p_mm.data(),
              s.p_mm.data());
    });
    std::string r = fixed(rate, 3);
    while (r.back() == '0') r.pop_back();
    if (r.back() == '.') r.pop_back();
    link.command("report " + r);
    guard.reporting = true;
  }

  Output inner;
  if (!st.command.empty()) inner = run_inner(st.command, ctx);
  const double left = seconds - (link.now_s() - start);
  if (left > 0 && !link.wait_for(left, ctx.io.interrupted))
    out.warnings.push_back("recording ended early (Ctrl-C)");
  const double took = link.now_s() - start;
  csv.finish();

  out.warnings.insert(out.warnings.begin(), inner.warnings.begin(), inner.warnings.end());
  out.json = arm_json_header("tendril.arm_record/1", link);
  out.json["file"] = st.out_path;
  out.json["rows"] = csv.rows();
  out.json["duration_s"] = json_number(took);
  out.json["source"] = link.simulated() ? "control_cycle" : "status_report";
  if (!st.command.empty()) out.json["command"] = inner.json;
  Text t;
  t.field("recorded", std::to_string(csv.rows()) + " rows over " + fixed(took, 3) + " s to " +
                          st.out_path +
                          (link.simulated() ? " (every control cycle)"
                                            : " (status reports at " + num(rate) + " Hz)"));
  out.text = inner.text + t.str();
  return out;
}

}  // namespace

ArmCommand add_arm_record_command(CLI::App& app) {
  auto st = std::make_shared<RecordState>();
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Record commanded vs measured joints and endpoint to CSV while an arm command runs "
      "(record --out F.csv -- move 400 0 500)");
  cmd->add_option("--out", st->out_path, "The CSV file to write")->required()->type_name("FILE");
  cmd->add_option("--for", st->for_s,
                  "Record at least S seconds (without a command: exactly S seconds)")
      ->type_name("S");
  cmd->add_option("--rate", st->rate_hz,
                  "Over a port: status reports per second (default 20, at most 100; 115200 "
                  "baud carries at most 48)")
      ->type_name("HZ");
  cmd->add_option("command", st->command, "The arm command to run while recording, after '--'")
      ->type_name("COMMAND");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st](ArmContext& ctx) { return run_record(*st, ctx); }};
}

}  // namespace tendril::cli
