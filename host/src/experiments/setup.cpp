// The experiments' controller configurations and setup lines (setup.hpp).
#include "tendril/host/experiments/setup.hpp"

namespace tendril::host::experiments {

LoopConfig paper_pd_100hz() { return {"pd100", "paper's PD at 100 Hz", 1, 100}; }
LoopConfig tendril_pid_1khz() { return {"pid1k", "Tendril PID + feed-forward at 1 kHz", 0, 1000}; }
LoopConfig tendril_pid_100hz() { return {"pid100", "Tendril PID + feed-forward at 100 Hz", 0, 100}; }

std::vector<SetupLine> setup_lines(const LoopConfig& c, Purpose p) {
  std::vector<SetupLine> s;
  s.push_back({"set controller " + std::to_string(c.controller),
               c.controller == 1 ? "the paper's PD (section 7.9)" : "Tendril's PID", false});
  s.push_back({"set loop_hz " + std::to_string(c.loop_hz), "the control rate", false});
  s.push_back({"set link_timeout_ms 0",
               "the bench is the host, in process: it never falls silent, and sends nothing "
               "while it waits for a motion",
               false});
  if (c.controller == 1)
    s.push_back({"set follow_err_deg 90",
                 "the paper's PD has no feed-forward and lags v / (K kp), past the 5 deg "
                 "following-error limit at tracking speed; the paper's loop has no such monitor",
                 false});
  // Temporary: on the plant as it is tuned now, normal motion trips the collision monitor
  // (514 after about 0.1 s at the 5 V default). Loosened until the tuning lands.
  if (p == Purpose::Collision) {
    s.push_back({"set collision_v 20",
                 "the collision threshold above the residual of normal motion on the present "
                 "plant tuning (up to about 13 V), so that only the obstacle trips it",
                 true});
  } else {
    s.push_back({"set collision_v 44",
                 "the collision monitor out of the way (its largest threshold): normal motion "
                 "trips it at the 5 V default on the present plant tuning",
                 true});
  }
  return s;
}

void apply_setup(Bench& b, const LoopConfig& c, Purpose p, const std::vector<SetupLine>& extra) {
  for (const SetupLine& l : setup_lines(c, p)) b.send_ok(l.line);
  for (const SetupLine& l : extra) b.send_ok(l.line);
}

std::string setup_markdown(const std::vector<SetupLine>& lines) {
  std::string s;
  for (const SetupLine& l : lines)
    s += "- `" + l.line + "`: " + l.why + (l.temporary ? " (**temporary**)" : "") + "\n";
  return s;
}

}  // namespace tendril::host::experiments
