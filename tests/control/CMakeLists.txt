tendril_add_test(control_test
                 SOURCES pid_test.cpp pid_closed_loop_test.cpp paper_pid_test.cpp
                         gain_schedule_test.cpp hbridge_test.cpp worm_drive_output_test.cpp)

# The controller's templates instantiated in float and linked for the ATmega2560 (every
# control header is also compiled alone by tests/avr/check_core_headers.sh).
if(TENDRIL_AVR_CHECK)
  find_program(AVR_GXX avr-g++ REQUIRED)
  find_program(AVR_SIZE avr-size REQUIRED)
  add_test(NAME avr.control_instantiates_and_links
           COMMAND ${CMAKE_COMMAND} -DAVR_GXX=${AVR_GXX} -DAVR_SIZE=${AVR_SIZE}
                   -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/control_on_avr.cpp
                   -DINCLUDE=${PROJECT_SOURCE_DIR}/core/include
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/control_on_avr.elf
                   -P ${PROJECT_SOURCE_DIR}/tests/avr/build_core_on_avr.cmake)
endif()
