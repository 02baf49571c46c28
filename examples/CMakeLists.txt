# Numbered examples: each is built and run as a test.
foreach(ex 01_forward_inverse 02_jacobian_statics)
  add_executable(example_${ex} ${ex}.cpp)
  target_link_libraries(example_${ex} PRIVATE tendril::core)
  if(TENDRIL_BUILD_TESTS)
    add_test(NAME example.${ex} COMMAND example_${ex})
  endif()
endforeach()
