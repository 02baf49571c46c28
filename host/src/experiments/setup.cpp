// The experiments' controller configurations and setup lines (setup.hpp).
#include "tendril/host/experiments/setup.hpp"

namespace tendril::host::experiments {

LoopConfig paper_pd_100hz() {
  return {"pd100", "paper's PD at 100 Hz", 1, 100};
}
LoopConfig tendril_pid_1khz() {
  return {"pid1k", "Tendril PID + feed-forward at 1 kHz", 0, 1000};
}
LoopConfig tendril_pid_100hz() {
  return {"pid100", "Tendril PID + feed-forward at 100 Hz", 0, 100};
}

std::vector<SetupLine> setup_lines(const LoopConfig& c) {
  std::vector<SetupLine> s;
  s.push_back({"set controller " + std::to_string(c.controller),
               c.controller == 1 ? "the paper's PD (section 7.9)" : "Tendril's PID", false});
  s.push_back({"set loop_hz " + std::to_string(c.loop_hz), "the control rate", false});
  s.push_back({"set link_timeout_ms 0",
               "the bench is the host, in process: it never falls silent, and sends nothing "
               "while it waits for a motion",
               false});
  // The gains of each loop, as docs/controller.md tunes them on this plant (Tuning): the
  // defaults are the 1 kHz PID's; the 100 Hz loops need their own.
  auto gains = [&s](const char* name, const char* value, const std::string& why) {
    for (int i = 1; i <= 3; ++i) {
      std::string line = "set pid";
      line += std::to_string(i);
      line += std::string("_") + name + " " + value;
      s.push_back({line, why, false});
    }
  };
  if (c.controller == 1) {
    const std::string why =
        "the paper's PD tuned as a careful experimenter would (about 45 deg phase margin at "
        "100 Hz)";
    gains("kp", "10", why);
    gains("kd", "0.05", why);
    s.push_back({"set follow_err_deg 20",
                 "the paper's PD has no feed-forward and lags v K_e / kp (2.2 deg on the "
                 "circles); its loop has no following-error monitor",
                 false});
  } else if (c.loop_hz == 100) {
    const std::string why = "Tendril's PID tuned for 100 Hz";
    gains("kp", "10", why);
    gains("ki", "50", why);
    gains("kd", "0.05", why);
    gains("kff", "0.29", why);
  }
  return s;
}

void apply_setup(Bench& b, const LoopConfig& c, const std::vector<SetupLine>& extra) {
  for (const SetupLine& l : setup_lines(c)) b.send_ok(l.line);
  for (const SetupLine& l : extra) b.send_ok(l.line);
}

std::string setup_markdown(const std::vector<SetupLine>& lines) {
  // Consecutive lines with the same reason share one item.
  std::string s;
  for (std::size_t i = 0; i < lines.size();) {
    std::size_t j = i;
    std::string item = "- ";
    for (; j < lines.size() && lines[j].why == lines[i].why; ++j)
      item += std::string(j > i ? ", " : "") + "`" + lines[j].line + "`";
    s += item + ": " + lines[i].why + (lines[i].temporary ? " (**temporary**)" : "") + "\n";
    i = j;
  }
  return s;
}

}  // namespace tendril::host::experiments
