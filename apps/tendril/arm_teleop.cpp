// `tendril teleop` (arm_teleop.hpp): the terminal in raw mode, the key loop and its status line.
#include "arm_teleop.hpp"

#include <poll.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <iostream>
#include <memory>

#include "arm_teleop_keys.hpp"

namespace tendril::cli {

namespace {

// How often the status line asks for a fresh report (s).
constexpr double k_refresh_s = 0.1;
// How long one loop turn waits for the controller's lines (s): the keys' latency.
constexpr double k_turn_s = 0.02;

// The terminal's settings before raw mode, for the signal handlers: they can reach nothing
// but globals. One terminal at a time.
struct termios g_saved_termios {};
int g_raw_fd = -1;
std::atomic<bool> g_raw_active{false};
struct sigaction g_old_actions[3] = {};
constexpr int k_fatal_signals[3] = {SIGHUP, SIGQUIT, SIGABRT};

extern "C" void restore_terminal_and_die(int sig) {
  if (g_raw_active.load()) tcsetattr(g_raw_fd, TCSANOW, &g_saved_termios);
  signal(sig, SIG_DFL);
  raise(sig);
}

std::string triple(const std::array<double, 3>& a) {
  return fixed(a[0], 1) + " " + fixed(a[1], 1) + " " + fixed(a[2], 1);
}

}  // namespace

std::optional<std::string> ScriptedKeys::read(double) {
  if (next_ >= chunks_.size()) return std::nullopt;
  return chunks_[next_++];
}

TerminalKeys::TerminalKeys(int fd) : fd_(fd) {
  if (isatty(fd_) != 1 || g_raw_active.load()) return;
  struct termios t {};
  if (tcgetattr(fd_, &t) != 0) return;
  g_saved_termios = t;
  g_raw_fd = fd_;
  t.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG | IEXTEN);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | ICRNL | INLCR);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  struct sigaction sa {};
  sa.sa_handler = restore_terminal_and_die;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(k_fatal_signals[i], &sa, &g_old_actions[i]);
  g_raw_active.store(true);
  if (tcsetattr(fd_, TCSANOW, &t) != 0) {
    g_raw_active.store(false);
    for (int i = 0; i < 3; ++i) sigaction(k_fatal_signals[i], &g_old_actions[i], nullptr);
    return;
  }
  raw_ = true;
}

TerminalKeys::~TerminalKeys() {
  if (!raw_) return;
  tcsetattr(fd_, TCSANOW, &g_saved_termios);
  g_raw_active.store(false);
  for (int i = 0; i < 3; ++i) sigaction(k_fatal_signals[i], &g_old_actions[i], nullptr);
}

std::optional<std::string> TerminalKeys::read(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s > 0 ? static_cast<int>(timeout_s * 1000 + 0.5) : 0;
  const int n = ::poll(&p, 1, ms);
  if (n <= 0) return std::string();  // nothing yet, or a signal (the loop looks at the flag)
  char buf[64];
  const ssize_t got = ::read(fd_, buf, sizeof buf);
  if (got > 0) return std::string(buf, static_cast<std::size_t>(got));
  if (got < 0 && (errno == EINTR || errno == EAGAIN)) return std::string();
  return std::nullopt;  // end of input, or the terminal went away
}

TeleopResult run_teleop_loop(ArmContext& ctx, KeySource& keys) {
  ArmLink& link = ctx.link;
  KeyDecoder decoder;
  TeleopMapper mapper;
  TeleopResult result;
  ArmStatus status = link.status();
  std::string message = "ready";
  bool dirty = true;
  const bool terminal = ctx.io.terminal;
  const auto line_text = [&]() {
    return "x y z " + triple(status.p_mm) + " mm  target " + triple(status.target_p_mm) +
           " mm  step " + num(mapper.step_mm()) + " mm  " + status.state + "  grip " + status.grip +
           (status.fault != "none" ? "  fault " + status.fault : "") + "  | " + message;
  };
  std::string last_printed;
  const auto draw = [&]() {
    const std::string text = line_text();
    if (terminal) {
      ctx.out() << "\r" << text << "\x1b[K" << std::flush;
    } else if (message != last_printed) {
      ctx.out() << text << '\n' << std::flush;  // a log line per action, not per report
      last_printed = message;
    }
    dirty = false;
  };
  const auto say = [&](const std::string& text) {
    if (terminal) ctx.out() << "\r\x1b[K";
    ctx.out() << text << (terminal ? "\r\n" : "\n");
  };
  const int id = link.add_status_listener([&](const link::StatusFields& f) {
    status = ArmStatus::from(f);
    dirty = true;
  });
  struct Unlisten {
    ArmLink& link;
    int id;
    ~Unlisten() { link.remove_listener(id); }
  } unlisten{link, id};

  say("teleop on " + link.name() + ": " + teleop_help());
  draw();
  double last_query = link.now_s();
  bool quit = false;
  while (!quit && !ctx.interrupted()) {
    const std::optional<std::string> bytes = keys.read(0.0);
    if (!bytes) break;
    std::vector<Key> pressed = decoder.feed(*bytes);
    if (bytes->empty()) {
      const std::vector<Key> rest = decoder.flush();
      pressed.insert(pressed.end(), rest.begin(), rest.end());
    }
    for (const Key& key : pressed) {
      const TeleopCommand c = teleop_command(key);
      if (c.action == TeleopAction::Quit) {
        quit = true;
        break;
      }
      if (c.action == TeleopAction::Help) {
        say(teleop_help());
        dirty = true;
        continue;
      }
      const std::string line = mapper.apply(c);
      if (line.empty()) {
        if (c.action != TeleopAction::None) message = "step " + num(mapper.step_mm()) + " mm";
        dirty = true;
        continue;
      }
      const link::Response r = link.request(line);
      ++result.commands;
      if (r.ok) {
        message = line + ": ok";
      } else {
        ++result.refused;
        message = line + ": " + r.line;
      }
      dirty = true;
    }
    if (link.now_s() - last_query >= k_refresh_s) {
      link.realtime('?');
      last_query = link.now_s();
    }
    link.pump(k_turn_s);
    if (dirty) draw();
  }
  // Leave point mode: the arm stops on its target and goes idle.
  link.request("stop");
  result.last = link.status();
  const double end = link.now_s() + link.options().timeout_s;
  while ((result.last.state == "holding" || result.last.state == "moving") && link.now_s() < end) {
    link.wait_for(0.05, nullptr);
    result.last = link.status();
  }
  status = result.last;
  message = ctx.interrupted() ? "interrupted" : "quit";
  draw();
  if (terminal) ctx.out() << "\r\n" << std::flush;
  return result;
}

namespace {

struct TeleopState {
  ArmCommonOptions opt;
};

Output run_teleop(ArmContext& ctx) {
  std::unique_ptr<TerminalKeys> terminal;
  KeySource* keys = ctx.io.keys;
  if (keys == nullptr) {
    terminal = std::make_unique<TerminalKeys>(STDIN_FILENO);
    keys = terminal.get();
  }
  const bool was_real_time = ctx.link.real_time();
  // A person drives it: the simulated arm runs on the wall clock (scripted keys: as fast as
  // it computes).
  if (terminal) ctx.link.set_real_time(true);
  const TeleopResult r = run_teleop_loop(ctx, *keys);
  ctx.link.set_real_time(was_real_time);
  terminal.reset();
  Output out;
  out.json = arm_json_header("tendril.arm_teleop/1", ctx.link);
  out.json["commands"] = r.commands;
  out.json["refused"] = r.refused;
  out.json["status"] = status_json(r.last);
  Text t;
  t.field("result", "teleop ended: " + std::to_string(r.commands) + " commands sent, " +
                        std::to_string(r.refused) + " refused");
  add_status_text(t, r.last);
  out.text = t.str();
  return out;
}

}  // namespace

ArmCommand add_arm_teleop_command(CLI::App& app) {
  auto st = std::make_shared<TeleopState>();
  CLI::App* cmd = app.add_subcommand(
      "teleop",
      "Keyboard point mode: keys step the endpoint along x, y, z (1/5/20 mm), o/c gripper, "
      "space stop, q quit");
  add_port_options(*cmd, st->opt);
  return ArmCommand{cmd, std::shared_ptr<ArmCommonOptions>(st, &st->opt),
                    [](ArmContext& ctx) { return run_teleop(ctx); }};
}

}  // namespace tendril::cli
