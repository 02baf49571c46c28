# Tests of the host's CAN side (host/include/tendril/can).

# The servo-bus master against scripted CiA 402 drives (fake_servo_bus.hpp): bring-up, the
# cycle, and every fault class.
tendril_add_test(servo_bus_master_test
  SOURCES fake_servo_bus.cpp servo_bus_bring_up_test.cpp servo_bus_cycle_test.cpp
          servo_bus_fault_test.cpp
  LIBS tendril::host)

# The servo-bus master on the simulated LingXtend bus and drives (sim/lingxtend).
tendril_add_test(servo_bus_sim_test
  SOURCES servo_bus_sim_test.cpp
  LIBS tendril::host tendril::sim_lingxtend)

# The master's cyclic path with operator new counted: nothing is allocated (an executable of its
# own, since it replaces the global operator new).
tendril_add_test(servo_bus_alloc_test
  SOURCES servo_bus_alloc_test.cpp
  LIBS tendril::host)
