# Simulation: the drive-train plant, the virtual arm (controller + plant behind a pty).
add_subdirectory(plant)
add_subdirectory(virtual_arm)
add_subdirectory(hil)
add_subdirectory(lingxtend)
add_subdirectory(lingxtend_arm)
