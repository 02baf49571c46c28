// `tendril info --arm lingxtend`: the model's rail, linkage, serial part, joint ranges and motion
// limits, and what follows from them (slider travel, the split's span and C's height range, the
// largest horizontal radius), all computed from the model in use.
#include "lingxtend_commands.hpp"
#include "tendril/arms/lingxtend.hpp"
#include "units.hpp"

namespace tendril::cli {

Output run_lingxtend_info(const Arm& arm) {
  const lingxtend::Model<double>& m = arm.lingxtend;
  const lingxtend::MotionParams<double>& mo = m.motion;
  const double mm = k_mm_per_m, dg = k_deg_per_rad;
  const double span_lo = lingxtend::min_span(m), span_hi = lingxtend::max_span(m);
  const lingxtend::Range<double> travel = lingxtend::slider1_travel(m, span_lo);
  const lingxtend::Range<double> apex = lingxtend::apex_height_range(m);
  const lingxtend::Range<double> elev = lingxtend::link_elevation_range(m);
  const double radius = lingxtend::max_horizontal_radius(m);
  const char* names[4] = {"theta1", "theta2", "theta3", "theta4"};
  const char* labels[4] = {"theta1 (yaw of link d2)", "theta2 (yaw of link d3)", "theta3 (pitch)",
                           "theta4 (roll)"};

  Output out;
  Json& j = out.json = json_header("tendril.info.lingxtend/1", arm);
  Json rail = Json::object();
  rail["length_mm"] = json_number(m.rail_length_m * mm);
  rail["slider_length_mm"] = json_number(m.slider_length_m * mm);
  rail["min_gap_mm"] = json_number(m.min_gap_m * mm);
  j["rail"] = rail;
  Json link = Json::object();
  link["link_mm"] = json_number(m.link_m * mm);
  link["gear_distance_mm"] = json_number(m.gear_distance_m * mm);
  link["pivot_height_mm"] = json_number(m.pivot_height_m * mm);
  link["apex_height_mm"] = json_number(m.apex_height_m * mm);
  link["apex_lateral_mm"] = json_number(m.apex_lateral_m * mm);
  link["min_link_elevation_deg"] = json_number(m.min_link_elevation_rad * dg);
  j["linkage"] = link;
  j["serial_mm"] =
      Json::array({json_number(m.d2_m * mm), json_number(m.d3_m * mm), json_number(m.d4_m * mm)});
  Json joints = Json::array();
  for (usize i = 0; i < 4; ++i) {
    Json o = Json::object();
    o["input"] = i + 3;
    o["name"] = names[i];
    o["min_deg"] = json_number(m.joint_rad[i].min * dg);
    o["max_deg"] = json_number(m.joint_rad[i].max * dg);
    joints.push_back(o);
  }
  j["joints"] = joints;
  Json mj = Json::object();
  mj["slider_speed_mm_s"] = json_number(mo.slider_speed_m_s * mm);
  mj["slider_accel_mm_s2"] = json_number(mo.slider_accel_m_s2 * mm);
  mj["slider_jerk_mm_s3"] = json_number(mo.slider_jerk_m_s3 * mm);
  mj["joint_speed_deg_s"] = json_number(mo.joint_speed_rad_s * dg);
  mj["joint_accel_deg_s2"] = json_number(mo.joint_accel_rad_s2 * dg);
  mj["joint_jerk_deg_s3"] = json_number(mo.joint_jerk_rad_s3 * dg);
  j["motion"] = mj;
  Json d = Json::object();
  d["slider1_travel_mm"] =
      Json::array({json_number(travel.min * mm), json_number(travel.max * mm)});
  d["span_mm"] = Json::array({json_number(span_lo * mm), json_number(span_hi * mm)});
  d["gap_mm"] = Json::array({json_number((span_lo - m.slider_length_m) * mm),
                             json_number((span_hi - m.slider_length_m) * mm)});
  d["link_elevation_deg"] = Json::array({json_number(elev.min * dg), json_number(elev.max * dg)});
  d["apex_height_mm"] = Json::array({json_number(apex.min * mm), json_number(apex.max * mm)});
  d["vertical_range_mm"] = json_number((apex.max - apex.min) * mm);
  d["max_horizontal_radius_mm"] = json_number(radius * mm);
  j["derived"] = d;

  Text t;
  t.field("arm", arm.name + " (" + arm.origin + " model)");
  t.numbers("rail length", {m.rail_length_m * mm}, 3, "mm");
  t.numbers("carriage e3, minimum gap", {m.slider_length_m * mm, m.min_gap_m * mm}, 3, "mm");
  t.numbers("links d1 d2 d3 d4", {m.link_m * mm, m.d2_m * mm, m.d3_m * mm, m.d4_m * mm}, 3, "mm");
  t.numbers("gears e2, pivots h, apex e1",
            {m.gear_distance_m * mm, m.pivot_height_m * mm, m.apex_height_m * mm}, 3, "mm");
  t.numbers("apex offset e4 (across)", {m.apex_lateral_m * mm}, 3, "mm");
  t.numbers("linkage margin", {m.min_link_elevation_rad * dg}, 3, "deg above flat");
  t.cells("joint ranges", {"min", "max"});
  for (usize i = 0; i < 4; ++i)
    t.numbers(std::string("  ") + labels[i], {m.joint_rad[i].min * dg, m.joint_rad[i].max * dg}, 3,
              "deg");
  t.heading("what follows");
  t.numbers("  slider 1 travel", {travel.min * mm, travel.max * mm}, 3,
            "mm (carriages at the minimum gap)");
  t.numbers("  pivot span s2 - s1", {span_lo * mm, span_hi * mm}, 3, "mm");
  t.numbers("  links above the rail", {elev.min * dg, elev.max * dg}, 3, "deg");
  t.numbers("  apex C height", {apex.min * mm, apex.max * mm}, 3,
            "mm (" + fixed((apex.max - apex.min) * mm, 1) + " mm of split)");
  t.numbers("  max horizontal radius", {radius * mm}, 3, "mm (e4 + d2 + d3 + d4)");
  t.heading("motion limits");
  t.field("  each slider", fixed(mo.slider_speed_m_s * mm, 0) + " mm/s, " +
                               fixed(mo.slider_accel_m_s2 * mm, 0) + " mm/s^2, " +
                               fixed(mo.slider_jerk_m_s3 * mm, 0) + " mm/s^3");
  t.field("  each joint", fixed(mo.joint_speed_rad_s * dg, 1) + " deg/s, " +
                              fixed(mo.joint_accel_rad_s2 * dg, 1) + " deg/s^2, " +
                              fixed(mo.joint_jerk_rad_s3 * dg, 1) + " deg/s^3");
  out.text = t.str();
  return out;
}

}  // namespace tendril::cli
