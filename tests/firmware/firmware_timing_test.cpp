// The cycle-time measurement on the simulated Mega, reported, and checked for what it must
// get right: every MCU cycle of every control period is attributed to exactly one stage, the
// periods follow the loop rate, the encoder interrupts are not held off (no long sections
// with interrupts disabled in the firmware), and the stack stays clear of the static data.
#include <gtest/gtest.h>

#include <iostream>
#include <numeric>

#include "hil_board.hpp"
#include "tendril/hil/cycle_budget.hpp"

namespace tendril {
namespace {

using test::HilBoard;
using test::seconds;

TEST(FirmwareTiming, EveryCycleOfAMoveIsAccountedFor) {
  hil::MegaArmOptions o;
  o.profile = true;
  HilBoard b(o);
  b.boot();
  b.calibrate_for_motion();
  b.client.request_ok("move 475 40 600 100", seconds(10));
  b.arm.monitor().clear();
  b.client.wait_event("motion_complete", seconds(10));
  const hil::CycleMonitor& m = b.arm.monitor();
  const auto& periods = m.period_lengths();
  ASSERT_GT(periods.size(), 50u);
  for (std::size_t k = 0; k < periods.size(); ++k) {
    u64 sum = 0;
    for (std::size_t i = 0; i < hil::k_stage_count; ++i) sum += m.stage_cycles()[i][k];
    // Each period is split among the stages to within one instruction at its ends.
    ASSERT_NEAR(static_cast<double>(sum), static_cast<double>(periods[k]), 8) << "period " << k;
  }
  const hil::Summary p = hil::summarize(periods);
  EXPECT_NEAR(static_cast<double>(p.median), 160000, 200) << "100 Hz: 160 000 cycles";
  const hil::Summary c = hil::summarize(m.cycle_times());
  EXPECT_GT(c.median, 10000u);
  EXPECT_LT(c.worst, 160000u) << "at 100 Hz the worst cycle fits its period";
  // Stages that every moving cycle runs.
  for (const hil::Stage s : {hil::Stage::Encoders, hil::Stage::Ik, hil::Stage::Target,
                             hil::Stage::Pwm, hil::Stage::Tick}) {
    EXPECT_GT(hil::summarize(m.stage_cycles()[static_cast<std::size_t>(s)]).median, 0u)
        << hil::stage_name(s);
  }
  const hil::Summary enc = hil::summarize(m.encoder_latencies());
  EXPECT_GT(enc.count, 20u) << "the motors turned";
  EXPECT_LT(enc.worst, 400u) << "an encoder edge waits at most for another short interrupt";
  EXPECT_LT(m.peak_stack() + b.arm.board().image().size().static_ram(), 8192u - 256u);
}

// At the paper's 100 Hz no control cycle of the stored shapes overruns its period, the cycles
// that plan a shape's timing after its approach and a square's sides included.
TEST(FirmwareTiming, AtThePapersRateEveryCycleOfTheStoredShapesFitsItsPeriod) {
  for (const char* command : {"run square", "run circle xy"}) {
    hil::BudgetOptions o;
    o.loop_hz = 100;
    o.command = command;
    o.profile = false;
    const hil::CycleBudget budget = hil::measure_cycle_budget(o);
    EXPECT_EQ(budget.outcome, "motion_complete") << command;
    EXPECT_GT(budget.cycle.count, 300u) << command;
    EXPECT_LT(budget.cycle.worst, 160000u) << command << ": the worst cycle fits its 10 ms";
    EXPECT_EQ(budget.overruns, 0u) << command;
  }
}

TEST(FirmwareTiming, BudgetReport) {
  hil::BudgetOptions o;
  o.loop_hz = 100;
  o.command = "move 475 40 600 100";
  const hil::CycleBudget budget = hil::measure_cycle_budget(o);
  std::cout << hil::format_budget(budget);
  EXPECT_EQ(budget.outcome, "motion_complete");
  EXPECT_GT(budget.cycle.count, 50u);
  EXPECT_GT(budget.command_pause, 0u) << "the move's check before it starts";
}

}  // namespace
}  // namespace tendril
