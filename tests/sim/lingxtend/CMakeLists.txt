# Tests of the virtual LingXtend drives (sim/lingxtend).
tendril_add_test(sim_lingxtend_axis_test
  SOURCES servo_axis_test.cpp servo_repeatability_test.cpp
  LIBS tendril::sim_lingxtend)
tendril_add_test(sim_lingxtend_bus_test
  SOURCES drive_test.cpp simulated_bus_test.cpp
  LIBS tendril::sim_lingxtend)
tendril_add_test(sim_lingxtend_base_test
  SOURCES mobile_base_test.cpp
  LIBS tendril::sim_lingxtend)
# The host's servo-bus master against the virtual drives.
tendril_add_test(sim_lingxtend_master_test
  SOURCES master_on_sim_test.cpp
  LIBS tendril::sim_lingxtend tendril::host)
# The emulated SLCAN adapter on a pty, with can::SlcanBus as its client.
tendril_add_test(sim_lingxtend_slcan_test
  SOURCES slcan_adapter_test.cpp
  LIBS tendril::sim_lingxtend_slcan tendril::host)
