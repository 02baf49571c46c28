# The portable core on the ATmega2560: every header compiles alone with avr-g++ 5.4, and a
# translation unit that instantiates the templates in float compiles and links.
find_program(AVR_GXX avr-g++ REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)
set(core_include ${PROJECT_SOURCE_DIR}/core/include)

add_test(NAME avr.core_headers_compile
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_core_headers.sh ${AVR_GXX} ${core_include})

tendril_add_avr_link_test(core core_on_avr.cpp)
tendril_add_avr_link_test(canopen canopen_on_avr.cpp)
