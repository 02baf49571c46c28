add_subdirectory(tendril)
add_subdirectory(tendril-sim)
