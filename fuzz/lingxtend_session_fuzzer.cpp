// libFuzzer target over the LingXtend grammar's receive path (lingxtend_grammar.hpp and the
// shared line reader, checksum, numbers and session), with the test suite's fake controller
// (tests/protocol/fake_device.hpp) speaking the LingXtend request and report. The input's bytes
// choose its answers (every result code, every axis number of a detail), reports and events, so
// that every LingXtend message is formatted with ordinary, extreme and non-finite values. Both
// scalar types run each input; stream_check.hpp checks the invariants.
#include <cstdint>

#include "stream_check.hpp"

namespace {

using namespace tendril;
using namespace tendril::protocol;

constexpr Status k_answers[] = {
    Status::Ok,           Status::InvalidArgument, Status::ConstraintViolated,
    Status::OutOfReach,   Status::JointLimit,      Status::Singular,
    Status::Infeasible,   Status::UnknownCommand,  Status::QueueFull,
    Status::NotAllowed,   Status::NotCalibrated,   Status::UnknownParameter,
    Status::AlarmLatched, Status::EmergencyStop,   Status::SoftLimit,
    Status::SpeedLimit,   Status::FollowingError,  Status::Stall,
    Status::Collision,    Status::LinkTimeout,     Status::ParamsCorrupt,
    Status::ParamsVersion, Status::EncoderImplausible, Status::LoopOverrun,
    Status::WatchdogReset, Status::ServoTimeout,   Status::ServoFault,
    Status::BusOverload,  Status::MalformedFrame,  Status::Ok,
    Status::Ok,           Status::Ok};
static_assert(sizeof(k_answers) / sizeof(k_answers[0]) == 32);

// An event's code. UnknownParameter is left out: no controller sends it as an event, and
// format_event does not handle it (fuzz/README.md, "Findings").
Status event_status(std::uint8_t b) {
  const Status s = k_answers[b % 32];
  return s == Status::UnknownParameter ? Status::LinkTimeout : s;
}

// A detail for code s: axis numbers -2..17 (none, every axis and acceleration, out of range).
// A ServoFault's value is an EMCY code, 0..0xffff: the formatter converts it to u16 and does
// not check its range yet (fuzz/README.md, "Findings").
template <typename T>
Detail<T> detail_from(Status s, std::uint8_t a, std::uint8_t b) {
  const T value = s == Status::ServoFault ? static_cast<T>(a * 257 + b) : fuzz::value_from<T>(b);
  return Detail<T>{static_cast<i8>(a % 20 - 2), value, fuzz::value_from<T>(a)};
}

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
    dev.reply = Reply<T>{k_answers[knob % 32], detail_from<T>(k_answers[knob % 32], knob, b)};
    lx::StatusReport<T>& r = dev.report;
    r.state = static_cast<State>(knob % 7);
    r.fault = k_answers[b % 32];
    r.fault_detail = detail_from<T>(r.fault, b, knob);
    r.calibrated = (knob & 1) != 0;
    r.holding_pose = (b & 1) != 0;
    r.joints[knob % 6] = fuzz::value_from<T>(b);
    r.target_joints[b % 6] = fuzz::value_from<T>(knob);
    r.position_mm[knob % 3] = fuzz::value_from<T>(b);
    r.target_mm[b % 3] = fuzz::value_from<T>(knob);
    r.base[(knob ^ b) % 3] = fuzz::value_from<T>(b ^ knob);
    r.time_s = fuzz::value_from<T>(knob);
    if (i % 16 == 15) {  // pushed lines: never a reply
      if (knob % 3 == 0) {
        const Status es = event_status(b);
        dev.events.push_back(Event<T>{static_cast<EventKind>(b % 3), es, detail_from<T>(es, b, knob)});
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
  run<double>(data, size);
  run<float>(data, size);
  return 0;
}
