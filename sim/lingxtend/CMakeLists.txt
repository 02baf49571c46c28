# The virtual LingXtend drives: servo axis physics, CiA 402 drives on a simulated CAN bus, the
# mobile base (docs/simulation.md, "LingXtend drives").
add_library(tendril_sim_lingxtend STATIC
  src/drive.cpp
  src/drive_objects.cpp
  src/mobile_base.cpp
  src/servo_axis.cpp
  src/simulated_bus.cpp
  src/servo_params.cpp)
# The simulated bus implements the host's can::Bus, a header-only interface: the host library
# itself is not needed (only the SLCAN adapter, which serves a pty, links it).
target_include_directories(tendril_sim_lingxtend PUBLIC include ${PROJECT_SOURCE_DIR}/host/include)
target_link_libraries(tendril_sim_lingxtend PUBLIC tendril::core)
add_library(tendril::sim_lingxtend ALIAS tendril_sim_lingxtend)

# The emulated SLCAN adapter: the simulated bus served on a pty (links the host's pty and
# SLCAN codec).
find_package(Threads REQUIRED)
add_library(tendril_sim_lingxtend_slcan STATIC src/slcan_adapter.cpp)
target_link_libraries(tendril_sim_lingxtend_slcan
  PUBLIC tendril::sim_lingxtend tendril::host Threads::Threads)
add_library(tendril::sim_lingxtend_slcan ALIAS tendril_sim_lingxtend_slcan)
