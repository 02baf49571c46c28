# Tests of the CANopen codec (core/include/tendril/canopen): NMT, SDO, PDO, CiA 402, EMCY, the
# bring-up writes, drive units and bit times. Header-only core code, so no library but the core.
# The rapidcheck properties run with a fixed seed (RC_PARAMS), like every sweep here.
add_executable(canopen_codec_test
  cob_nmt_test.cpp sdo_test.cpp pdo_test.cpp cia402_test.cpp emcy_test.cpp units_test.cpp
  bit_time_test.cpp)
target_link_libraries(canopen_codec_test PRIVATE tendril::core tendril_test_main rapidcheck
                      rapidcheck_gtest)
gtest_discover_tests(canopen_codec_test DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 ENVIRONMENT "RC_PARAMS=seed=20240611")
