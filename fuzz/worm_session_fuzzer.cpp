// libFuzzer target over the worm grammar's whole receive path: line reader, checksum, parser,
// formatter and session, with the test suite's fake controller (tests/protocol/fake_device.hpp)
// whose answers (every result code), reports and events the input's bytes choose, so that every
// reply and line format is exercised with ordinary, extreme and non-finite values. Both scalar
// types run each input; stream_check.hpp checks the invariants.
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
  test::FakeDevice<T> dev;
  fuzz::StreamCheck<T, test::FakeDevice<T>, WormGrammar<T>, fuzz::WormOracle> check(dev);
  u32 now = 0xfffff000u;  // wraps early
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t b = data[i];
    const std::uint8_t knob = data[(i * 7 + 3) % size];
    dev.reply = Reply<T>{status_from(knob), detail_from<T>(status_from(knob), knob, b)};
    dev.report.state = static_cast<State>(knob % 7);
    dev.report.fault = status_from(b);
    dev.report.fault_detail = detail_from<T>(dev.report.fault, b, knob);
    dev.report.calibrated = (knob & 1) != 0;
    dev.report.feed_hold = (b & 1) != 0;
    dev.report.queued = knob;
    dev.report.joints_deg[knob % 3] = value_from<T>(b);
    dev.report.target_mm[b % 3] = value_from<T>(knob);
    dev.report.time_s = value_from<T>(knob);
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
