// The experiments' CSV tables (tables.hpp).
#include "tendril/host/experiments/tables.hpp"

#include <cmath>
#include <utility>

#include "tendril/host/analysis/output_files.hpp"

namespace tendril::host::experiments {

namespace {

using analysis::CsvWriter;

constexpr double k_deg = 180.0 / 3.14159265358979323846;

// "<prefix><i><suffix>", built by appending (GCC 12 warns falsely on "A" + std::to_string(i)).
std::string numbered(const char* prefix, int i, const std::string& suffix) {
  std::string s(prefix);
  s += std::to_string(i);
  s += suffix;
  return s;
}

std::vector<std::string> record_columns(const std::vector<ExtraColumn>& extra) {
  std::vector<std::string> c = {"t_s", "t_rel_s", "state", "fault"};
  for (const char* what : {"target", "true", "encoder"})
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string(what) + "_" + a + "_mm");
  c.push_back("err_true_mm");
  c.push_back("err_encoder_mm");
  for (const char* what : {"set", "encoder", "true"})
    for (int i = 1; i <= 3; ++i) c.push_back(numbered("A", i, std::string("_") + what + "_deg"));
  for (int i = 1; i <= 3; ++i) c.push_back(numbered("A", i, "_rate_rad_s"));
  for (int i = 1; i <= 3; ++i) c.push_back(numbered("A", i, "_set_rate_rad_s"));
  for (int j = 1; j <= 4; ++j) c.push_back(numbered("theta", j, "_rate_rad_s"));
  for (int j = 1; j <= 4; ++j) c.push_back(numbered("theta", j, "_set_rate_rad_s"));
  const std::pair<const char*, const char*> per_motor[] = {
      {"V", "_v"}, {"I", "_a"}, {"motor", "_rad_s"}, {"residual", "_v"}};
  for (const auto& [what, unit] : per_motor)
    for (int i = 1; i <= 3; ++i) c.push_back(numbered(what, i, unit));
  c.push_back("contact_n");
  c.push_back("supply_on");
  for (const ExtraColumn& e : extra) c.push_back(e.name);
  return c;
}

// Joint rates from drive-axis rates: theta1 = A1, theta2 = A2, theta3 = A3 - A2, and the
// passive theta4 = -(theta2 + theta3)' = -A3 (the end link's orientation is held).
void joint_rates(CsvWriter& w, const Vec3d& a) {
  w.number(a[0]).number(a[1]).number(a[2] - a[1]).number(-a[2]);
}

}  // namespace

void write_records_csv(const std::filesystem::path& path, const std::vector<CycleRecord>& rec,
                       double t0_s, const std::vector<ExtraColumn>& extra) {
  for (const ExtraColumn& e : extra)
    if (e.values.size() != rec.size())
      throw analysis::OutputError("column " + e.name + " of " + path.string() + " has " +
                                  std::to_string(e.values.size()) + " values for " +
                                  std::to_string(rec.size()) + " records");
  CsvWriter w(path, record_columns(extra));
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const CycleRecord& r = rec[k];
    w.number(r.t_s).number(r.t_s - t0_s).number(static_cast<int>(r.state)).number(r.fault_code);
    for (const Vec3d* v : {&r.target_m, &r.true_m, &r.encoder_m})
      for (double x : *v) w.number(x * 1e3);
    w.number(distance(r.true_m, r.target_m) * 1e3).number(distance(r.encoder_m, r.target_m) * 1e3);
    for (const Vec3d* v : {&r.axis_set_rad, &r.axis_enc_rad, &r.axis_true_rad})
      for (double x : *v) w.number(x * k_deg);
    Vec3d set_rate{};
    if (k > 0 && r.t_s > rec[k - 1].t_s)
      for (int i = 0; i < 3; ++i)
        set_rate[i] = (r.axis_set_rad[i] - rec[k - 1].axis_set_rad[i]) / (r.t_s - rec[k - 1].t_s);
    for (double x : r.axis_true_rad_s) w.number(x);
    for (double x : set_rate) w.number(x);
    joint_rates(w, r.axis_true_rad_s);
    joint_rates(w, set_rate);
    for (const Vec3d* v : {&r.motor_v, &r.current_a, &r.motor_rad_s, &r.residual_v})
      for (double x : *v) w.number(x);
    w.number(std::sqrt(r.contact_n[0] * r.contact_n[0] + r.contact_n[1] * r.contact_n[1] +
                       r.contact_n[2] * r.contact_n[2]));
    w.number(r.supply_on ? 1 : 0);
    for (const ExtraColumn& e : extra) w.number(e.values[k]);
    w.end_row();
  }
  w.close();
}

std::string tracking_csv(const TrackingRun& r) {
  return r.shape.id + "_" + r.config.id + ".csv";
}

std::string collision_csv(const CollisionRun& r) {
  return "collision_" + r.scenario.id + "_" + r.config.id + ".csv";
}

std::vector<std::string> write_circle_tables(const CircleResult& res,
                                             const std::filesystem::path& dir) {
  std::vector<std::string> files;
  CsvWriter s(dir / "circle_summary.csv",
              {"shape", "config", "controller", "loop_hz", "reply", "completed", "alarm", "samples",
               "rmse_true_mm", "max_true_mm", "rmse_encoder_mm", "max_encoder_mm", "rmse_path_mm",
               "max_path_mm", "peak_A1_rad_s", "peak_A2_rad_s", "peak_A3_rad_s"});
  for (const TrackingRun& r : res.runs) {
    s.text(r.shape.id).text(r.config.id).number(r.config.controller).number(r.config.loop_hz);
    s.text(r.reply).number(r.completed() ? 1 : 0).text(r.alarm);
    s.number(static_cast<double>(r.true_error.samples));
    for (const ErrorStats* e : {&r.true_error, &r.encoder_error, &r.path_error})
      s.number(e->rmse * 1e3).number(e->max * 1e3);
    for (double v : r.peak_axis_rate_rad_s) s.number(v);
    s.end_row();
    if (r.records.empty()) continue;
    std::vector<double> phase(r.phase.begin(), r.phase.end()), path;
    for (const CycleRecord& c : r.records)
      path.push_back(r.shape.geometry.distance_m(c.true_m) * 1e3);
    // The shape's commanded path in its own plane, for the figures.
    std::vector<double> u, v, tu, tv;
    for (const CycleRecord& c : r.records) {
      u.push_back(c.true_m[r.shape.plane[0]] * 1e3);
      v.push_back(c.true_m[r.shape.plane[1]] * 1e3);
      tu.push_back(c.target_m[r.shape.plane[0]] * 1e3);
      tv.push_back(c.target_m[r.shape.plane[1]] * 1e3);
    }
    std::vector<double> eu, ev;
    for (const CycleRecord& c : r.records) {
      eu.push_back(c.encoder_m[r.shape.plane[0]] * 1e3);
      ev.push_back(c.encoder_m[r.shape.plane[1]] * 1e3);
    }
    write_records_csv(dir / tracking_csv(r), r.records, r.shape_start_s,
                      {{"phase", phase},
                       {"err_path_mm", path},
                       {"plane_u_true_mm", u},
                       {"plane_v_true_mm", v},
                       {"plane_u_target_mm", tu},
                       {"plane_v_target_mm", tv},
                       {"plane_u_encoder_mm", eu},
                       {"plane_v_encoder_mm", ev}});
    files.push_back(tracking_csv(r));
  }
  s.close();
  files.insert(files.begin(), "circle_summary.csv");
  return files;
}

std::vector<std::string> write_hold_tables(const HoldResult& h, const std::filesystem::path& dir) {
  std::vector<double> drift;
  const CycleRecord* ref = nullptr;
  for (const CycleRecord& r : h.records)
    if (!ref && r.t_s >= h.cut_s) ref = &r;
  const CycleRecord* win = nullptr;
  for (const CycleRecord& r : h.records)
    if (!win && r.t_s >= h.window_start_s()) win = &r;
  std::vector<double> window_drift, window_encoder;
  for (const CycleRecord& r : h.records) {
    drift.push_back(ref && r.t_s >= h.cut_s ? distance(r.true_m, ref->true_m) * 1e6 : NAN);
    const bool in = win && r.t_s >= h.window_start_s();
    window_drift.push_back(in ? distance(r.true_m, win->true_m) * 1e6 : NAN);
    window_encoder.push_back(in ? distance(r.encoder_m, win->encoder_m) * 1e6 : NAN);
  }
  write_records_csv(dir / "hold.csv", h.records, h.cut_s,
                    {{"moved_since_cut_um", drift},
                     {"drift_true_um", window_drift},
                     {"drift_encoder_um", window_encoder}});
  CsvWriter s(
      dir / "hold_summary.csv",
      {"payload_kg", "cut_s", "rest_after_cut_s", "came_to_rest", "coast_mm", "ring_um", "window_s",
       "drift_um", "encoder_drift_um", "encoder_gap_mm", "alarm", "alarm_after_cut_s"});
  s.number(h.payload_kg).number(h.cut_s).number(h.rest_s - h.cut_s).number(h.came_to_rest);
  s.number(h.coast_m * 1e3).number(h.ring_m * 1e6).number(h.window_s).number(h.drift_m * 1e6);
  s.number(h.encoder_drift_m * 1e6).number(h.encoder_gap_m * 1e3).text(h.alarm);
  if (h.alarmed) {
    s.number(h.alarm_after_cut_s);
  } else {
    s.empty();
  }
  s.end_row();
  s.close();
  return {"hold_summary.csv", "hold.csv"};
}

std::vector<std::string> write_collision_tables(const CollisionResult& res,
                                                const std::filesystem::path& dir) {
  std::vector<std::string> files = {"collision_summary.csv"};
  CsvWriter s(dir / "collision_summary.csv",
              {"scenario", "config", "threshold_v", "contact", "contact_s", "detected",
               "outputs_off_s", "detection_ms", "currents_off_ms", "motors_still_ms",
               "peak_force_n", "force_at_stop_n", "max_penetration_mm", "alarm"});
  for (const CollisionRun& r : res.runs) {
    s.text(r.scenario.id).text(r.config.id).number(r.threshold_v).number(r.contact ? 1 : 0);
    if (r.contact) {
      s.number(r.contact_s);
    } else {
      s.empty();
    }
    s.number(r.detected ? 1 : 0);
    if (r.contact && r.stopped) {
      s.number(r.outputs_off_s).number(r.detection_s() * 1e3);
      s.number((r.currents_off_s - r.contact_s) * 1e3)
          .number((r.motors_still_s - r.contact_s) * 1e3);
    } else {
      s.empty().empty().empty().empty();
    }
    s.number(r.peak_force_n).number(r.force_at_stop_n).number(r.max_penetration_m * 1e3);
    s.text(r.alarm);
    s.end_row();
    std::vector<double> pen;
    for (double p : r.penetration) pen.push_back(p * 1e3);
    if (r.records.empty()) continue;
    write_records_csv(dir / collision_csv(r), r.records, r.contact ? r.contact_s : 0,
                      {{"penetration_mm", pen}});
    files.push_back(collision_csv(r));
  }
  s.close();
  return files;
}

std::string repeatability_csv(const RepeatabilitySeries& s) {
  return s.backlash_deg > 0 ? "repeatability.csv" : "repeatability_no_backlash.csv";
}

std::vector<std::string> write_repeatability_tables(const RepeatabilityResult& res,
                                                    const std::filesystem::path& dir) {
  std::vector<const RepeatabilitySeries*> all = {&res.main};
  for (const RepeatabilitySeries& s : res.reference) all.push_back(&s);
  std::vector<std::string> files;
  for (const RepeatabilitySeries* s : all) {
    CsvWriter w(dir / repeatability_csv(*s),
                {"backlash_deg", "trial",        "completed",    "force_x_n",    "force_y_n",
                 "force_z_n",    "true_x_mm",    "true_y_mm",    "true_z_mm",    "encoder_x_mm",
                 "encoder_y_mm", "encoder_z_mm", "dev_x_um",     "dev_y_um",     "dev_z_um",
                 "dist_um",      "enc_dev_x_um", "enc_dev_y_um", "enc_dev_z_um", "enc_dist_um"});
    std::size_t used = 0;
    for (std::size_t j = 0; j < s->trials.size(); ++j) {
      const RepeatabilityTrial& t = s->trials[j];
      w.number(s->backlash_deg).number(static_cast<double>(j + 1)).number(t.completed ? 1 : 0);
      for (double f : t.force_n) w.number(f);
      for (double x : t.true_m) w.number(x * 1e3);
      for (double x : t.encoder_m) w.number(x * 1e3);
      const bool stats = t.completed && used < s->true_rp.deviations.size();
      for (const Repeatability* rp : {&s->true_rp, &s->encoder_rp}) {
        if (stats) {
          for (double d : rp->deviations[used]) w.number(d * 1e6);
          w.number(rp->distances[used] * 1e6);
        } else {
          w.empty().empty().empty().empty();
        }
      }
      if (stats) ++used;
      w.end_row();
    }
    w.close();
    files.push_back(repeatability_csv(*s));
  }
  return files;
}

}  // namespace tendril::host::experiments
