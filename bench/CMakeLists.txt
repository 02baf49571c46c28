# tendril_bench: Google Benchmark (Debian libbenchmark-dev) timings of the worm-drive arm's
# kinematics against Orocos KDL's iterative IK. `./run bench [flags]` runs it.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)  # variables only: orocos_kdl_LIBRARIES, orocos_kdl_INCLUDE_DIRS
find_package(Eigen3 REQUIRED NO_MODULE)

add_executable(tendril_bench main.cpp benchmarks.cpp dataset.cpp accuracy.cpp summary.cpp
                             motion_benchmarks.cpp control_benchmarks.cpp lingxtend_bench.cpp
                             lingxtend_control_benchmarks.cpp workspace_benchmarks.cpp)
# The KDL model of the arm is shared with the oracle tests (tests/oracle/worm3dof_kdl.hpp).
target_include_directories(tendril_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(tendril_bench PRIVATE tendril::core benchmark::benchmark
                                             ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
target_link_libraries(tendril_bench PRIVATE tendril::host)  # the workspace sampler, SLCAN
target_link_libraries(tendril_bench PRIVATE tendril::sim_lingxtend_arm)  # the virtual LingXtend
set_target_properties(tendril_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                               ${CMAKE_BINARY_DIR}/bench)

# Smoke runs in the test suite: the binary works, in both output formats, and our IK reaches
# every target (the exit status). Each benchmark runs for about a millisecond; no timing is
# checked. Google Benchmark 1.7 takes the minimum time as a plain number of seconds.
if(TENDRIL_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND tendril_bench --benchmark_min_time=0.001)
  add_test(NAME bench_smoke_json
           COMMAND tendril_bench --benchmark_min_time=0.001 --benchmark_format=json
                   --benchmark_filter=inverse)
  set_tests_properties(bench_smoke bench_smoke_json PROPERTIES LABELS bench TIMEOUT 60)
endif()

# tendril_mega_bench: the Mega firmware's cycle budget on the simulated ATmega2560 (sim/hil).
if(TENDRIL_HIL_AVAILABLE)
  add_executable(tendril_mega_bench mega_cycle_budget.cpp)
  target_link_libraries(tendril_mega_bench PRIVATE tendril::hil)
  set_target_properties(tendril_mega_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
