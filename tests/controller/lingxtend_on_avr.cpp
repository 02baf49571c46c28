// Instantiates the LingXtend controller and its protocol session in float with the
// NullServoHal and links them for the ATmega2560. The arm runs on a PC; this keeps the
// controller core code: C++14, no standard library, no heap, no exceptions, no RTTI. Inputs and
// results go through volatile storage so that nothing is folded away.
#include "tendril/controller/lingxtend_controller.hpp"
#include "tendril/protocol/lingxtend_grammar.hpp"
#include "tendril/protocol/session.hpp"

using namespace tendril;

volatile u32 g_now = 0;
volatile u8 g_byte = 'm';
volatile float g_sink;

struct Sink {
  void write(const char* s, usize n) { g_sink = static_cast<float>(s[0]) + static_cast<float>(n); }
};

using Hal = controller::NullServoHal<float>;
using Ctl = controller::LingxtendController<float, Hal>;

Hal g_hal;
Ctl g_ctl(g_hal);
Sink g_out;
protocol::Session<float, Ctl, Sink, protocol::lx::Grammar<float>> g_session(g_ctl, g_out);

int main() {
  g_ctl.begin(g_now);
  const char* lines[] = {"calibrate\n",
                         "joints 300 800 0 90 0 0\n",
                         "move 400 200 380 linear10\n",
                         "rotate 20\n",
                         "duck 900 200 300 350 700 800\n",
                         "hold\n",
                         "base 10 0 1\n",
                         "stop\n",
                         "clear\n",
                         "status\n",
                         "params\n"};
  for (u32 k = 0; k < 2000; ++k) {
    g_ctl.step(g_now + k * g_ctl.loop_period_us());
    if (k % 150 == 0) {
      for (const char* p = lines[(k / 150) % 11]; *p != '\0'; ++p) {
        g_session.receive(static_cast<u8>(*p + (g_byte == 'm' ? 0 : 1)), g_now + k);
      }
    }
    g_session.tick(g_now + k * g_ctl.loop_period_us());
  }
  protocol::Event<float> e;
  while (g_ctl.poll_event(e)) g_sink = e.detail.value;
  g_sink = g_ctl.status().position_mm[0] + g_ctl.loop_hz();
  return 0;
}
