// A small controller double for the link tests, run by a DeviceServer on a real pty.
//
// It speaks the line protocol's shape without any arm behind it: one command at a time, in
// order (a command that answers late holds back the next ones, as the real controller's
// single input line does), checksums checked when present, real-time bytes taken out of the
// stream. After a request with a valid checksum its lines carry one too, as the controller's
// do. Commands:
//   ping            ok
//   bad             error 201 joint_limit: J3 -33.70 deg outside [-145.00, -35.00] deg
//   params          param lines (CR LF and LF endings), then ok
//   echo TEXT       info raw=<the line as received, checksum included>, then ok
//   go              ok, then event motion_complete 20 ticks later
//   alarm           ok, then event alarm 512 following_error: ... 5 ticks later
//   report N        ok; a status line every N ticks from now on (0: off; reset on hang-up)
//   slow            3 status lines, event note, then ok, one per tick
//   split           ok sent in three pieces on different ticks
//   delay N         ok after N ticks
//   long            an info line of 2000 characters, then ok
//   noise           a line with an unknown first word, then ok
//   boot            event boot (as if restarted) and no reply
//   mute            no reply, ever (nothing may follow it in a test)
// Anything else gets error 400 unknown_command. Real-time: '?' a status line, 0x18
// event alarm 501 emergency_stop, '!' and '~' are counted.
#pragma once

#include <atomic>
#include <deque>
#include <string>
#include <vector>

#include "tendril/link/device_server.hpp"

namespace tendril::link::test {

class FakeDevice : public Device {
 public:
  std::size_t feed(const char* bytes, std::size_t n, u64 now_us) override;
  void tick(u64 now_us) override;
  std::size_t drain(char* out, std::size_t cap) override;
  void connection_changed(bool connected, u64 now_us) override;

  // Read from the test thread while the server runs.
  std::atomic<int> connects{0};
  std::atomic<int> disconnects{0};
  std::atomic<int> holds{0};    // '!' received
  std::atomic<int> resumes{0};  // '~' received
  std::atomic<int> lines{0};    // request lines received

 private:
  struct Scheduled {
    u64 tick;
    std::string text;
    bool raw;  // bytes as they are, not a line
  };
  void start(const std::string& line);
  void later(u64 ticks_from_now, std::string text, bool raw = false);
  // Queues one line: with *HH while the last request had a checksum, then `end`.
  void say(const std::string& text, const char* end = "\n");
  void status_line();

  std::string input_;
  std::deque<std::string> requests_;
  std::deque<Scheduled> scheduled_;  // in tick order
  u64 busy_until_ = 0;               // the current command's reply is due then
  bool busy_ = false;
  u64 tick_ = 0;
  u64 now_us_ = 0;
  u64 report_every_ = 0;
  u64 status_count_ = 0;
  bool summing_ = false;  // the last request carried a valid checksum
  std::string output_;
};

}  // namespace tendril::link::test
