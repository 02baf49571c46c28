# The simulated Arduino Mega (hardware in the loop): the firmware image built in firmware/avr,
# run cycle by cycle on Debian's libsimavr and wired to the simulated plant (docs/firmware.md).
# (Not through pkg-config: Debian's simavr.pc requires libelf.pc, which only libelf-dev has.)
find_path(SIMAVR_INCLUDE_DIR simavr/sim_avr.h)
find_library(SIMAVR_LIBRARY simavr)
if(NOT SIMAVR_INCLUDE_DIR OR NOT SIMAVR_LIBRARY OR NOT TENDRIL_FIRMWARE_ELF)
  message(WARNING "libsimavr (Debian libsimavr-dev) or the firmware build is missing: "
                  "the simulated Mega (sim/hil, tendril-hil) is skipped")
  set(TENDRIL_HIL_AVAILABLE OFF CACHE INTERNAL "the simulated Mega can be built")
  return()
endif()

add_library(tendril_hil STATIC
  src/elf_image.cpp
  src/mega_board.cpp
  src/cycle_monitor.cpp
  src/mega_arm.cpp
  src/cycle_budget.cpp
  src/z_clobber_scan.cpp)
target_include_directories(tendril_hil PUBLIC include ${PROJECT_SOURCE_DIR}/firmware/avr)
target_include_directories(tendril_hil PRIVATE ${SIMAVR_INCLUDE_DIR})
target_link_libraries(tendril_hil PUBLIC tendril::plant tendril::host tendril::core
                                  PRIVATE ${SIMAVR_LIBRARY})
target_compile_definitions(tendril_hil PUBLIC TENDRIL_FIRMWARE_ELF="${TENDRIL_FIRMWARE_ELF}")
add_dependencies(tendril_hil tendril_firmware_mega)
add_library(tendril::hil ALIAS tendril_hil)
set(TENDRIL_HIL_AVAILABLE ON CACHE INTERNAL "the simulated Mega can be built")
