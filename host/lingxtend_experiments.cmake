# The LingXtend paper's experiments on the virtual LingXtend arm (docs/experiments.md, "The
# LingXtend arm"): repeatability, tracking, the sliders' response, a joint's speed.
add_library(tendril_lingxtend_experiments STATIC
  src/experiments/lingxtend_bench.cpp
  src/experiments/lingxtend_output.cpp
  src/experiments/lingxtend_runs.cpp)
target_include_directories(tendril_lingxtend_experiments PUBLIC include PRIVATE src)
target_link_libraries(tendril_lingxtend_experiments
  PUBLIC tendril::experiments tendril::sim_lingxtend_arm tendril::host tendril::core)
add_library(tendril::lingxtend_experiments ALIAS tendril_lingxtend_experiments)
