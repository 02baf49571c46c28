// FakeDevice: a scripted controller for the link tests (see fake_device.hpp).
#include "fake_device.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tendril/link/line_format.hpp"

namespace tendril::link::test {

namespace {

const char* const k_status_marker = "<status>";

}  // namespace

std::size_t FakeDevice::feed(const char* bytes, std::size_t n, u64) {
  for (std::size_t i = 0; i < n; ++i) {
    const char c = bytes[i];
    if (c == '?') {
      status_line();
    } else if (c == 0x18) {
      say("event alarm 501 emergency_stop: stopped by the real-time byte 0x18");
    } else if (c == '!') {
      ++holds;
    } else if (c == '~') {
      ++resumes;
    } else if (c == '\n' || c == '\r') {
      if (!input_.empty()) {
        requests_.push_back(input_);
        ++lines;
      }
      input_.clear();
    } else if (input_.size() < 200) {
      input_ += c;
    }
  }
  return n;
}

void FakeDevice::tick(u64 now_us) {
  now_us_ = now_us;
  while (!scheduled_.empty() && scheduled_.front().tick <= tick_) {
    const Scheduled item = std::move(scheduled_.front());
    scheduled_.pop_front();
    if (item.text == k_status_marker) {
      status_line();
    } else if (item.raw) {
      output_ += item.text;
    } else {
      say(item.text);
    }
  }
  if (busy_ && tick_ >= busy_until_) busy_ = false;
  while (!busy_ && !requests_.empty()) {
    const std::string line = std::move(requests_.front());
    requests_.pop_front();
    start(line);
  }
  if (report_every_ != 0 && tick_ % report_every_ == 0) status_line();
  ++tick_;
}

std::size_t FakeDevice::drain(char* out, std::size_t cap) {
  const std::size_t n = std::min(cap, output_.size());
  std::memcpy(out, output_.data(), n);
  output_.erase(0, n);
  return n;
}

void FakeDevice::connection_changed(bool connected, u64) {
  input_.clear();
  if (connected) {
    ++connects;
    return;
  }
  ++disconnects;
  requests_.clear();
  scheduled_.clear();
  busy_ = false;
  report_every_ = 0;
}

void FakeDevice::later(u64 ticks_from_now, std::string text, bool raw) {
  const u64 due = tick_ + ticks_from_now;
  auto it = scheduled_.begin();
  while (it != scheduled_.end() && it->tick <= due) ++it;
  scheduled_.insert(it, Scheduled{due, std::move(text), raw});
}

void FakeDevice::say(const std::string& text, const char* end) {
  output_ += summing_ ? with_checksum(text) : text;
  output_ += end;
}

void FakeDevice::status_line() {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "status state=idle cal=1 q=0.00,90.00,-90.00 p=475.00,0.00,600.00 fault=none "
                "queue=0 t=%.3f n=%llu",
                static_cast<double>(now_us_) * 1e-6,
                static_cast<unsigned long long>(++status_count_));
  say(buf);
}

void FakeDevice::start(const std::string& raw) {
  std::string line = raw;
  const std::size_t star = line.rfind('*');
  if (star != std::string::npos && star + 3 == line.size()) {
    const std::string text = line.substr(0, star);
    const std::string expected = with_checksum(text).substr(star + 1);
    std::string got = line.substr(star + 1);
    for (char& c : got) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (got != expected) {
      summing_ = false;
      say("error 401 bad_checksum: line says " + got + ", text gives " + expected);
      return;
    }
    line = text;
    summing_ = true;
  } else {
    summing_ = false;
  }
  const std::string word(first_word(line));
  const std::string args(after_first_word(line));
  const auto busy_for = [&](u64 ticks) {
    busy_ = true;
    busy_until_ = tick_ + ticks;
  };
  if (word == "ping") {
    say("ok");
  } else if (word == "bad") {
    say("error 201 joint_limit: J3 -33.70 deg outside [-145.00, -35.00] deg");
  } else if (word == "params") {
    say("param a=1 unit=mm", "\r\n");
    say("param b=2.5 unit=deg");
    say("param c=-3 unit=", "\r\n");
    say("ok", "\r\n");
  } else if (word == "echo") {
    say("info raw=" + raw);
    say("ok");
  } else if (word == "go") {
    say("ok");
    later(20, "event motion_complete");
  } else if (word == "alarm") {
    say("ok");
    later(5, "event alarm 512 following_error: J2 lags 5.00 deg (limit 2.00 deg)");
  } else if (word == "report") {
    report_every_ = std::strtoull(args.c_str(), nullptr, 10);
    say("ok");
  } else if (word == "slow") {
    for (u64 i = 1; i <= 3; ++i) later(i, k_status_marker);
    later(4, "event note");
    later(5, "ok");
    busy_for(5);
  } else if (word == "split") {
    later(1, "o", true);
    later(3, "k", true);
    later(6, "\r\n", true);
    busy_for(6);
  } else if (word == "delay") {
    const u64 n = std::strtoull(args.c_str(), nullptr, 10);
    later(n, "ok");
    busy_for(n);
  } else if (word == "long") {
    say("info " + std::string(2000, 'x'));
    say("ok");
  } else if (word == "noise") {
    say("garbage 1 2 3");
    say("ok");
  } else if (word == "boot") {
    say("event boot fake 1.0");
  } else if (word == "mute") {
    // no reply
  } else {
    say("error 400 unknown_command: '" + word + "'");
  }
}

}  // namespace tendril::link::test
