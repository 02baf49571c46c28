# Compiles and links one translation unit (SRC) of core code for the ATmega2560 and prints the
# image size. Invoked as: cmake -DAVR_GXX=... -DAVR_SIZE=... -DSRC=... -DINCLUDE=... -DOUT=...
# -P build_core_on_avr.cmake
execute_process(
  COMMAND ${AVR_GXX} -mmcu=atmega2560 -std=gnu++14 -Os -fno-exceptions -fno-rtti -Wall -Wextra
          -Werror -ffunction-sections -fdata-sections -Wl,--gc-sections -I ${INCLUDE} ${SRC}
          -o ${OUT} -lm
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the core does not build for the ATmega2560:\n${out}${err}")
endif()
execute_process(COMMAND ${AVR_SIZE} -A ${OUT} OUTPUT_VARIABLE size)
get_filename_component(name ${OUT} NAME)
message(STATUS "${name}:\n${size}")
