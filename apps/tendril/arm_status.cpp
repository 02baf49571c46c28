// `tendril status [--watch [HZ]] [--count N]`: the arm's status report, once or continuously,
// and the status text and JSON the other arm commands print after they are done.
#include <iostream>
#include <memory>

#include "arm_commands.hpp"
#include "numbers.hpp"

namespace tendril::cli {

namespace {

// Watch rates beyond the controller's status report range.
constexpr double k_max_watch_hz = 100.0;
constexpr double k_default_watch_hz = 5.0;

std::vector<double> vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}

Json json3(const std::array<double, 3>& a) {
  return Json::array({json_number(a[0]), json_number(a[1]), json_number(a[2])});
}

// One report on one line, for --watch.
std::string watch_line(const ArmStatus& s) {
  const auto three = [](const std::array<double, 3>& a) {
    return fixed(a[0], 2) + " " + fixed(a[1], 2) + " " + fixed(a[2], 2);
  };
  return "t " + fixed(s.t_s, 3) + " s  " + s.state + "  q " + three(s.q_deg) + " deg  p " +
         three(s.p_mm) + " mm  target " + three(s.target_p_mm) + " mm  fault " + s.fault +
         "  grip " + s.grip;
}

struct StatusState {
  ArmCommonOptions opt;
  std::vector<std::string> watch_hz;  // --watch's optional HZ
  bool watch = false;
  long count = 0;  // reports to print with --watch (0: until Ctrl-C)
};

Output watch(const StatusState& st, ArmContext& ctx) {
  const double hz = st.watch_hz.empty() || trim(st.watch_hz.front()).empty()
                        ? k_default_watch_hz
                        : parse_number(st.watch_hz.front(), "--watch HZ");
  if (!(hz > 0) || !(hz <= k_max_watch_hz))
    throw CliError::input("--watch " + num(hz) + " Hz: the controller reports at rates in (0, " +
                          num(k_max_watch_hz) + "] Hz");
  if (st.count < 0) throw CliError::input("--count " + std::to_string(st.count) + ": must be >= 0");
  ArmLink& link = ctx.link;
  const bool was_real_time = link.real_time();
  link.set_real_time(true);  // people watch it: the simulated arm runs on the wall clock
  long printed = 0;
  const int id = link.add_status_listener([&](const link::StatusFields& f) {
    if (st.count > 0 && printed >= st.count) return;
    const ArmStatus s = ArmStatus::from(f);
    if (ctx.json) {
      Json j = status_json(s);
      ctx.out() << j.dump(-1, ' ', false, Json::error_handler_t::replace) << '\n';
    } else {
      ctx.out() << watch_line(s) << '\n';
    }
    ctx.out().flush();
    ++printed;
  });
  std::string rate = fixed(hz, 3);
  while (rate.back() == '0') rate.pop_back();
  if (rate.back() == '.') rate.pop_back();
  link.command("report " + rate);
  while (!ctx.interrupted() && (st.count == 0 || printed < st.count)) link.pump(0.05, false);
  link.remove_listener(id);
  link.command("report 0");
  link.set_real_time(was_real_time);
  return Output{};
}

Output run_status(const StatusState& st, ArmContext& ctx) {
  if (st.watch) return watch(st, ctx);
  const ArmStatus s = ctx.link.status();
  Output out;
  out.json = arm_json_header("tendril.arm_status/1", ctx.link);
  const Json fields = status_json(s);
  for (const auto& [k, v] : fields.items()) out.json[k] = v;
  Text t;
  t.field("link", ctx.link.name());
  add_status_text(t, s);
  out.text = t.str();
  return out;
}

}  // namespace

Json arm_json_header(const std::string& schema, const ArmLink& link) {
  Json j = Json::object();
  j["schema"] = schema;
  j["arm"] = "worm3dof";
  j["link"] = link.name();
  j["simulated"] = link.simulated();
  return j;
}

Json status_json(const ArmStatus& s) {
  Json j = Json::object();
  j["state"] = s.state;
  j["calibrated"] = s.calibrated;
  j["joints_deg"] = json3(s.q_deg);
  j["endpoint_mm"] = json3(s.p_mm);
  j["target_joints_deg"] = json3(s.target_q_deg);
  j["target_endpoint_mm"] = json3(s.target_p_mm);
  j["fault"] = s.fault;
  j["queue"] = s.queue;
  j["feed_hold"] = s.hold;
  j["reduced_speed"] = s.reduced;
  j["gripper"] = s.grip;
  j["time_s"] = json_number(s.t_s);
  return j;
}

void add_status_text(Text& t, const ArmStatus& s) {
  t.field("state", s.state + (s.calibrated ? " (calibrated)" : " (not calibrated)"));
  t.numbers("joints theta1..theta3", vec(s.q_deg), 2, "deg");
  t.numbers("endpoint x y z", vec(s.p_mm), 2, "mm");
  t.numbers("target joints", vec(s.target_q_deg), 2, "deg");
  t.numbers("target endpoint", vec(s.target_p_mm), 2, "mm");
  t.field("fault", s.fault == "none" ? "none" : s.fault + " (latched: tendril clear)");
  t.field("queue", std::to_string(s.queue) + (s.queue == 1 ? " motion" : " motions"));
  t.field("gripper", s.grip);
  t.field("feed hold, reduced speed",
          std::string(s.hold ? "on" : "off") + ", " + (s.reduced ? "on" : "off"));
  t.numbers("controller time", {s.t_s}, 3, "s");
}

ArmCommand add_arm_status_command(CLI::App& app) {
  auto st = std::make_shared<StatusState>();
  CLI::App* cmd = app.add_subcommand(
      "status",
      "The arm's status: state, measured joints (deg) and endpoint (mm), targets, fault, gripper");
  cmd->add_option("--watch", st->watch_hz,
                  "Print a report per line at HZ (default 5, at most 100) until Ctrl-C")
      ->expected(0, 1)
      ->type_name("[HZ]");
  cmd->add_option("--count", st->count, "With --watch: stop after N reports")->type_name("N");
  add_port_options(*cmd, st->opt);
  cmd->callback([st, cmd]() {
    if (cmd->count("--watch") > 0) st->watch = true;
  });
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st](ArmContext& ctx) { return run_status(*st, ctx); }};
}

}  // namespace tendril::cli
