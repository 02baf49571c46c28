// `tendril params [NAME [VALUE]]`: the controller's parameters — all of them, one, or set one
// (applied at once and stored by the controller; docs/controller.md lists them).
//
// The controller answers `params` and `get` with lines `param NAME VALUE UNIT [MIN, MAX]`
// (docs/protocol.md); UNIT is `-` for a dimensionless parameter.
#include <memory>

#include "arm_commands.hpp"
#include "numbers.hpp"
#include "tendril/link/status_fields.hpp"

namespace tendril::cli {

namespace {

struct Param {
  std::string name;
  double value = 0;
  std::string unit;
  double min = 0, max = 0;
  std::string value_text;  // as the controller sent it (6 significant digits)
};

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::string w;
  for (char c : line) {
    if (c == ' ' || c == '\t') {
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

// Parses `param NAME VALUE UNIT [MIN, MAX]`; CliError 920 for a line that does not.
Param parse_param(const std::string& line) {
  const std::vector<std::string> w = words(line);
  const auto bad = [&]() {
    return coded_error(920, "link_error", "unreadable parameter line: '" + line + "'");
  };
  if (w.size() != 6 || w[0] != "param" || w[4].size() < 3 || w[4].front() != '[' ||
      w[4].back() != ',' || w[5].size() < 2 || w[5].back() != ']')
    throw bad();
  const auto value = link::parse_number(w[2]);
  const auto min = link::parse_number(w[4].substr(1, w[4].size() - 2));
  const auto max = link::parse_number(w[5].substr(0, w[5].size() - 1));
  if (!value || !min || !max) throw bad();
  return Param{w[1], *value, w[3], *min, *max, w[2]};
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string pad_left(const std::string& s, std::size_t width) {
  return s.size() < width ? std::string(width - s.size(), ' ') + s : s;
}

struct ParamsState {
  ArmCommonOptions opt;
  std::vector<std::string> args;  // [NAME [VALUE]]
};

Output run_params(const ParamsState& st, ArmContext& ctx) {
  if (st.args.size() > 2)
    throw CliError::input("params takes at most NAME and VALUE, got " +
                          std::to_string(st.args.size()) + " words");
  const bool set = st.args.size() == 2;
  std::string name;
  if (!st.args.empty()) name = std::string(trim(st.args[0]));
  if (set) {
    const std::string value(trim(st.args[1]));
    parse_number(value, name);
    ctx.link.command("set " + name + " " + value);
  }
  const link::Response r = ctx.link.command(name.empty() ? "params" : "get " + name);
  std::vector<Param> params;
  for (const std::string& line : r.data)
    if (line.rfind("param ", 0) == 0) params.push_back(parse_param(line));

  Output out;
  out.json = arm_json_header("tendril.arm_params/1", ctx.link);
  if (set) out.json["set"] = name;
  Json list = Json::array();
  std::string text = pad("name", 24) + pad_left("value", 12) + "  " + pad("unit", 9) + "range\n";
  for (const Param& p : params) {
    Json j = Json::object();
    j["name"] = p.name;
    j["value"] = json_number(p.value);
    j["unit"] = p.unit;
    j["min"] = json_number(p.min);
    j["max"] = json_number(p.max);
    list.push_back(j);
    text += pad(p.name, 24) + pad_left(p.value_text, 12) + "  " + pad(p.unit, 9) + "[" +
            num(p.min) + ", " + num(p.max) + "]\n";
  }
  out.json["params"] = list;
  out.text = (set ? "set " + name + " (applied and stored by the controller)\n" : "") + text;
  return out;
}

}  // namespace

ArmCommand add_arm_params_command(CLI::App& app) {
  auto st = std::make_shared<ParamsState>();
  CLI::App* cmd = app.add_subcommand(
      "params", "The controller's parameters: list them all, get NAME, or set NAME VALUE");
  cmd->add_option("args", st->args, "NAME: one parameter; NAME VALUE: set it (in its unit)")
      ->type_name("[NAME [VALUE]]");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [st](ArmContext& ctx) { return run_params(*st, ctx); }};
}

}  // namespace tendril::cli
