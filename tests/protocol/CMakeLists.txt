# Tests of the line protocol (core/include/tendril/protocol).
tendril_add_test(protocol_test
                 SOURCES number_test.cpp line_reader_test.cpp parser_test.cpp format_test.cpp
                         session_test.cpp status_name_test.cpp)

# The LingXtend grammar's parser and its error lines (the session with the LingXtend
# controller is tested in tests/controller/lingxtend_state_test.cpp).
tendril_add_test(lingxtend_protocol_test SOURCES lingxtend_parser_test.cpp)

# The session instantiated in float with a trivial device and linked for the ATmega2560 (every
# protocol header is also compiled alone by tests/avr/check_core_headers.sh).
tendril_add_avr_link_test(protocol protocol_on_avr.cpp)

# The libFuzzer targets over each grammar's session with a fake controller (fuzz/).
tendril_add_fuzz_test(protocol worm_session)
tendril_add_fuzz_test(protocol lingxtend_session)
