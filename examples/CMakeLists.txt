# Numbered examples: each is built and run as a test.
foreach(ex 01_forward_inverse 02_jacobian_statics)
  add_executable(example_${ex} ${ex}.cpp)
  target_link_libraries(example_${ex} PRIVATE tendril::core)
  if(TENDRIL_BUILD_TESTS)
    add_test(NAME example.${ex} COMMAND example_${ex})
  endif()
endforeach()

# The servo-bus master on the simulated LingXtend bus.
add_executable(example_03_servo_bus 03_servo_bus.cpp)
target_link_libraries(example_03_servo_bus PRIVATE tendril::host tendril::sim_lingxtend)
if(TENDRIL_BUILD_TESTS)
  add_test(NAME example.03_servo_bus COMMAND example_03_servo_bus)
endif()
