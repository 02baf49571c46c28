cmake_minimum_required(VERSION 3.22)
project(tendril VERSION 0.1.0 DESCRIPTION "Control stack for low-cost fruit-harvesting arms"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TENDRIL_BUILD_TESTS "Build the test suite" ON)
option(TENDRIL_BUILD_BENCH "Build the benchmarks" ON)
option(TENDRIL_AVR_CHECK "Compile the portable core with avr-g++ as a test" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

# The portable core: header-only, C++14, freestanding (see core/README.md).
add_library(tendril_core INTERFACE)
target_include_directories(tendril_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
add_library(tendril::core ALIAS tendril_core)

# Before any add_test: the numbered examples and the firmware register tests of their own.
if(TENDRIL_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(host)
add_subdirectory(firmware)
add_subdirectory(sim)
add_subdirectory(apps)
add_subdirectory(examples)

if(TENDRIL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TENDRIL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
