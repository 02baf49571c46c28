add_subdirectory(tendril)
