# The worm-arm controller on a fake HAL driving a simple three-axis plant (fake_arm.hpp).
tendril_add_test(controller_test
                 SOURCES controller_state_test.cpp controller_motion_test.cpp
                         controller_monitor_test.cpp controller_params_test.cpp
                         drive_map_test.cpp)

# The controller instantiated in float with the NullHal, linked for the ATmega2560 (every
# controller header is also compiled alone by tests/avr/check_core_headers.sh).
tendril_add_avr_link_test(controller controller_on_avr.cpp)
