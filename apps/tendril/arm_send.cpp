// `tendril send LINE...`: raw protocol lines for scripts. Each argument is one request; every
// line the controller sends back — data, the final `ok`/`error`, and pushed status and event
// lines — is printed on stdout as it arrives. The first `error` reply ends the command with the
// controller's code (the lines after it are not sent).
//
// The real-time bytes are sent as themselves when an argument is exactly `?`, `!`, `~` or
// `^X` (Ctrl-X, the emergency stop); `?` waits for its status line.
#include <iostream>
#include <memory>

#include "arm_commands.hpp"
#include "numbers.hpp"

namespace tendril::cli {

namespace {

struct SendState {
  ArmCommonOptions opt;
  std::vector<std::string> lines;
  std::string listen_s;  // keep printing pushed lines this long after the last reply
};

Output run_send(const SendState& st, ArmContext& ctx) {
  if (st.lines.empty()) throw CliError::input("send needs at least one LINE");
  double listen = 0;
  if (!st.listen_s.empty()) {
    listen = parse_number(st.listen_s, "--listen S");
    if (!(listen >= 0)) throw CliError::input("--listen " + num(listen) + " s: must be >= 0");
  }
  ArmLink& link = ctx.link;
  Json transcript = Json::array();  // every line received, in order (--json)
  const auto print = [&](const std::string& line) {
    transcript.push_back(line);
    if (!ctx.json) ctx.out() << line << '\n' << std::flush;
  };
  const int id_status =
      link.add_status_listener([&](const link::StatusFields& f) { print(f.line()); });
  const int id_event = link.add_event_listener([&](const std::string& line) { print(line); });
  struct Unlisten {
    ArmLink& link;
    int a, b;
    ~Unlisten() {
      link.remove_listener(a);
      link.remove_listener(b);
    }
  } unlisten{link, id_status, id_event};

  Json replies = Json::array();
  for (const std::string& raw : st.lines) {
    const std::string line = unguard(raw);
    if (line == "?") {
      link.status();
      continue;
    }
    if (line == "!" || line == "~" || line == "^X" || line == "^x") {
      link.realtime(line == "!" ? '!' : line == "~" ? '~' : '\x18');
      continue;
    }
    const link::Response r = link.request(line);
    for (const std::string& d : r.data) print(d);
    print(r.line);
    Json j = Json::object();
    j["request"] = line;
    j["ok"] = r.ok;
    j["reply"] = r.line;
    j["data"] = r.data;
    replies.push_back(j);
    if (!r.ok) {
      Json details = Json::object();
      details["replies"] = replies;
      details["lines"] = transcript;
      throw CliError(r.code, r.name, line + ": " + (r.message.empty() ? r.line : r.message),
                     exit_code_for(r.code), details);
    }
  }
  if (listen > 0) link.wait_for(listen, ctx.io.interrupted);
  Output out;
  out.json = arm_json_header("tendril.arm_send/1", link);
  out.json["replies"] = replies;
  out.json["lines"] = transcript;
  return out;  // the text was printed as it came
}

}  // namespace

ArmCommand add_arm_send_command(CLI::App& app) {
  auto st = std::make_shared<SendState>();
  CLI::App* cmd = app.add_subcommand(
      "send",
      "Send raw protocol lines (one per argument) and print every line the controller sends");
  cmd->add_option("lines", st->lines,
                  "Requests, e.g. 'get kp' 'move 400 0 500'; ? ! ~ ^X are "
                  "sent as real-time bytes")
      ->type_name("LINE");
  cmd->add_option("--listen", st->listen_s,
                  "After the last reply, keep printing status and event lines for S seconds")
      ->type_name("S");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st](ArmContext& ctx) { return run_send(*st, ctx); }};
}

}  // namespace tendril::cli
