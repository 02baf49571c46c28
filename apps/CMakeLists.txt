add_subdirectory(tendril)
add_subdirectory(tendril-sim)
add_subdirectory(tendril-hil)
