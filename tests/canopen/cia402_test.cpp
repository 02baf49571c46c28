// CiA 402 statusword decoding, controlwords and the step toward a target state: statuswords as
// real drives report them (with warning, remote, target reached and manufacturer bits set),
// every one of the 65536 statuswords against the table of CiA 402, and a small drive model
// walked from each state to Operation enabled and back.
#include <gtest/gtest.h>

#include "tendril/canopen/cia402.hpp"

namespace tendril::canopen::cia402 {
namespace {

TEST(Cia402Statusword, WordsDrivesReport) {
  EXPECT_EQ(decode_state(0x0637), State::OperationEnabled);  // remote, target reached, voltage
  EXPECT_EQ(decode_state(0x1637), State::OperationEnabled);  // + bit 12, CSP: following
  EXPECT_EQ(decode_state(0x0250), State::SwitchOnDisabled);
  EXPECT_EQ(decode_state(0x0270), State::SwitchOnDisabled);  // quick stop bit is "don't care"
  EXPECT_EQ(decode_state(0x0231), State::ReadyToSwitchOn);
  EXPECT_EQ(decode_state(0x0233), State::SwitchedOn);
  EXPECT_EQ(decode_state(0x0217), State::QuickStopActive);
  EXPECT_EQ(decode_state(0x0218), State::Fault);
  EXPECT_EQ(decode_state(0x0208), State::Fault);
  EXPECT_EQ(decode_state(0x0238), State::Fault);
  EXPECT_EQ(decode_state(0x021F), State::FaultReactionActive);
  EXPECT_EQ(decode_state(0x0200), State::NotReadyToSwitchOn);
  EXPECT_EQ(decode_state(0x0020), State::NotReadyToSwitchOn);
  EXPECT_EQ(decode_state(0x06B7), State::OperationEnabled);  // with the warning bit
  EXPECT_TRUE(has_fault(0x0218));
  EXPECT_FALSE(has_fault(0x0637));
}

TEST(Cia402Statusword, ImpossiblePatternsAreUnknown) {
  EXPECT_EQ(decode_state(0x0001), State::Unknown);  // ready without quick-stop bit
  EXPECT_EQ(decode_state(0x0041), State::Unknown);  // switch on disabled and ready
  EXPECT_EQ(decode_state(0x0048), State::Unknown);  // switch on disabled and fault
  EXPECT_EQ(decode_state(0x0004), State::Unknown);  // enabled without switched on
  EXPECT_EQ(decode_state(statusword_of(State::Unknown)), State::Unknown);
}

// CiA 402 table 31, as written there: the state of each bit pattern of bits 0..3, 5, 6.
State table31(u16 sw) {
  const bool rtso = sw & 0x01, so = sw & 0x02, oe = sw & 0x04, f = sw & 0x08, qs = sw & 0x20,
             sod = sw & 0x40;
  if (!rtso && !so && !oe && !f && !sod) return State::NotReadyToSwitchOn;
  if (!rtso && !so && !oe && !f && sod) return State::SwitchOnDisabled;
  if (rtso && !so && !oe && !f && qs && !sod) return State::ReadyToSwitchOn;
  if (rtso && so && !oe && !f && qs && !sod) return State::SwitchedOn;
  if (rtso && so && oe && !f && qs && !sod) return State::OperationEnabled;
  if (rtso && so && oe && !f && !qs && !sod) return State::QuickStopActive;
  if (rtso && so && oe && f && !sod) return State::FaultReactionActive;
  if (!rtso && !so && !oe && f && !sod) return State::Fault;
  return State::Unknown;
}

TEST(Cia402Statusword, EveryWordDecodesAsTable31Says) {
  for (u32 sw = 0; sw <= 0xFFFF; ++sw)
    ASSERT_EQ(decode_state(static_cast<u16>(sw)), table31(static_cast<u16>(sw))) << std::hex << sw;
}

TEST(Cia402Statusword, StatuswordOfEachStateDecodesBackToIt) {
  const State all[] = {State::NotReadyToSwitchOn,  State::SwitchOnDisabled, State::ReadyToSwitchOn,
                       State::SwitchedOn,          State::OperationEnabled, State::QuickStopActive,
                       State::FaultReactionActive, State::Fault};
  for (State s : all) {
    EXPECT_EQ(decode_state(statusword_of(s)), s) << state_name(s);
    EXPECT_EQ(has_fault(statusword_of(s)), s == State::Fault || s == State::FaultReactionActive);
  }
  EXPECT_STREQ(state_name(State::OperationEnabled), "operation enabled");
  EXPECT_STREQ(state_name(State::SwitchOnDisabled), "switch on disabled");
}

TEST(Cia402Controlword, CommandsHaveTheBitsOfTable30) {
  EXPECT_EQ(controlword(Command::Shutdown), 0x0006);
  EXPECT_EQ(controlword(Command::SwitchOn), 0x0007);
  EXPECT_EQ(controlword(Command::EnableOperation), 0x000F);
  EXPECT_EQ(controlword(Command::DisableVoltage), 0x0000);
  EXPECT_EQ(controlword(Command::QuickStop), 0x0002);
  EXPECT_EQ(controlword(Command::FaultReset), 0x0080);
  EXPECT_EQ(controlword(k_disable_operation), 0x0007);
  EXPECT_EQ(controlword(Command::EnableOperation),
            k_cw_switch_on | k_cw_enable_voltage | k_cw_quick_stop | k_cw_enable_operation);
}

// A CiA 402 drive's state machine (figure 26 and table 30 of CiA 402-2) with quick stop option
// code 2: what the drive does with a controlword in each state. Fault reset acts on the rising
// edge of bit 7; a finished quick-stop ramp falls to Switch on disabled.
struct DriveModel {
  State s;
  u16 last_cw = 0;
  bool ramp_done = false;

  void apply(u16 cw) {
    const bool rising_reset = (cw & 0x80) && !(last_cw & 0x80);
    last_cw = cw;
    const bool shutdown = (cw & 0x87) == 0x06, switch_on = (cw & 0x8F) == 0x07,
               enable = (cw & 0x8F) == 0x0F, disable_voltage = (cw & 0x82) == 0x00,
               quick_stop = (cw & 0x86) == 0x02;
    switch (s) {
      case State::SwitchOnDisabled:
        if (shutdown) s = State::ReadyToSwitchOn;
        break;
      case State::ReadyToSwitchOn:
        if (switch_on || enable) s = State::SwitchedOn;  // 3 (enable: 3 then 4 in one step)
        else if (disable_voltage || quick_stop) s = State::SwitchOnDisabled;  // 7
        break;
      case State::SwitchedOn:
        if (enable) s = State::OperationEnabled;  // 4
        else if (shutdown) s = State::ReadyToSwitchOn;  // 6
        else if (disable_voltage || quick_stop) s = State::SwitchOnDisabled;  // 10
        break;
      case State::OperationEnabled:
        if (switch_on) s = State::SwitchedOn;  // 5
        else if (shutdown) s = State::ReadyToSwitchOn;  // 8
        else if (disable_voltage) s = State::SwitchOnDisabled;  // 9
        else if (quick_stop) s = State::QuickStopActive;  // 11
        break;
      case State::QuickStopActive:
        if (disable_voltage) s = State::SwitchOnDisabled;  // 12: power cut, ramp aborted
        else if (ramp_done) s = State::SwitchOnDisabled;   // 12 after the ramp (option 2)
        break;
      case State::Fault:
        if (rising_reset) s = State::SwitchOnDisabled;  // 15
        break;
      default:
        break;
    }
  }
};

TEST(Cia402Sequence, FromEveryStateTheStepsReachOperationEnabled) {
  const State starts[] = {State::SwitchOnDisabled, State::ReadyToSwitchOn, State::SwitchedOn,
                          State::OperationEnabled, State::QuickStopActive, State::Fault};
  for (State start : starts) {
    DriveModel d{start};
    d.last_cw = 0x0000;  // the master sent a controlword with bit 7 clear before
    for (int step = 0; step < 10; ++step) {
      if (step == 3) d.ramp_done = true;  // a quick stop's ramp ends after a few cycles
      d.apply(controlword(next_toward_enabled(d.s)));
    }
    EXPECT_EQ(d.s, State::OperationEnabled) << "from " << state_name(start);
    // And it stays there.
    d.apply(controlword(next_toward_enabled(d.s)));
    EXPECT_EQ(d.s, State::OperationEnabled);
  }
}

TEST(Cia402Sequence, AQuickStopIsNeverCutShortByTheSequence) {
  // Whatever the master wants next, a drive ramping down stays in Quick stop active until its
  // ramp is done: neither step sends "disable voltage" (which would cut the power stage).
  for (auto next : {next_toward_enabled, next_toward_switched_on}) {
    DriveModel d{State::QuickStopActive};
    for (int step = 0; step < 5; ++step) {
      d.apply(controlword(next(d.s)));
      EXPECT_EQ(d.s, State::QuickStopActive);
    }
    d.ramp_done = true;
    d.apply(controlword(next(d.s)));
    EXPECT_EQ(d.s, State::SwitchOnDisabled);
  }
}

TEST(Cia402Sequence, OutputsOffGoesToSwitchedOnAndLeavesAFaultAlone) {
  const State starts[] = {State::SwitchOnDisabled, State::ReadyToSwitchOn, State::SwitchedOn,
                          State::OperationEnabled};
  for (State start : starts) {
    DriveModel d{start};
    for (int step = 0; step < 5; ++step) d.apply(controlword(next_toward_switched_on(d.s)));
    EXPECT_EQ(d.s, State::SwitchedOn) << "from " << state_name(start);
  }
  DriveModel f{State::Fault};
  for (int step = 0; step < 5; ++step) f.apply(controlword(next_toward_switched_on(f.s)));
  EXPECT_EQ(f.s, State::Fault);
}

TEST(Cia402Modes, CyclicModesAndCodes) {
  EXPECT_EQ(static_cast<i8>(Mode::CyclicSyncPosition), 8);
  EXPECT_EQ(static_cast<i8>(Mode::CyclicSyncVelocity), 9);
  EXPECT_EQ(static_cast<i8>(Mode::CyclicSyncTorque), 10);
  EXPECT_TRUE(is_cyclic_mode(8));
  EXPECT_TRUE(is_cyclic_mode(10));
  EXPECT_FALSE(is_cyclic_mode(1));
  EXPECT_FALSE(is_cyclic_mode(-1));
  EXPECT_EQ(k_quick_stop_option, 2);
}

}  // namespace
}  // namespace tendril::canopen::cia402
