# The `tendril` command-line program (docs/cli.md). Everything but main() is a library so that
# tests/apps can test its pieces directly as well as through the executable.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(tendril_cli STATIC
  arm_cli.cpp
  arm_link.cpp
  arm_motion.cpp
  arm_params.cpp
  arm_record.cpp
  arm_select.cpp
  arm_send.cpp
  arm_status.cpp
  arm_teleop.cpp
  arm_teleop_keys.cpp
  cmd_analyze.cpp
  cmd_experiment.cpp
  cmd_experiment_lingxtend.cpp
  cmd_fk.cpp
  cmd_ik.cpp
  cmd_info.cpp
  cmd_jacobian.cpp
  cmd_plan.cpp
  cmd_profile.cpp
  error.cpp
  joint_input.cpp
  lingxtend_fk.cpp
  lingxtend_ik.cpp
  lingxtend_info.cpp
  lingxtend_input.cpp
  lingxtend_jacobian.cpp
  numbers.cpp
  output.cpp
  plan_duck.cpp
  plan_hold_pose.cpp
  plan_output.cpp
  plan_rotate_about.cpp
  posture.cpp)
target_include_directories(tendril_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tendril_cli PUBLIC tendril::virtual_arm tendril::host tendril::core
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

# `tendril experiment` runs the experiments on the virtual arm (host/experiments.cmake).
target_link_libraries(tendril_cli PUBLIC tendril::experiments tendril::lingxtend_experiments)

add_executable(tendril main.cpp)
target_link_libraries(tendril PRIVATE tendril_cli tendril::host tendril::core CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(tendril PRIVATE TENDRIL_VERSION="${PROJECT_VERSION}")
