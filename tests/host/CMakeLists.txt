find_package(yaml-cpp REQUIRED)
tendril_add_test(model_file_test SOURCES model_file_test.cpp LIBS tendril::host yaml-cpp)
target_compile_definitions(model_file_test PRIVATE
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
tendril_add_test(lingxtend_model_file_test SOURCES lingxtend_model_file_test.cpp
                 LIBS tendril::host yaml-cpp)
target_compile_definitions(lingxtend_model_file_test PRIVATE
  TENDRIL_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# The analysis tools (host/analysis): volume estimators, the worm arm's workspace, the circle
# and square studies.
tendril_add_test(analysis_test
  SOURCES analysis_volume_test.cpp analysis_workspace_test.cpp analysis_tracking_test.cpp
          analysis_lingxtend_test.cpp
  LIBS tendril::host)

# The experiments on the virtual arm (host/experiments): the metrics and the collision timing on
# synthetic series, and each experiment in its short form.
tendril_add_test(experiment_metrics_test
  SOURCES experiment_metrics_test.cpp experiment_detection_test.cpp
  LIBS tendril::experiments)
tendril_add_test(experiment_runs_test SOURCES experiment_runs_test.cpp LIBS tendril::experiments)

# The simulators' EEPROM file: the atomic write and what a start finds in the file.
tendril_add_test(eeprom_file_test SOURCES atomic_file_test.cpp eeprom_file_test.cpp
                 LIBS tendril::host)
