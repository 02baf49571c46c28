find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# tendril_add_test(<name> SOURCES ... [LIBS ...]): one GoogleTest executable, its tests listed
# in CTest one by one.
# The main takes --sweep-count=N and --sweep-seed=N (tests/support/sweep.hpp).
add_library(tendril_test_main STATIC support/main.cpp)
target_link_libraries(tendril_test_main PUBLIC GTest::gtest)
target_include_directories(tendril_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# REAL_TIME: the tests run the SLCAN pty on the wall clock; they never run beside the CPU-heavy
# fuzz builds (or each other), whose load would starve the simulated bus (RESOURCE_LOCK).
function(tendril_add_test name)
  cmake_parse_arguments(T "REAL_TIME" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE tendril::core tendril_test_main ${T_LIBS})
  if(T_REAL_TIME)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600 RESOURCE_LOCK tendril_real_time)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

# tendril_add_avr_link_test(<name> <source>): the source, float instantiations of core
# templates, compiled and linked for the ATmega2560 as the test avr.<name>_instantiates_and_links
# (its flash and RAM printed). Only with TENDRIL_AVR_CHECK.
function(tendril_add_avr_link_test name source)
  if(NOT TENDRIL_AVR_CHECK)
    return()
  endif()
  find_program(AVR_GXX avr-g++ REQUIRED)
  find_program(AVR_SIZE avr-size REQUIRED)
  add_test(NAME avr.${name}_instantiates_and_links
           COMMAND ${CMAKE_COMMAND} -DAVR_GXX=${AVR_GXX} -DAVR_SIZE=${AVR_SIZE}
                   -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/${source}
                   -DINCLUDE=${PROJECT_SOURCE_DIR}/core/include
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}_on_avr.elf
                   -P ${PROJECT_SOURCE_DIR}/tests/avr/build_core_on_avr.cmake)
endfunction()

# tendril_add_fuzz_test(<area> <target>): the libFuzzer target fuzz/<target>_fuzzer.cpp built
# with clang and run on its seed corpus for 12 s with seed 1, as the test
# <area>.fuzz_<target>_briefly; `./run fuzz SECONDS` runs the targets longer (fuzz/README.md).
find_program(TENDRIL_CLANGXX NAMES clang++-14 clang++ REQUIRED)
function(tendril_add_fuzz_test area target)
  add_test(NAME ${area}.fuzz_${target}_briefly
           COMMAND ${CMAKE_COMMAND} -DCLANGXX=${TENDRIL_CLANGXX}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
                   -DFUZZ_TARGET=${target} -DSECONDS=12 -DSEED=1
                   -P ${PROJECT_SOURCE_DIR}/fuzz/run_fuzzer.cmake)
  set_tests_properties(${area}.fuzz_${target}_briefly
                       PROPERTIES TIMEOUT 300 RESOURCE_LOCK tendril_real_time)
endfunction()

add_subdirectory(core)
add_subdirectory(motion)
add_subdirectory(control)
add_subdirectory(controller)
add_subdirectory(protocol)
add_subdirectory(sim)
add_subdirectory(link)
add_subdirectory(canopen)
add_subdirectory(can)
add_subdirectory(can_transport)
add_subdirectory(virtual_arm)
add_subdirectory(lingxtend_arm)
add_subdirectory(host)
add_subdirectory(apps)
add_subdirectory(e2e)
add_subdirectory(oracle)
add_subdirectory(firmware)
if(TENDRIL_AVR_CHECK)
  add_subdirectory(avr)
endif()
