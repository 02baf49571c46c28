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
tendril_add_test(tendril_lingxtend_e2e_test
  SOURCES lingxtend_e2e_test.cpp sim_process.cpp
  LIBS tendril::host)
target_compile_definitions(tendril_lingxtend_e2e_test PRIVATE
  TENDRIL_SIM="$<TARGET_FILE:tendril-sim>")
add_dependencies(tendril_lingxtend_e2e_test tendril-sim)

# A client that pipelines thousands of requests and reads late gets every reply.
tendril_add_test(tendril_pipeline_e2e_test
  SOURCES pipeline_e2e_test.cpp sim_process.cpp
  LIBS tendril::host)
target_compile_definitions(tendril_pipeline_e2e_test PRIVATE
  TENDRIL_SIM="$<TARGET_FILE:tendril-sim>")
add_dependencies(tendril_pipeline_e2e_test tendril-sim)
