# The Arduino Mega 2560 firmware: the portable core's worm-arm controller and line protocol on
# the board's timers, interrupts, UART and EEPROM. A project of its own, cross-compiled with
# avr-toolchain.cmake; the main build runs it as an external project (firmware/CMakeLists.txt)
# and gets tendril-mega.elf and tendril-mega.hex.
cmake_minimum_required(VERSION 3.22)
project(tendril_firmware LANGUAGES CXX)

if(NOT TENDRIL_CORE_INCLUDE)
  get_filename_component(TENDRIL_CORE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../../core/include
                         ABSOLUTE)
endif()

set(mcu atmega2560)
set(f_cpu 16000000UL)

add_executable(tendril-mega
  main.cpp
  early_init.cpp
  bridges.cpp
  clock.cpp
  current_sense.cpp
  encoders.cpp
  param_eeprom.cpp
  servo.cpp
  uart.cpp)
set_target_properties(tendril-mega PROPERTIES SUFFIX ".elf")
target_include_directories(tendril-mega PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${TENDRIL_CORE_INCLUDE})
target_compile_definitions(tendril-mega PRIVATE F_CPU=${f_cpu})
# -Os: the controller alone is ~80 kB (-O2 is 10 % faster and 65 % larger: 178 kB).
# -mcall-prologues shares the register saves of large functions (6.7 kB less, no slower in the
# cycle: docs/firmware.md); -mrelax lets the linker turn calls within 4 kB into rcall.
# -flto is not used: with avr-gcc 5.4 the image then overflows the RAM region at the link.
# Warnings are not errors here (the core's own AVR check, tests/avr, is): a warning in a core
# header must not stop everyone's build.
target_compile_options(tendril-mega PRIVATE
  -mmcu=${mcu} -std=gnu++14 -Os -mcall-prologues -mrelax -g -fno-exceptions -fno-rtti
  -fno-threadsafe-statics -ffunction-sections -fdata-sections -Wall -Wextra)
target_link_options(tendril-mega PRIVATE -mmcu=${mcu} -mrelax -Wl,--relax -Wl,--gc-sections
                    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/tendril-mega.map)
target_link_libraries(tendril-mega PRIVATE m)

add_custom_command(TARGET tendril-mega POST_BUILD
  COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom -R .noinit $<TARGET_FILE:tendril-mega>
          ${CMAKE_CURRENT_BINARY_DIR}/tendril-mega.hex
  COMMAND ${AVR_SIZE} -A $<TARGET_FILE:tendril-mega>
  COMMENT "tendril-mega.hex and the image's size"
  VERBATIM)
