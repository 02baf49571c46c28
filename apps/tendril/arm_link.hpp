// The connection the arm commands drive an arm through: a serial port (the Arduino, or the pty
// of tendril-sim) or, when no --port is given, a simulated arm inside this process.
//
// Either way the commands see one LineClient and the same line protocol (docs/protocol.md).
// ArmLink adds what every command needs on top of it:
//   - the controller's `error CODE NAME: MESSAGE` replies and link failures as CliErrors with
//     the controller's code (920 link_error for the link itself) and their exit codes;
//   - a clock: the arm's simulated time in-process, the monotonic wall clock over a port, so
//     that waits mean the same on both;
//   - the link watchdog kept fed: the controller stops a moving arm after link_timeout_ms
//     (1000 ms) of host silence, so every wait sends a status query '?' every 0.25 s;
//   - pushed status lines and events fanned out to listeners (progress, recording).
// In-process the arm runs in simulated time (reads run it forward as fast as it computes);
// set_real_time(true) paces it to the wall clock instead, for people watching it (teleop,
// status --watch).
#pragma once

#include <array>
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "error.hpp"
#include "tendril/link/line_client.hpp"
#include "tendril/link/link_error.hpp"
#include "tendril/link/serial_port.hpp"
#include "tendril/link/status_fields.hpp"

namespace tendril::sim {
class VirtualArm;
}

namespace tendril::cli {

// Host-only code 930 `interrupted`: Ctrl-C (SIGINT) or SIGTERM ended a command that was
// driving the arm; the arm was sent `stop` first. Exit code 130.
inline constexpr int k_code_interrupted = 930;

// Exit codes of the arm commands beside ExitCode (docs/cli.md, "Exit codes").
inline constexpr int k_exit_refused = 5;        // 403-405, 5xx, 6xx: the arm's state or an alarm
inline constexpr int k_exit_link = 6;           // 920 link_error
inline constexpr int k_exit_interrupted = 130;  // 930 interrupted (128 + SIGINT)

// The exit code of a result code: 1 for a malformed request (1xx, 400-402, 406), 2 for what
// the arm's geometry or limits cannot do (2xx, 3xx), 5 for a refusal in the arm's present
// state or an alarm (403-405, 5xx, 6xx), 6 for a link failure (920), 130 when interrupted.
int exit_code_for(int code);

// A CliError with a result code that may come from the controller.
CliError coded_error(int code, const std::string& name, const std::string& message);

// How to reach the arm: options every arm command takes.
struct PortOptions {
  std::string port;                 // serial device or pty; empty: the built-in simulated arm
  int baud = link::k_default_baud;  // line speed (bit/s)
  double timeout_s = 5.0;           // longest wait for a reply (s)
  bool checksum = false;            // send `*HH` checksums (and check the controller's)
};

// A status report (docs/protocol.md, "Status reports"), read from its key=value fields.
struct ArmStatus {
  std::string state;                     // idle, moving, ... (protocol states)
  bool calibrated = false;               // cal=1
  std::array<double, 3> q_deg{};         // measured joints theta1..theta3 (deg)
  std::array<double, 3> p_mm{};          // measured endpoint x, y, z (mm)
  std::array<double, 3> target_q_deg{};  // joint targets followed now (deg)
  std::array<double, 3> target_p_mm{};   // endpoint target now (mm)
  std::string fault = "none";            // latched alarm's name
  int queue = 0;                         // motions waiting
  bool hold = false;                     // feed hold
  bool reduced = false;                  // reduced-speed mode
  std::string grip = "open";             // open or closed
  double t_s = 0;                        // controller time since start (s)

  // Reads the fields; CliError 920 naming the key when one is missing or malformed.
  static ArmStatus from(const link::StatusFields& f);
};

class ArmLink {
 public:
  using StatusListener = std::function<void(const link::StatusFields&)>;
  using EventListener = std::function<void(const std::string&)>;

  // Opens opt.port, or starts the built-in simulated arm (calibrated, at the calibration
  // posture) when it is empty. CliError 920 when the port cannot be opened or does not answer.
  static std::unique_ptr<ArmLink> open(const PortOptions& opt);
  // A link to a simulated arm the caller owns, in simulated time (tests: several commands on
  // one arm).
  ArmLink(sim::VirtualArm& arm, const PortOptions& opt);
  ~ArmLink();
  ArmLink(const ArmLink&) = delete;
  ArmLink& operator=(const ArmLink&) = delete;

  // The port's name for messages ("/dev/ttyACM0", "the built-in simulated arm").
  const std::string& name() const { return name_; }
  // The simulated arm, or nullptr over a port.
  sim::VirtualArm* virtual_arm() { return arm_; }
  bool simulated() const { return arm_ != nullptr; }
  const PortOptions& options() const { return options_; }
  link::LineClient& client() { return *client_; }

  // In-process only: pace the arm's time to the wall clock (true) or run it as fast as it
  // computes (false, the default). No effect over a port, which is real time anyway.
  void set_real_time(bool on);
  bool real_time() const;
  // Seconds on the arm's clock: simulated time in-process, the monotonic clock over a port.
  double now_s() const;

  // Sends `line` and returns its reply; an `error` reply throws it as a CliError with the
  // controller's code, naming the request.
  link::Response command(std::string_view line);
  // Sends `line` and returns its reply, `ok` or `error` alike (for `send`).
  link::Response request(std::string_view line);
  // Sends a real-time byte ('?', '!', '~', 0x18).
  void realtime(char byte);
  // Asks for a status report ('?') and returns it.
  ArmStatus status();
  // The newest status report received, if any.
  std::optional<ArmStatus> last_status() const;

  // Handles what arrives within `wait_s` seconds (returning early when lines come). With
  // `keep_alive`, first sends a status query when the host has sent nothing for 0.25 s, which
  // keeps the controller's link watchdog fed and the status fresh.
  void pump(double wait_s, bool keep_alive = true);
  // Pumps until `seconds` have passed on the arm's clock, or `interrupted` returns true
  // (checked between pumps; then returns false).
  bool wait_for(double seconds, const std::function<bool()>& interrupted);

  // Events received and not yet taken, oldest first.
  std::deque<std::string>& events() { return events_; }

  // Listeners for pushed lines: status reports (including those answering '?') and events.
  int add_status_listener(StatusListener f);
  int add_event_listener(EventListener f);
  void remove_listener(int id);

 private:
  struct Stream;
  ArmLink(std::unique_ptr<link::ByteStream> port, const PortOptions& opt);
  ArmLink(std::unique_ptr<sim::VirtualArm> owned, const PortOptions& opt);
  void start(const PortOptions& opt);
  void on_status(const link::StatusFields& f);
  void on_event(const std::string& line);
  [[noreturn]] void fail(const link::LinkError& e) const;

  PortOptions options_;
  std::string name_;
  std::unique_ptr<sim::VirtualArm> owned_arm_;
  sim::VirtualArm* arm_ = nullptr;
  std::unique_ptr<link::ByteStream> port_;
  Stream* sim_stream_ = nullptr;  // port_ when in-process
  std::unique_ptr<link::LineClient> client_;
  std::chrono::steady_clock::time_point wall_origin_;
  double last_sent_s_ = -1e9;  // when the host last sent something (now_s() clock)
  bool answered_ = false;      // a request has had its reply
  std::optional<link::StatusFields> last_status_;
  std::deque<std::string> events_;
  std::map<int, StatusListener> status_listeners_;
  std::map<int, EventListener> event_listeners_;
  int next_listener_ = 1;
};

// A CliError for a LinkError: the controller's code when it has one, else 920 link_error.
CliError link_failure(const link::LinkError& e);

}  // namespace tendril::cli
