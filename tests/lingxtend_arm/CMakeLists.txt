# The virtual LingXtend arm (sim/lingxtend_arm): controller, protocol, servo-bus master and the
# simulated drives together.
tendril_add_test(lingxtend_arm_test REAL_TIME
  SOURCES virtual_lingxtend_test.cpp
  LIBS tendril::sim_lingxtend_arm)
tendril_add_test(lingxtend_experiments_test
  SOURCES lingxtend_experiments_test.cpp
  LIBS tendril::lingxtend_experiments)
# The paper's A -> B tracking test on the virtual arm, the latency compensation on and off.
tendril_add_test(lingxtend_arm_tracking_test
  SOURCES lingxtend_tracking_test.cpp
  LIBS tendril::sim_lingxtend_arm tendril::lingxtend_experiments)
# Its fault paths through the protocol, the truth from the simulated drives.
tendril_add_test(lingxtend_safety_test
  SOURCES lingxtend_safety_test.cpp
  LIBS tendril::sim_lingxtend_arm)
