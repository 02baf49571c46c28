# The worm-arm controller on a fake HAL driving a simple three-axis plant (fake_arm.hpp,
# worm_fake_hal.hpp).
tendril_add_test(controller_test
                 SOURCES controller_state_test.cpp controller_motion_test.cpp
                         controller_monitor_test.cpp controller_params_test.cpp
                         param_names_test.cpp drive_map_test.cpp
                         controller_check_cycles_test.cpp)

# The controller instantiated in float with the NullHal, linked for the ATmega2560 (every
# controller header is also compiled alone by tests/avr/check_core_headers.sh).
tendril_add_avr_link_test(controller controller_on_avr.cpp)

# The LingXtend controller on six fake first-order servos (lingxtend_fake_servos.hpp) behind its
# protocol session (lingxtend_rig.hpp).
tendril_add_test(lingxtend_controller_test
                 SOURCES lingxtend_state_test.cpp lingxtend_motion_test.cpp
                         lingxtend_tracking_test.cpp)

# The LingXtend controller and session in float with the NullServoHal, linked for the ATmega2560.
tendril_add_avr_link_test(lingxtend_controller lingxtend_on_avr.cpp)

# The libFuzzer targets over each controller behind its session, on these fakes (fuzz/).
tendril_add_fuzz_test(controller worm_controller)
tendril_add_fuzz_test(controller lingxtend_controller)
