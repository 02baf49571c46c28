# Firmware for the boards the controller runs on. The Arduino Mega 2560 build (avr/) is its
# own CMake project for the AVR cross-compiler, built here as an external project so that the
# normal build produces tendril-mega.elf and .hex; the simulated board (sim/hil) loads that
# exact image.
include(ExternalProject)

find_program(TENDRIL_AVR_GXX avr-g++)
if(NOT TENDRIL_AVR_GXX)
  message(WARNING "avr-g++ not found (Debian gcc-avr): the Mega firmware and its tests are skipped")
  return()
endif()

set(fw_dir ${CMAKE_CURRENT_BINARY_DIR}/avr)
set(TENDRIL_FIRMWARE_ELF ${fw_dir}/tendril-mega.elf CACHE INTERNAL "the Mega firmware image")
set(TENDRIL_FIRMWARE_HEX ${fw_dir}/tendril-mega.hex CACHE INTERNAL "the Mega firmware as Intel hex")
ExternalProject_Add(tendril_firmware_mega
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/avr
  BINARY_DIR ${fw_dir}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/avr/avr-toolchain.cmake
             -DTENDRIL_CORE_INCLUDE=${PROJECT_SOURCE_DIR}/core/include
             -DCMAKE_BUILD_TYPE=
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  BUILD_BYPRODUCTS ${TENDRIL_FIRMWARE_ELF} ${TENDRIL_FIRMWARE_HEX})
