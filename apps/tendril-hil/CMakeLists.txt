# tendril-hil: the Mega firmware on the simulated ATmega2560 behind a pseudo-terminal
# (docs/firmware.md).
if(NOT TENDRIL_HIL_AVAILABLE)
  return()  # no libsimavr or no firmware build (sim/hil says which)
endif()
find_package(CLI11 REQUIRED)
add_executable(tendril-hil main.cpp)
target_link_libraries(tendril-hil PRIVATE tendril::hil CLI11::CLI11)
