// libFuzzer target over the whole receive path: line reader, checksum, parser, formatter and
// session, with the test suite's fake controller (tests/protocol/fake_device.hpp).
//
// The input is the byte stream a host sends. Both scalar types run it. After every byte the
// target checks, and aborts on any breach:
//   - each line that ends (CR or LF) gets exactly one final reply (ok/error) unless it is empty
//     or blank once its real-time bytes are taken out; nothing else produces a final reply;
//   - the controller's handle() is called exactly for the lines the reference parser
//     (tests/protocol/reference_parser.hpp) accepts as a command for the controller, once, with
//     the same verb, selectors and numbers; never for anything else;
//   - each real-time byte other than '?' reaches realtime() once, and '?' writes one status line;
//   - the reply to an executed line is the controller's: ok exactly when it answered Ok;
//   - every written line is one line of printable ASCII ending in CR LF, no longer than the
//     line buffer, with a correct checksum when it carries one.
// AddressSanitizer and UndefinedBehaviorSanitizer catch any access outside a buffer.
// Build and run: ./run fuzz [SECONDS] (fuzz/run_fuzzer.cmake).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "fake_device.hpp"
#include "reference_parser.hpp"
#include "tendril/protocol/session.hpp"

namespace {

using namespace tendril;
using namespace tendril::protocol;

[[noreturn]] void fail(const char* what, const std::string& line) {
  std::fprintf(stderr, "invariant broken: %s\nline: '%s'\n", what, line.c_str());
  std::abort();
}

// A value for the fake controller's answers, from one input byte: ordinary, extreme, or not
// finite, so that every formatting path sees it.
template <typename T>
T value_from(std::uint8_t b) {
  switch (b % 8) {
    case 0:
      return std::numeric_limits<T>::quiet_NaN();
    case 1:
      return std::numeric_limits<T>::infinity();
    case 2:
      return -std::numeric_limits<T>::max();
    case 3:
      return std::numeric_limits<T>::denorm_min();
    default:
      return static_cast<T>(static_cast<int>(b) - 128) * T(7.25);
  }
}

void check_written(const test::LineSink& sink, std::size_t from, const std::string& line) {
  if (sink.framing_errors != 0) fail("a written line is not one line of printable ASCII", line);
  for (std::size_t i = from; i < sink.lines.size(); ++i) {
    const std::string& l = sink.lines[i];
    if (l.empty() || l.size() > k_max_out_line + 3) fail("written line empty or too long", l);
    const std::size_t star = l.rfind('*');
    if (star != std::string::npos && star + 3 == l.size()) {
      unsigned x = 0;
      for (std::size_t k = 0; k < star; ++k) x ^= static_cast<unsigned char>(l[k]);
      if (x != std::stoul(l.substr(star + 1), nullptr, 16)) fail("wrong checksum sent", l);
    }
  }
}

template <typename T>
void run(const std::uint8_t* data, std::size_t size) {
  test::FakeDevice<T> dev;
  test::LineSink sink;
  Session<T, test::FakeDevice<T>, test::LineSink> session(dev, sink);
  const Status answers[] = {
      Status::Ok,           Status::JointLimit,      Status::QueueFull,  Status::NotAllowed,
      Status::AlarmLatched, Status::InvalidArgument, Status::OutOfReach, Status::Ok};
  u32 now = 0xfffff000u;  // wraps early
  std::string pending;
  std::size_t realtime_expected = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t b = data[i];
    const std::uint8_t knob = data[(i * 7 + 3) % size];
    dev.reply = Reply<T>{answers[knob % 8], Detail<T>{static_cast<i8>(knob % 5), value_from<T>(b),
                                                      value_from<T>(knob)}};
    dev.report.state = static_cast<State>(knob % 7);
    dev.report.fault = answers[b % 8];
    dev.report.joints_deg[knob % 3] = value_from<T>(b);
    dev.report.time_s = value_from<T>(knob);
    if (i % 16 == 15) {  // pushed lines: never a reply
      const int before = sink.replies();
      const std::size_t first = sink.lines.size();
      if (knob % 3 == 0) {
        dev.events.push_back(
            Event<T>{static_cast<EventKind>(knob % 3), answers[b % 8],
                     Detail<T>{static_cast<i8>(b % 4), value_from<T>(knob), value_from<T>(b)}});
      }
      now += 1000u * knob;
      session.tick(now);
      if (sink.replies() != before) fail("tick() wrote a reply", pending);
      check_written(sink, first, pending);
    }
    const int replies = sink.replies();
    const std::size_t handled = dev.handled.size();
    const std::size_t lines = sink.lines.size();
    session.receive(b, now);
    if (is_realtime(b)) {
      if (b == '?') {
        if (sink.lines.size() != lines + 1 || sink.lines.back().rfind("status ", 0) != 0) {
          fail("'?' must write one status line", pending);
        }
      } else {
        ++realtime_expected;
      }
      if (dev.realtime_bytes.size() != realtime_expected) fail("realtime() calls", pending);
      if (sink.replies() != replies) fail("a real-time byte produced a reply", pending);
      continue;
    }
    if (b != '\r' && b != '\n') {
      pending += static_cast<char>(b);
      if (sink.replies() != replies) fail("a reply before the line ended", pending);
      if (dev.handled.size() != handled) fail("handle() before the line ended", pending);
      continue;
    }
    const std::string line = pending;
    pending.clear();
    check_written(sink, lines, line);
    const bool blank =
        line.size() <= k_max_line && line.find_first_not_of(" \t") == std::string::npos;
    if (sink.replies() != replies + (blank ? 0 : 1)) fail("not exactly one reply", line);
    const auto ref = test::reference_parse<T>(line);
    const bool device = !blank && ref && !test::answered_by_session(ref->verb);
    if (dev.handled.size() != handled + (device ? 1 : 0)) fail("handle() called wrongly", line);
    if (!device) continue;
    const Request<T>& q = dev.handled.back();
    if (q.verb != ref->verb || q.selector != ref->selector || q.direction != ref->direction ||
        q.argc != ref->args.size() || std::string(q.name) != ref->name) {
      fail("the request differs from the reference", line);
    }
    for (std::size_t k = 0; k < ref->args.size(); ++k) {
      if (!test::same_number(q.arg[k], ref->args[k])) fail("an argument differs", line);
    }
    std::string reply;
    for (std::size_t k = lines; k < sink.lines.size(); ++k) {
      if (test::LineSink::is_reply(sink.lines[k])) reply = sink.lines[k];
    }
    if ((reply.rfind("ok", 0) == 0) != (dev.reply.status == Status::Ok)) {
      fail("the final reply is not the controller's", line);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  run<double>(data, size);
  run<float>(data, size);
  return 0;
}
