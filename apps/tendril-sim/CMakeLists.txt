# tendril-sim: the virtual worm-drive arm behind a pseudo-terminal (docs/simulation.md).
find_package(CLI11 REQUIRED)
add_executable(tendril-sim main.cpp lingxtend_sim.cpp)
target_link_libraries(tendril-sim PRIVATE tendril::virtual_arm tendril::sim_lingxtend_arm CLI11::CLI11)
