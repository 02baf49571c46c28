tendril_add_test(control_test
                 SOURCES pid_test.cpp pid_closed_loop_test.cpp paper_pid_test.cpp
                         gain_schedule_test.cpp hbridge_test.cpp worm_drive_output_test.cpp)

# The controller's templates instantiated in float and linked for the ATmega2560 (every
# control header is also compiled alone by tests/avr/check_core_headers.sh).
tendril_add_avr_link_test(control control_on_avr.cpp)
