# tendril-sim: the virtual worm-drive arm behind a pseudo-terminal (docs/simulation.md).
find_package(CLI11 REQUIRED)
add_executable(tendril-sim main.cpp)
target_link_libraries(tendril-sim PRIVATE tendril::virtual_arm CLI11::CLI11)
