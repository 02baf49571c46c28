# The Mega firmware on the simulated ATmega2560 (sim/hil): image size, power-up, the protocol
# scenario, watchdog, EEPROM and the measured cycle budget. Needs libsimavr and gcc-avr.
if(NOT TENDRIL_HIL_AVAILABLE)
  return()
endif()
tendril_add_test(firmware_hil_test
                 SOURCES firmware_image_test.cpp firmware_scenario_test.cpp
                         firmware_watchdog_test.cpp firmware_eeprom_test.cpp
                         firmware_timing_test.cpp firmware_texts_test.cpp
                 LIBS tendril::hil)

# tendril-hil on a pty with the tendril CLI as the host (real time, a few seconds).
add_test(NAME firmware.tendril_hil_pty
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tendril_hil_pty_test.sh $<TARGET_FILE:tendril-hil>
                 $<TARGET_FILE:tendril>)
set_tests_properties(firmware.tendril_hil_pty PROPERTIES TIMEOUT 60)
