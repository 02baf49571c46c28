find_package(yaml-cpp REQUIRED)

# The model files are compiled into the host library so that the built-in arms need no files
# at run time; `--model FILE` loads another copy.
set(TENDRIL_MODELS worm3dof lingxtend)
set(embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cpp)
set(model_files)
foreach(name IN LISTS TENDRIL_MODELS)
  list(APPEND model_files ${PROJECT_SOURCE_DIR}/models/${name}.yaml)
endforeach()
add_custom_command(
  OUTPUT ${embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${embedded_cpp} -DMODELS_DIR=${PROJECT_SOURCE_DIR}/models
          "-DNAMES=${TENDRIL_MODELS}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_models.cmake
  DEPENDS ${model_files} ${PROJECT_SOURCE_DIR}/cmake/embed_models.cmake
  COMMENT "Embedding arm models"
  VERBATIM)  # keeps the ';' of the NAMES list away from the shell

add_library(tendril_host
  src/atomic_file.cpp
  src/eeprom_file.cpp
  src/model_file.cpp
  src/analysis/gnuplot.cpp
  src/analysis/gnuplot_script.cpp
  src/analysis/hit_or_miss.cpp
  src/analysis/lingxtend_arm.cpp
  src/analysis/lingxtend_workspace_report.cpp
  src/analysis/occupancy.cpp
  src/analysis/output_files.cpp
  src/analysis/progress.cpp
  src/analysis/study_figures.cpp
  src/analysis/study_report.cpp
  src/analysis/tables.cpp
  src/analysis/tracking.cpp
  src/analysis/workspace.cpp
  src/analysis/workspace_figures.cpp
  src/analysis/workspace_report.cpp
  src/analysis/worm3dof_arm.cpp
  src/can/open_bus.cpp
  src/can/servo_bus_bring_up.cpp
  src/can/servo_bus_master.cpp
  src/can/servo_bus_receive.cpp
  src/can/slcan_bus.cpp
  src/can/slcan_codec.cpp
  src/can/socketcan_bus.cpp
  src/link/device_server.cpp
  src/link/fd_stream.cpp
  src/link/line_assembler.cpp
  src/link/line_client.cpp
  src/link/line_format.cpp
  src/link/link_error.cpp
  src/link/pty.cpp
  src/link/serial_port.cpp
  src/link/signal_stop.cpp
  src/link/status_fields.cpp
  src/link/symlink.cpp
  ${embedded_cpp})
target_include_directories(tendril_host PUBLIC include PRIVATE src)
target_link_libraries(tendril_host PUBLIC tendril::core PRIVATE yaml-cpp)
add_library(tendril::host ALIAS tendril_host)

# The experiments on the virtual arm: a library of their own (experiments.cmake).
include(experiments.cmake)

# The LingXtend experiments on the virtual LingXtend arm (lingxtend_experiments.cmake).
include(lingxtend_experiments.cmake)
