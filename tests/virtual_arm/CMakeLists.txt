# The virtual arm end to end: the line protocol, the controller and the plant together.
tendril_add_test(virtual_arm_test
  SOURCES virtual_arm_test.cpp virtual_arm_state_test.cpp virtual_arm_monitor_test.cpp
  LIBS tendril::virtual_arm)
