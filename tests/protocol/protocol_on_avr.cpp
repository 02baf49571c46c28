// Instantiates the line protocol in float for the ATmega2560: a Session with a trivial device
// and sink, fed bytes and ticked, so that every template the firmware uses is compiled and
// linked (and its flash and RAM reported). Inputs and outputs go through volatile storage so
// that nothing is folded away.
#include "tendril/protocol/session.hpp"

using namespace tendril;
using namespace tendril::protocol;

volatile u8 g_byte = 'm';
volatile u32 g_now = 0;
volatile char g_out;
volatile float g_value = 1.5f;

namespace {

struct Device {
  Reply<float> handle(const Request<float>& r, u32) {
    g_value = r.arg[0];
    return Reply<float>{r.verb == Verb::Move ? Status::JointLimit : Status::Ok,
                        Detail<float>{3, g_value, -35.0f}};
  }
  void realtime(Realtime b, u32) { g_out = static_cast<char>(b); }
  StatusReport<float> status() const {
    StatusReport<float> s{};
    s.state = State::Idle;
    s.joints_deg[0] = g_value;
    s.time_s = 1.25f;
    return s;
  }
  bool poll_event(Event<float>& e) {
    if (g_byte != 'e') return false;
    e = Event<float>{EventKind::AlarmRaised, Status::SoftLimit, Detail<float>{2, g_value, 1.0f}};
    return true;
  }
  usize param_count() const { return 1; }
  ParamInfo<float> param(usize) const { return ParamInfo<float>{"kp", "V/deg", g_value, 0, 500}; }
  bool find_param(const char* name, ParamInfo<float>& out) const {
    out = param(0);
    return name[0] == 'k';
  }
  const char* arm_name() const { return "worm3dof"; }
  const char* version() const { return "0.1.0"; }
  float loop_hz() const { return 100.0f; }
};

struct Sink {
  void write(const char* s, usize n) {
    for (usize i = 0; i < n; ++i) g_out = s[i];
  }
};

}  // namespace

int main() {
  Device device;
  Sink sink;
  Session<float, Device, Sink> session(device, sink);
  for (int i = 0; i < 200; ++i) {
    session.receive(g_byte, g_now);
    session.tick(g_now);
  }
  float x = 0;
  char text[16];
  g_out = static_cast<char>(parse_number("1.5e3", x) ? text[format_fixed(x, 2, text, 16) - 1] : 0);
  return 0;
}
