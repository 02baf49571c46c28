# Builds the line-protocol fuzzer with clang (libFuzzer, AddressSanitizer, UndefinedBehavior-
# Sanitizer) and runs it for SECONDS with a fixed seed, starting from the seed corpus in
# fuzz/corpus (never written to: new inputs go to WORK_DIR/corpus, crashes to WORK_DIR).
# Invoked as:
#   cmake -DCLANGXX=clang++ -DSOURCE_DIR=<repo> -DWORK_DIR=<dir> [-DSECONDS=15] [-DSEED=1]
#         -P fuzz/run_fuzzer.cmake
# Fails if the fuzzer does not build or finds an input that breaks an invariant (the input is
# kept as WORK_DIR/crash-* and can be replayed with `WORK_DIR/session_fuzzer <file>`).
foreach(var CLANGXX SOURCE_DIR WORK_DIR)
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

file(MAKE_DIRECTORY ${WORK_DIR}/corpus)
set(exe ${WORK_DIR}/session_fuzzer)
execute_process(
  COMMAND ${CLANGXX} -std=c++20 -g -O1 -Wall -Wextra -Werror
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
          -I ${SOURCE_DIR}/core/include -I ${SOURCE_DIR}/tests/protocol
          ${SOURCE_DIR}/fuzz/session_fuzzer.cpp -o ${exe}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the protocol fuzzer does not build:\n${out}${err}")
endif()

message(STATUS "fuzzing the line protocol for ${SECONDS} s (seed ${SEED})")
execute_process(
  COMMAND ${exe} -seed=${SEED} -max_total_time=${SECONDS} -max_len=2048 -timeout=10
          -dict=${SOURCE_DIR}/fuzz/protocol.dict -artifact_prefix=${WORK_DIR}/
          -print_final_stats=1 ${WORK_DIR}/corpus ${SOURCE_DIR}/fuzz/corpus
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${err}")
string(REGEX MATCH "cov: [0-9]+ ft: [0-9]+" cov "${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the protocol fuzzer found a failing input (rc ${rc}):\n${out}${err}")
endif()
message(STATUS "protocol fuzzer: no failure; ${runs}; ${cov}")
