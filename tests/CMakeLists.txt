find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# tendril_add_test(<name> SOURCES ... [LIBS ...]): one GoogleTest executable, its tests listed
# in CTest one by one.
function(tendril_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE tendril::core GTest::gtest ${T_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(host)
add_subdirectory(apps)
add_subdirectory(oracle)
if(TENDRIL_AVR_CHECK)
  add_subdirectory(avr)
endif()
