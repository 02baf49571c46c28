# The experiments on the virtual worm-drive arm (docs/experiments.md): tracking, holding with
# the power off, collisions and repeatability, recorded at the control rate, with figures and a
# report. A library of its own because it needs the simulated arm (sim/), which needs this
# directory's host library first.
add_library(tendril_experiments STATIC
  src/experiments/bench.cpp
  src/experiments/circle.cpp
  src/experiments/collision.cpp
  src/experiments/experiment.cpp
  src/experiments/figures_safety.cpp
  src/experiments/figures_tracking.cpp
  src/experiments/hold.cpp
  src/experiments/metrics.cpp
  src/experiments/repeatability.cpp
  src/experiments/report.cpp
  src/experiments/report_sections.cpp
  src/experiments/setup.cpp
  src/experiments/tables.cpp)
# src/ for the analysis tools' internal gnuplot and Markdown helpers, shared rather than copied.
target_include_directories(tendril_experiments PUBLIC include PRIVATE src)
target_link_libraries(tendril_experiments PUBLIC tendril::virtual_arm tendril::host tendril::core)
add_library(tendril::experiments ALIAS tendril_experiments)
