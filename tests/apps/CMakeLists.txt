# Tests of the `tendril` program: most run the built executable and check what it prints and
# its exit code; cli_units_test links the program's library directly.
find_package(nlohmann_json REQUIRED)

tendril_add_test(tendril_cli_test
  SOURCES cli_runner.cpp cli_info_test.cpp cli_fk_test.cpp cli_ik_test.cpp
          cli_jacobian_test.cpp cli_errors_test.cpp cli_profile_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tendril_cli_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_cli_test tendril)

tendril_add_test(tendril_cli_units_test
  SOURCES cli_units_test.cpp
  LIBS tendril_cli)

# `tendril analyze` end to end: files, report, figures (when gnuplot is installed) and errors.
tendril_add_test(tendril_cli_analyze_test
  SOURCES cli_runner.cpp cli_analyze_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tendril_cli_analyze_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_cli_analyze_test tendril)

# The LingXtend arm through the program: info, fk, ik and jacobian with --arm lingxtend, and the
# signature motions of `tendril plan`.
tendril_add_test(tendril_cli_lingxtend_test
  SOURCES cli_runner.cpp cli_lingxtend_test.cpp cli_plan_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tendril_cli_lingxtend_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_cli_lingxtend_test tendril)

# The arm commands in this process on the simulated arm (several commands on one arm), the
# teleop keys, and the program itself without --port.
tendril_add_test(tendril_cli_arm_test
  SOURCES cli_arm_commands_test.cpp cli_arm_tools_test.cpp cli_arm_keys_test.cpp
  LIBS tendril_cli nlohmann_json::nlohmann_json)
tendril_add_test(tendril_cli_arm_program_test
  SOURCES cli_runner.cpp cli_arm_program_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tendril_cli_arm_program_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_cli_arm_program_test tendril)

# `tendril experiment` end to end: a quick run's report, its JSON and the errors.
tendril_add_test(tendril_cli_experiment_test
  SOURCES cli_runner.cpp cli_experiment_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tendril_cli_experiment_test PRIVATE
  TENDRIL_CLI="$<TARGET_FILE:tendril>"
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(tendril_cli_experiment_test tendril)
