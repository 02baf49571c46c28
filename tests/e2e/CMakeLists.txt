# End to end over a real pseudo-terminal: the tendril-sim executable as the arm, the tendril
# executable (and the link library) as the host.
find_package(nlohmann_json REQUIRED)

tendril_add_test(tendril_e2e_test
  SOURCES e2e_test.cpp sim_process.cpp ${PROJECT_SOURCE_DIR}/tests/apps/cli_runner.cpp
  LIBS tendril::host nlohmann_json::nlohmann_json)
target_include_directories(tendril_e2e_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_compile_definitions(tendril_e2e_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_SIM="$<TARGET_FILE:tendril-sim>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_e2e_test tendril tendril-sim)

# The LingXtend arm end to end: tendril-sim --arm lingxtend, its protocol pty driven by the
# link library's client, its servo bus through the SLCAN pty.
tendril_add_test(tendril_lingxtend_e2e_test REAL_TIME
  SOURCES lingxtend_e2e_test.cpp sim_process.cpp
  LIBS tendril::host)
target_compile_definitions(tendril_lingxtend_e2e_test PRIVATE
  TENDRIL_SIM="$<TARGET_FILE:tendril-sim>")
add_dependencies(tendril_lingxtend_e2e_test tendril-sim)

# `--eeprom FILE` end to end: a set survives a SIGKILL; an empty file, an image cut short. With
# tendril-hil too where the firmware can be built.
tendril_add_test(tendril_eeprom_e2e_test
  SOURCES eeprom_e2e_test.cpp sim_process.cpp ${PROJECT_SOURCE_DIR}/tests/apps/cli_runner.cpp
  LIBS tendril::host nlohmann_json::nlohmann_json)
target_include_directories(tendril_eeprom_e2e_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_compile_definitions(tendril_eeprom_e2e_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_SIM="$<TARGET_FILE:tendril-sim>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_eeprom_e2e_test tendril tendril-sim)
if(TENDRIL_HIL_AVAILABLE)
  target_compile_definitions(tendril_eeprom_e2e_test PRIVATE
    TENDRIL_HIL="$<TARGET_FILE:tendril-hil>")
  add_dependencies(tendril_eeprom_e2e_test tendril-hil)
endif()

# A client that pipelines thousands of requests and reads late gets every reply.
tendril_add_test(tendril_pipeline_e2e_test
  SOURCES pipeline_e2e_test.cpp sim_process.cpp
  LIBS tendril::host)
target_compile_definitions(tendril_pipeline_e2e_test PRIVATE
  TENDRIL_SIM="$<TARGET_FILE:tendril-sim>")
add_dependencies(tendril_pipeline_e2e_test tendril-sim)
