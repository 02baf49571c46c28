// A scripted SLCAN adapter on the master side of a pseudo-terminal, for testing SlcanBus over a
// real tty: it reads the command lines the bus writes, answers each as its script says, and
// can inject received frames or garbage at any time.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tendril/link/pty.hpp"

namespace tendril::can::test {

class ScriptedAdapter {
 public:
  // The reply to one command line (without its CR); nullopt: stay silent.
  using Script = std::function<std::optional<std::string>(const std::string& line)>;

  // A Lawicel-like adapter: CR for C, S0..S8, Z0, O; "z" for t/r and "Z" for T/R frames;
  // "V1013" for V; "F00" for F; BELL for anything else.
  static std::optional<std::string> lawicel(const std::string& line) {
    if (line == "C" || line == "O" || line == "Z0") return std::string("\r");
    if (line.size() == 2 && line[0] == 'S' && line[1] >= '0' && line[1] <= '8')
      return std::string("\r");
    if (!line.empty() && (line[0] == 't' || line[0] == 'r')) return std::string("z\r");
    if (!line.empty() && (line[0] == 'T' || line[0] == 'R')) return std::string("Z\r");
    if (line == "V") return std::string("V1013\r");
    if (line == "F") return std::string("F00\r");
    return std::string("\a");
  }

  explicit ScriptedAdapter(Script script = lawicel) : script_(std::move(script)) {
    thread_ = std::thread([this] { run(); });
  }
  ~ScriptedAdapter() { stop(); }
  ScriptedAdapter(const ScriptedAdapter&) = delete;
  ScriptedAdapter& operator=(const ScriptedAdapter&) = delete;

  // The path a bus opens (the pty's slave).
  std::string path() const { return pty_.slave_path(); }

  // Writes `bytes` to the bus as if received from CAN (frame lines, garbage).
  void inject(const std::string& bytes) {
    std::lock_guard<std::mutex> lock(write_mutex_);
    pty_.write(bytes);
  }

  // The command lines received so far (without CR).
  std::vector<std::string> lines() const {
    std::lock_guard<std::mutex> lock(lines_mutex_);
    return lines_;
  }

  // Waits (generously) until at least `n` lines have come; returns them.
  std::vector<std::string> wait_for_lines(std::size_t n) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(lines_mutex_);
        if (lines_.size() >= n) return lines_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return lines();
  }

  // Stops answering; the pty stays open.
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run() {
    std::string partial;
    char buf[256];
    while (!stop_) {
      const std::size_t n = pty_.read(buf, sizeof buf, std::chrono::milliseconds(5));
      // A pty without a client answers reads at once: do not spin while the bus is not there.
      if (n == 0 && !pty_.connected()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      for (std::size_t i = 0; i < n; ++i) {
        if (buf[i] != '\r') {
          partial += buf[i];
          continue;
        }
        {
          std::lock_guard<std::mutex> lock(lines_mutex_);
          lines_.push_back(partial);
        }
        if (const std::optional<std::string> reply = script_(partial)) inject(*reply);
        partial.clear();
      }
    }
  }

  link::Pty pty_;
  Script script_;
  std::atomic<bool> stop_{false};
  mutable std::mutex lines_mutex_;
  std::mutex write_mutex_;
  std::vector<std::string> lines_;
  std::thread thread_;
};

}  // namespace tendril::can::test
