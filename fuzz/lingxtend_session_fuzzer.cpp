// libFuzzer target over the LingXtend grammar's receive path (lingxtend_grammar.hpp and the
// shared line reader, checksum, numbers and session), with the test suite's fake controller
// (tests/protocol/fake_device.hpp) speaking the LingXtend request and report. The input's bytes
// choose its answers (every result code, every axis number of a detail), whether and how long a
// reply is deferred (lines then held), reports and events, so that every LingXtend message is
// formatted with ordinary, extreme and non-finite values. Both scalar types run each input;
// stream_check.hpp checks the invariants.
#include <cstdint>

#include "number_mutator.hpp"
#include "stream_check.hpp"

namespace {

using namespace tendril;
using namespace tendril::protocol;
using fuzz::detail_from;
using fuzz::status_from;
using fuzz::value_from;

template <typename T>
void run(const std::uint8_t* data, std::size_t size) {
  using Device = test::FakeDevice<T, lx::Request<T>, lx::StatusReport<T>>;
  Device dev;
  dev.arm = "lingxtend";
  fuzz::StreamCheck<T, Device, lx::Grammar<T>, fuzz::LingxtendOracle> check(dev);
  u32 now = 0xfffff000u;  // wraps early
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t b = data[i];
    const std::uint8_t knob = data[(i * 7 + 3) % size];
    dev.reply = Reply<T>{status_from(knob), detail_from<T>(status_from(knob), knob, b)};
    dev.defer = (knob & 0x30) == 0x30;  // a reply a quarter of the time deferred, as `clear`'s
    dev.defer_polls = b % 5;            // ... for so many ticks
    lx::StatusReport<T>& r = dev.report;
    r.state = static_cast<State>(knob % 7);
    r.fault = status_from(b);
    r.fault_detail = detail_from<T>(r.fault, b, knob);
    r.calibrated = (knob & 1) != 0;
    r.holding_pose = (b & 1) != 0;
    r.joints[knob % 6] = value_from<T>(b);
    r.target_joints[b % 6] = value_from<T>(knob);
    r.position_mm[knob % 3] = value_from<T>(b);
    r.target_mm[b % 3] = value_from<T>(knob);
    r.base[(knob ^ b) % 3] = value_from<T>(b ^ knob);
    r.time_s = value_from<T>(knob);
    if (i % 16 == 15) {  // pushed lines: never a reply
      if (knob % 3 == 0) {
        const Status s = fuzz::event_status(b);
        dev.events.push_back(
            Event<T>{static_cast<EventKind>(b % 3), s, detail_from<T>(s, b, knob)});
      }
      now += 1000u * knob;
      check.tick(now);
    }
    check.receive(b, now);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const tendril::fuzz::CpuLimit limit(5);  // an input takes milliseconds
  run<double>(data, size);
  run<float>(data, size);
  return 0;
}
