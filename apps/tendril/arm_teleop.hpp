// `tendril teleop`: keyboard point mode (the paper's section 8.4) — keys step the endpoint
// target, one status line shows where the arm is.
//
// The loop reads keys from a KeySource, never from the terminal directly: the terminal (raw
// mode, restored on exit and on signals) in use, a scripted key stream in tests, plain bytes
// when stdin is a pipe (`printf 'wwq' | tendril teleop`). The simulated arm runs on the wall
// clock while a person drives it; with scripted keys it runs in simulated time.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "arm_commands.hpp"

namespace tendril::cli {

// Where keys come from.
class KeySource {
 public:
  virtual ~KeySource() = default;
  // The bytes that arrived within `timeout_s` ("" when none); nullopt at the end of input.
  virtual std::optional<std::string> read(double timeout_s) = 0;
};

// A scripted key stream: each read() returns the next chunk ("" lets the loop run once with no
// key), then the end of input.
class ScriptedKeys : public KeySource {
 public:
  explicit ScriptedKeys(std::vector<std::string> chunks) : chunks_(std::move(chunks)) {}
  std::optional<std::string> read(double) override;

 private:
  std::vector<std::string> chunks_;
  std::size_t next_ = 0;
};

// Keys from a file descriptor: a terminal is put into raw mode (no echo, no line editing,
// Ctrl-C as a key) until destruction, and restored as well when SIGHUP, SIGQUIT or SIGABRT
// ends the process; a pipe is read as it is.
class TerminalKeys : public KeySource {
 public:
  explicit TerminalKeys(int fd);
  ~TerminalKeys() override;
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;
  std::optional<std::string> read(double timeout_s) override;
  bool raw() const { return raw_; }

 private:
  int fd_;
  bool raw_ = false;
};

struct TeleopResult {
  int commands = 0;  // lines sent for keys
  int refused = 0;   // of which the controller refused
  ArmStatus last;    // the final status
};

// Runs the teleoperation loop until quit, the end of the keys, or Ctrl-C; leaves point mode
// with `stop`. Draws the status line on ctx.out() (rewritten in place on a terminal).
TeleopResult run_teleop_loop(ArmContext& ctx, KeySource& keys);

}  // namespace tendril::cli
