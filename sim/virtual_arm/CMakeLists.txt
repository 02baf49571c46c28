# The virtual worm-drive arm: the controller and the line protocol on the simulated plant.
add_library(tendril_virtual_arm STATIC src/virtual_arm.cpp)
target_include_directories(tendril_virtual_arm PUBLIC include)
target_link_libraries(tendril_virtual_arm PUBLIC tendril::plant tendril::host tendril::core)
add_library(tendril::virtual_arm ALIAS tendril_virtual_arm)
