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
