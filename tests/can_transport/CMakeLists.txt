# Tests of the host's CAN transports (host/include/tendril/can): the SLCAN codec, the SLCAN bus
# on a pseudo-terminal with a scripted adapter, SocketCAN's refusals, and the bus factory.
# The rapidcheck properties run with a fixed seed (RC_PARAMS).
find_package(Threads REQUIRED)

add_executable(can_transport_test slcan_codec_test.cpp slcan_bus_test.cpp socketcan_bus_test.cpp
               open_bus_test.cpp)
target_link_libraries(can_transport_test PRIVATE tendril::core tendril::host tendril_test_main
                      rapidcheck rapidcheck_gtest Threads::Threads)
gtest_discover_tests(can_transport_test DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "RC_PARAMS=seed=20240611")
