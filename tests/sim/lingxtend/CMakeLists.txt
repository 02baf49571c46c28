# Tests of the virtual LingXtend drives (sim/lingxtend).
tendril_add_test(sim_lingxtend_axis_test
  SOURCES servo_axis_test.cpp servo_repeatability_test.cpp
  LIBS tendril::sim_lingxtend)
