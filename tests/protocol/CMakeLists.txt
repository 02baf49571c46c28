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

# The libFuzzer target (fuzz/) built with clang and run briefly with a fixed seed; `./run fuzz
# SECONDS` runs it longer.
find_program(TENDRIL_CLANGXX NAMES clang++-14 clang++ REQUIRED)
add_test(NAME protocol.fuzz_session_briefly
         COMMAND ${CMAKE_COMMAND} -DCLANGXX=${TENDRIL_CLANGXX} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz -DSECONDS=15 -DSEED=1
                 -P ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.cmake)
set_tests_properties(protocol.fuzz_session_briefly PROPERTIES TIMEOUT 300)
