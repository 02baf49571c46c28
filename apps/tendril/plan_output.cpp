#include "plan_output.hpp"

#include "numbers.hpp"

namespace tendril::cli {

namespace lx = tendril::lingxtend;

namespace {

const char* const k_names[6] = {"s1", "s2", "theta1", "theta2", "theta3", "theta4"};

std::string percent(double fraction) {
  return fixed(100.0 * fraction, 1) + "%";
}

// The unit of a check's value: lengths and slider rates in mm, angles and joint rates in deg.
struct ValueUnit {
  double scale;
  std::string suffix;  // for JSON keys: "_mm", "_mm_s", "_deg_s2" ...
  std::string text;    // for sentences: "mm", "mm/s", "deg/s^2" ...
};

ValueUnit value_unit(const LxCheck& c) {
  using lx::Quantity;
  const bool slider = c.input == 1 || c.input == 2;
  switch (c.quantity) {
    case Quantity::Velocity:
      return slider ? ValueUnit{k_mm_per_m, "_mm_s", "mm/s"}
                    : ValueUnit{k_deg_per_rad, "_deg_s", "deg/s"};
    case Quantity::Acceleration:
      return slider ? ValueUnit{k_mm_per_m, "_mm_s2", "mm/s^2"}
                    : ValueUnit{k_deg_per_rad, "_deg_s2", "deg/s^2"};
    case Quantity::Clearance:
    case Quantity::TipDrift:
      return ValueUnit{k_mm_per_m, "_mm", "mm"};
    case Quantity::OrientationDrift:
      return ValueUnit{k_deg_per_rad, "_deg", "deg"};
    case Quantity::Position: {
      const LxViolation v{true, c.constraint, c.input, c.value, c.min, c.max};
      return lx_is_length(v) ? ValueUnit{k_mm_per_m, "_mm", "mm"}
                             : ValueUnit{k_deg_per_rad, "_deg", "deg"};
    }
    case Quantity::None:
      break;
  }
  return ValueUnit{1.0, "", ""};
}

}  // namespace

void check_plan_output_options(const PlanCommon& p) {
  if (p.csv == "-" && p.common.json)
    throw CliError::input("--csv - and --json both want stdout; write the CSV to a file");
  if (!(std::isfinite(p.rate_hz) && p.rate_hz > 0 && p.rate_hz <= 1e6))
    throw CliError::input("--rate must be a sample rate in Hz between 0 and 1e6 (is " +
                          num(p.rate_hz) + ")");
}

void require_within_limits(const lx::Model<double>& m, const LxInputs& q, const std::string& what) {
  LxInputs c = q;
  const LxViolation v = lx::enforce_limits(m, c);
  if (!v.violated) return;
  throw CliError::from_status(
      v.constraint == lx::Constraint::Reach ? Status::OutOfReach : Status::JointLimit,
      what + " is outside the limits: " + lx_limit_message(v), lx_limit_details(v));
}

std::string plan_csv_header(const std::vector<std::string>& extra) {
  std::string h = "t_s";
  for (int i = 0; i < 6; ++i) h += std::string(",") + k_names[i] + "_" + lx_unit(i + 1);
  for (int i = 0; i < 6; ++i) h += std::string(",") + k_names[i] + "_" + lx_unit(i + 1) + "_s";
  h += ",tip_x_mm,tip_y_mm,tip_z_mm";
  for (const std::string& e : extra) h += "," + e;
  return h + "\n";
}

std::string plan_csv_row(const lx::Model<double>& m, double t, const lx::Sample<double>& s,
                         const std::vector<double>& extra) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  std::string row = buf;
  const lx::Endpoint<double> e = lx::forward(m, s.q);
  auto cell = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.6f", v);
    row += std::string(buf) == ",-0.000000" ? ",0.000000" : buf;
  };
  for (int i = 0; i < 6; ++i) cell(lx_to_user(i + 1, s.q[i]));
  for (int i = 0; i < 6; ++i) cell(lx_to_user(i + 1, s.qd[i]));
  for (int i = 0; i < 3; ++i) cell(e.p_m[i] * k_mm_per_m);
  for (double v : extra) cell(v);
  return row + "\n";
}

void add_peaks_text(Text& t, const LxCheck& c, const LxLimits& lim) {
  t.cells("peaks", {"s1", "s2", "theta1", "theta2", "theta3", "theta4"});
  std::vector<double> sp, ac;
  std::vector<std::string> sf, af;
  for (int i = 0; i < 6; ++i) {
    sp.push_back(lx_to_user(i + 1, c.peak_speed[i]));
    ac.push_back(lx_to_user(i + 1, c.peak_accel[i]));
    sf.push_back(percent(c.peak_speed[i] / lim.speed[i]));
    af.push_back(percent(c.peak_accel[i] / lim.accel[i]));
  }
  t.numbers("  speed", sp, 3, "mm/s (sliders), deg/s (joints)");
  t.cells("    of the limit", sf);
  t.numbers("  acceleration", ac, 1, "mm/s^2, deg/s^2");
  t.cells("    of the limit", af);
  t.field("limits", fixed(lx_to_user(1, lim.speed[0]), 0) + " mm/s and " +
                        fixed(lx_to_user(1, lim.accel[0]), 0) + " mm/s^2 per slider, " +
                        fixed(lx_to_user(3, lim.speed[2]), 1) + " deg/s and " +
                        fixed(lx_to_user(3, lim.accel[2]), 1) + " deg/s^2 per joint");
}

Json peaks_json(const LxCheck& c, const LxLimits& lim) {
  Json j = Json::object();
  auto pair = [&](const double* v) {
    return Json::array({json_number(lx_to_user(1, v[0])), json_number(lx_to_user(2, v[1]))});
  };
  auto four = [&](const double* v) {
    Json a = Json::array();
    for (int i = 2; i < 6; ++i) a.push_back(json_number(lx_to_user(i + 1, v[i])));
    return a;
  };
  j["slider_speed_mm_s"] = pair(c.peak_speed.v);
  j["joint_speed_deg_s"] = four(c.peak_speed.v);
  j["slider_accel_mm_s2"] = pair(c.peak_accel.v);
  j["joint_accel_deg_s2"] = four(c.peak_accel.v);
  Json sf = Json::array(), af = Json::array();
  for (int i = 0; i < 6; ++i) {
    sf.push_back(json_number(c.peak_speed[i] / lim.speed[i]));
    af.push_back(json_number(c.peak_accel[i] / lim.accel[i]));
  }
  j["speed_fraction"] = sf;
  j["accel_fraction"] = af;
  Json l = Json::object();
  l["slider_speed_mm_s"] = json_number(lx_to_user(1, lim.speed[0]));
  l["slider_accel_mm_s2"] = json_number(lx_to_user(1, lim.accel[0]));
  l["joint_speed_deg_s"] = json_number(lx_to_user(3, lim.speed[2]));
  l["joint_accel_deg_s2"] = json_number(lx_to_user(3, lim.accel[2]));
  j["limits"] = l;
  return j;
}

Json check_json(const LxCheck& c) {
  Json j = Json::object();
  j["step_s"] = k_plan_check_step_s;
  j["samples"] = c.samples;
  j["status"] = status_name(c.status);
  return j;
}

Json csv_json(const PlanCommon& p, std::size_t rows) {
  if (p.csv.empty()) return nullptr;
  Json j = Json::object();
  j["path"] = p.csv;
  j["rate_hz"] = json_number(p.rate_hz);
  j["rows"] = rows;
  return j;
}

std::string check_failure(const LxCheck& c) {
  using lx::Quantity;
  const ValueUnit u = value_unit(c);
  const std::string at = "at t = " + fixed(c.time_s, 3) + " s, ";
  switch (c.quantity) {
    case Quantity::Position:
      return at + lx_limit_message(LxViolation{true, c.constraint, c.input, c.value, c.min, c.max});
    case Quantity::Velocity:
    case Quantity::Acceleration:
      return at + lx_input_name(c.input) + " would " +
             (c.quantity == Quantity::Velocity ? "move at " : "accelerate at ") +
             num(std::fabs(c.value) * u.scale) + " " + u.text + ", above its limit of " +
             num(c.max * u.scale) + " " + u.text;
    case Quantity::TipDrift:
      return at + "the tool tip would be " + num(c.value * u.scale) +
             " mm from where it must stay (tolerance " + num(c.max * u.scale) + " mm)";
    case Quantity::OrientationDrift:
      return at + "the tool would turn by " + num(c.value * u.scale) + " deg (" +
             (c.input == 0   ? "heading"
              : c.input == 5 ? "pitch"
                             : "roll") +
             "; tolerance " + num(c.max * u.scale) + " deg)";
    case Quantity::Clearance:
      return at + "the arm would be " + num(c.value * u.scale) + " mm high, above " +
             num(c.max * u.scale) + " mm";
    case Quantity::None:
      break;
  }
  return at + status_name(c.status);
}

Json check_failure_details(const LxCheck& c) {
  const ValueUnit u = value_unit(c);
  Json d = Json::object();
  d["time_s"] = json_number(c.time_s);
  d["quantity"] = lx::quantity_name(c.quantity);
  d["constraint"] = lx::constraint_name(c.constraint);
  d["input"] = c.input;
  d["input_name"] = c.input >= 1 && c.input <= 6 ? k_names[c.input - 1] : "none";
  d["value" + u.suffix] = json_number(c.value * u.scale);
  d["min" + u.suffix] = json_number(c.min * u.scale);
  d["max" + u.suffix] = json_number(c.max * u.scale);
  return d;
}

}  // namespace tendril::cli
