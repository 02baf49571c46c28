// Instantiates the worm-arm controller in float with the NullHal for the ATmega2560 and links
// it, as the firmware will: begin, the control cycle, every command, status, events and the
// parameter table. The controller lives in static storage so that its size shows in .bss.
// Inputs and results go through volatile storage so that nothing is folded away.
#include "tendril/controller/worm_controller.hpp"

using namespace tendril;

volatile u32 g_now = 0;
volatile u8 g_verb = 8;
volatile float g_arg = 400.0f;
volatile float g_sink;
volatile u8 g_byte = '!';

controller::NullHal g_hal;
controller::WormController<float, controller::NullHal> g_ctl(g_hal);

int main() {
  g_ctl.begin(g_now);
  protocol::Request<float> r{};
  r.verb = static_cast<protocol::Verb>(g_verb);
  r.argc = 3;
  r.arg[0] = g_arg;
  r.arg[1] = 0.0f;
  r.arg[2] = 600.0f;
  r.name[0] = 'l';
  for (u32 k = 0; k < 1000; ++k) {
    g_ctl.step(g_now + k * g_ctl.loop_period_us());
    if (k % 100 == 0) {
      const protocol::Reply<float> rep = g_ctl.handle(r, g_now + k);
      g_sink = static_cast<float>(status_code(rep.status)) + rep.detail.value;
      r.verb = static_cast<protocol::Verb>((static_cast<u8>(r.verb) + 1) % 18);
    }
    if (k % 250 == 0) g_ctl.realtime(static_cast<protocol::Realtime>(g_byte), g_now + k);
  }
  protocol::Event<float> e;
  while (g_ctl.poll_event(e)) g_sink = e.detail.value;
  const protocol::StatusReport<float> s = g_ctl.status();
  protocol::ParamInfo<float> info{};
  g_ctl.find_param("loop_hz", info);
  g_sink = s.position_mm[0] + s.time_s + g_ctl.param(3).value + info.value + g_ctl.loop_hz();
  return 0;
}
