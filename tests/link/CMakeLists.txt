# Tests of link: the host side of the controller link (host/include/tendril/link).
find_package(Threads REQUIRED)

# Text of the protocol and the line client, against scripted streams (no devices, no threads).
tendril_add_test(link_text_test
  SOURCES line_format_test.cpp line_assembler_test.cpp line_client_test.cpp
  LIBS tendril::host)

# Pseudo-terminals, serial ports and symlinks on the real kernel devices.
tendril_add_test(link_pty_test SOURCES pty_test.cpp LIBS tendril::host)

# The device server's pacing, and the line client against a fake controller served on a pty.
tendril_add_test(link_server_test
  SOURCES device_server_test.cpp link_integration_test.cpp fake_device.cpp
  LIBS tendril::host Threads::Threads)
