// Instantiates the joint controller in float for the ATmega2560: three axis PIDs with the
// bridge mapping as the worm arm's firmware would run them, the rail schedule, and the paper's
// baseline. Inputs and results go through volatile storage so that nothing is folded away.
#include "tendril/control/gain_schedule.hpp"
#include "tendril/control/paper_pid.hpp"
#include "tendril/control/worm_drive_output.hpp"

using namespace tendril;
using namespace tendril::control;

volatile float g_in = 0.1f;
volatile i32 g_counts = 100;
volatile u16 g_duty;
volatile float g_sink;

int main() {
  const worm3dof::Model<float> m = worm3dof::default_model<float>();
  const HBridgeParams<float> hb = l298n_worm_arm_params<float>();
  const PidGains<float> g =
      with_bridge_limits(PidGains<float>{200.0f, 200.0f, 6.0f, 0.002f, 0.0f, 0.0f, 0.0f, 10.0f,
                                         worm_velocity_feedforward_v_s_per_rad(m), false},
                         hb);
  Pid<float> pid[3] = {Pid<float>(g), Pid<float>(g), Pid<float>(g)};
  const worm3dof::Joints<float> q = worm3dof::complete(m, g_in, 1.6f, -1.5f);
  const Vec3<float> target = worm_axis_targets(q);
  const Vec3<float> rate = worm_axis_rate_targets(q);
  const i32 counts[3] = {g_counts, -g_counts, 3 * g_counts};
  const Vec3<float> y = worm_axis_measurements(m, counts);
  Vec3<float> volts{};
  for (usize i = 0; i < 3; ++i) volts[i] = pid[i].step(target[i], y[i], 0.01f, rate[i]);
  const HBridgeParams<float> bridges[3] = {hb, hb, hb};
  const WormBridgeCommands c = worm_bridge_commands(bridges, volts);

  ScheduledPid<float, 3> rail(lingxtend_rail_schedule<float>(), g_in);
  PaperPid<float> paper(200.0f, 0.0f, 6.0f);
  pid[1].set_gains(paper_pd_gains(200.0f, 6.0f, max_motor_voltage(hb)));
  pid[1].set_manual(3.0f);
  pid[1].set_automatic();
  pid[2].reset(0.1f, 2.0f);

  g_duty = static_cast<u16>(c.channel[0].command.duty + c.channel[2].command.duty);
  g_sink = rail.step(g_in, 0.2f, g_in, 1.0f / 60.0f) + paper.step(0.2f, g_in, 0.01f) +
           pid[1].step(0.0f, g_in, 0.01f) + pid[2].step(0.0f, g_in, 0.01f) +
           motor_voltage(hb, c.channel[1].command) + static_cast<float>(status_code(c.status)) +
           static_cast<float>(rail.segment());
  return 0;
}
