#include "lingxtend_input.hpp"

#include <sstream>

#include "error.hpp"
#include "numbers.hpp"
#include "units.hpp"

namespace tendril::cli {

namespace {

const char* const k_input_names[6] = {"s1", "s2", "theta1", "theta2", "theta3", "theta4"};

}  // namespace

std::string lx_input_name(int input) {
  switch (input) {
    case 1:
      return "slider 1 (s1)";
    case 2:
      return "slider 2 (s2)";
    case 3:
      return "theta1 (yaw of link d2)";
    case 4:
      return "theta2 (yaw of link d3)";
    case 5:
      return "theta3 (pitch)";
    case 6:
      return "theta4 (roll)";
    default:
      return "both sliders";
  }
}

std::string lx_unit(int input) {
  return input >= 1 && input <= 2 ? "mm" : "deg";
}

double lx_to_user(int input, double si) {
  return input >= 1 && input <= 2 ? si * k_mm_per_m : si * k_deg_per_rad;
}

double lx_from_user(int input, double user) {
  return input >= 1 && input <= 2 ? user * k_m_per_mm : user * k_rad_per_deg;
}

std::vector<double> lx_user_values(const LxInputs& q) {
  std::vector<double> v;
  for (int i = 0; i < 6; ++i) v.push_back(lx_to_user(i + 1, q[i]));
  return v;
}

std::string lx_config_text(const LxInputs& q) {
  const std::vector<double> v = lx_user_values(q);
  return "(s1, s2) = (" + num(v[0]) + ", " + num(v[1]) + ") mm, theta = (" + num(v[2]) + ", " +
         num(v[3]) + ", " + num(v[4]) + ", " + num(v[5]) + ") deg";
}

Json lx_config_json(const LxInputs& q) {
  const std::vector<double> v = lx_user_values(q);
  Json j = Json::object();
  j["s_mm"] = Json::array({json_number(v[0]), json_number(v[1])});
  j["theta_deg"] =
      Json::array({json_number(v[2]), json_number(v[3]), json_number(v[4]), json_number(v[5])});
  return j;
}

LxInputs lx_parse_inputs(const std::vector<std::string>& tokens, const std::string& what) {
  if (tokens.size() != 6) {
    std::string got;
    for (const std::string& a : tokens) got += " '" + std::string(trim(a)) + "'";
    throw CliError::input(what +
                          " takes the 6 inputs of the lingxtend arm, S1 S2 in mm and T1 T2 T3 T4 "
                          "in degrees, got " +
                          std::to_string(tokens.size()) + (tokens.empty() ? "" : ":" + got));
  }
  std::vector<std::string> names;
  for (const char* n : k_input_names)
    names.push_back(what == "fk" || what == "jacobian" ? std::string(n) : what + " " + n);
  const std::vector<double> v = parse_numbers(tokens, names);
  LxInputs q{};
  for (int i = 0; i < 6; ++i) q[i] = lx_from_user(i + 1, v[i]);
  return q;
}

std::vector<double> parse_list(const std::string& token, const std::vector<std::string>& names,
                               const std::string& what) {
  std::vector<std::string> parts;
  std::stringstream ss(std::string(trim(token)));
  for (std::string item; std::getline(ss, item, ',');) parts.push_back(item);
  if (!token.empty() && token.back() == ',') parts.push_back("");
  if (parts.size() != names.size()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
    throw CliError::input(what + " takes " + std::to_string(names.size()) +
                          " comma-separated values " + list + ", got " +
                          std::to_string(parts.size()) + ": '" + std::string(trim(token)) + "'");
  }
  std::vector<std::string> full;
  for (const std::string& n : names) full.push_back(what + " " + n);
  return parse_numbers(parts, full);
}

LxInputs lx_parse_config(const std::string& token, const std::string& what) {
  const std::vector<double> v = parse_list(token, {"S1", "S2", "T1", "T2", "T3", "T4"}, what);
  LxInputs q{};
  for (int i = 0; i < 6; ++i) q[i] = lx_from_user(i + 1, v[i]);
  return q;
}

bool lx_is_length(const LxViolation& v) {
  using lingxtend::Constraint;
  return v.constraint == Constraint::RailStart || v.constraint == Constraint::RailEnd ||
         v.constraint == Constraint::SliderGap || v.constraint == Constraint::Reach;
}

std::string lx_limit_message(const LxViolation& v) {
  using lingxtend::Constraint;
  const double s = lx_is_length(v) ? k_mm_per_m : k_deg_per_rad;
  const std::string value = num(v.value * s), lo = num(v.min * s), hi = num(v.max * s);
  switch (v.constraint) {
    case Constraint::RailStart:
      return "slider 1 = " + value + " mm is before the start of the rail (slider 1 travels [" +
             lo + ", " + hi + "] mm)";
    case Constraint::RailEnd:
      return "slider 2 = " + value + " mm puts its carriage past the end of the rail (slider 2 " +
             "travels [" + lo + ", " + hi + "] mm)";
    case Constraint::SliderGap:
      return "the carriages are " + value + " mm apart, closer than their minimum gap (the gap " +
             "must lie within [" + lo + ", " + hi + "] mm)";
    case Constraint::LinkageMargin:
      return "the links are " + value + " deg above the rail, flatter than their margin (their " +
             "elevation must lie within [" + lo + ", " + hi + "] deg)";
    case Constraint::JointRange:
      return lx_input_name(v.input) + " = " + value + " deg is outside its range [" + lo + ", " +
             hi + "] deg";
    case Constraint::Reach:
      return "the carriages are " + value + " mm apart, too far for the links to close (they " +
             "close up to a gap of " + hi + " mm)";
    case Constraint::None:
      break;
  }
  return "no limit is violated";
}

Json lx_limit_details(const LxViolation& v) {
  const bool len = lx_is_length(v);
  const double s = len ? k_mm_per_m : k_deg_per_rad;
  const std::string u = len ? "_mm" : "_deg";
  Json d = Json::object();
  d["constraint"] = lingxtend::constraint_name(v.constraint);
  d["input"] = v.input;
  d["input_name"] = v.input >= 1 && v.input <= 6 ? k_input_names[v.input - 1] : "sliders";
  d["value" + u] = json_number(v.value * s);
  d["min" + u] = json_number(v.min * s);
  d["max" + u] = json_number(v.max * s);
  return d;
}

}  // namespace tendril::cli
