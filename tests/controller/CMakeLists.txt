# The worm-arm controller on a fake HAL driving a simple three-axis plant (fake_arm.hpp).
tendril_add_test(controller_test
                 SOURCES controller_state_test.cpp controller_motion_test.cpp
                         controller_monitor_test.cpp controller_params_test.cpp)

# The controller instantiated in float with the NullHal, linked for the ATmega2560 (every
# controller header is also compiled alone by tests/avr/check_core_headers.sh).
if(TENDRIL_AVR_CHECK)
  find_program(AVR_GXX avr-g++ REQUIRED)
  find_program(AVR_SIZE avr-size REQUIRED)
  add_test(NAME avr.controller_instantiates_and_links
           COMMAND ${CMAKE_COMMAND} -DAVR_GXX=${AVR_GXX} -DAVR_SIZE=${AVR_SIZE}
                   -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/controller_on_avr.cpp
                   -DINCLUDE=${PROJECT_SOURCE_DIR}/core/include
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/controller_on_avr.elf
                   -P ${PROJECT_SOURCE_DIR}/tests/avr/build_core_on_avr.cmake)
endif()
