# The virtual LingXtend arm: the controller, the line protocol and the servo-bus master on the
# simulated drives, in-process or through the emulated SLCAN adapter on a pty.
add_library(tendril_sim_lingxtend_arm STATIC src/virtual_lingxtend.cpp)
target_include_directories(tendril_sim_lingxtend_arm PUBLIC include)
target_link_libraries(tendril_sim_lingxtend_arm
  PUBLIC tendril::sim_lingxtend_slcan tendril::host tendril::core)
add_library(tendril::sim_lingxtend_arm ALIAS tendril_sim_lingxtend_arm)
