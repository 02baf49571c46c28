# Builds one fuzz target with clang (libFuzzer, AddressSanitizer, UndefinedBehaviorSanitizer)
# and runs it for SECONDS with a fixed seed, starting from its seed corpus in fuzz/corpus/<name>
# (never written to: new inputs go to WORK_DIR/corpus/<name>, failing inputs to
# WORK_DIR/<name>-crash-*, -timeout-*, ...). Invoked as:
#   cmake -DCLANGXX=clang++ -DSOURCE_DIR=<repo> -DWORK_DIR=<dir> -DFUZZ_TARGET=<name>
#         [-DSECONDS=15] [-DSEED=1] -P fuzz/run_fuzzer.cmake
# <name> is worm_session, lingxtend_session, worm_controller or lingxtend_controller
# (fuzz/README.md). The binary, WORK_DIR/<name>, is rebuilt when a source is newer. Fails if it
# does not build or finds an input that breaks an invariant, crashes, trips a sanitizer or
# hangs; replay with `WORK_DIR/<name> <file>`.
foreach(var CLANGXX SOURCE_DIR WORK_DIR FUZZ_TARGET)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzzer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED SECONDS)
  set(SECONDS 15)
endif()
if(NOT DEFINED SEED)
  set(SEED 1)
endif()

# Per target: its grammar's dictionary and libFuzzer's per-input timeout (s, wall clock). A hang
# is caught first by the targets' CPU-time limit (20 s for a controller input, which takes a few
# seconds at most; 5 s for a session input, milliseconds): this only backs it up, far enough
# above it that a run at nice 19 on a busy machine is not taken for a hang.
if(FUZZ_TARGET MATCHES "^(worm|lingxtend)_(session|controller)$")
  set(dict ${SOURCE_DIR}/fuzz/${CMAKE_MATCH_1}.dict)
  if(CMAKE_MATCH_2 STREQUAL "controller")
    set(timeout 600)
  else()
    set(timeout 120)
  endif()
else()
  message(FATAL_ERROR "run_fuzzer.cmake: no fuzz target '${FUZZ_TARGET}'")
endif()
set(extra_flags)
if(FUZZ_TARGET STREQUAL "worm_controller")
  # The checks fuzz/ubsan.supp suppresses recover; the target makes every other report fatal.
  set(extra_flags -fsanitize-recover=shift-exponent
                  "-DTENDRIL_UBSAN_SUPPRESSIONS=\"${SOURCE_DIR}/fuzz/ubsan.supp\"")
endif()

set(corpus ${WORK_DIR}/corpus/${FUZZ_TARGET})
file(MAKE_DIRECTORY ${corpus})
set(exe ${WORK_DIR}/${FUZZ_TARGET})
file(GLOB_RECURSE deps ${SOURCE_DIR}/fuzz/*.cpp ${SOURCE_DIR}/fuzz/*.hpp
     ${SOURCE_DIR}/fuzz/run_fuzzer.cmake ${SOURCE_DIR}/core/include/*.hpp
     ${SOURCE_DIR}/tests/protocol/*.hpp ${SOURCE_DIR}/tests/controller/*.hpp)
set(stale FALSE)
foreach(d IN LISTS deps)
  if(NOT EXISTS ${exe} OR ${d} IS_NEWER_THAN ${exe})
    set(stale TRUE)
    break()
  endif()
endforeach()
if(stale)
  message(STATUS "building the fuzz target ${FUZZ_TARGET}")
  execute_process(
    COMMAND ${CLANGXX} -std=c++20 -g -O1 -Wall -Wextra -Werror
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all ${extra_flags}
            -I ${SOURCE_DIR}/core/include -I ${SOURCE_DIR}/tests/protocol
            -I ${SOURCE_DIR}/tests/controller ${SOURCE_DIR}/fuzz/${FUZZ_TARGET}_fuzzer.cpp -o ${exe}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    file(REMOVE ${exe})
    message(FATAL_ERROR "the fuzz target ${FUZZ_TARGET} does not build:\n${out}${err}")
  endif()
endif()

message(STATUS "fuzzing ${FUZZ_TARGET} for ${SECONDS} s (seed ${SEED})")
execute_process(
  COMMAND ${exe} -seed=${SEED} -max_total_time=${SECONDS} -max_len=2048 -timeout=${timeout}
          -dict=${dict} -artifact_prefix=${WORK_DIR}/${FUZZ_TARGET}- -print_final_stats=1
          ${corpus} ${SOURCE_DIR}/fuzz/corpus/${FUZZ_TARGET}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "number_of_executed_units: *([0-9]+)" _ "${err}")
set(runs "${CMAKE_MATCH_1}")
string(REGEX MATCH "average_exec_per_sec: *([0-9]+)" _ "${err}")
set(rate "${CMAKE_MATCH_1}")
string(REGEX MATCHALL "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+" cov "${err}")
list(GET cov -1 cov)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR
          "the fuzz target ${FUZZ_TARGET} found a failing input (rc ${rc}):\n${out}${err}")
endif()
message(STATUS "${FUZZ_TARGET}: no failure; ${runs} runs, ${rate} exec/s; ${cov}")
