// The controller's stored parameters in the ATmega2560's EEPROM, written in the background.
//
// The image (controller/param_store.hpp: magic, version, values, CRC) lives at EEPROM address
// 0. An EEPROM byte takes 3.4 ms to write, so a `set` that changes a value and the CRC (about
// six bytes) would stall the control loop for 20 ms and a whole new image for 0.7 s if written
// in place. Instead store() only notes that the stored image is out of date, and the main loop,
// whenever the EEPROM is idle, starts writing the next byte that differs from the image it
// passes in: the controller's present parameters, serialized again (a RAM copy of the image
// would cost 202 bytes of the 8 KiB for the second a write takes); the EEPROM-ready interrupt
// wakes the sleeping loop for each byte. A reset or a power cut in the middle leaves an image
// whose CRC fails: the next power-up reports ParamsCorrupt (516) and runs on the defaults,
// which is what the CRC is for.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace firmware {
namespace param_eeprom {

constexpr usize k_eeprom_bytes = 4096;

// Reads n bytes from address 0; false if n is larger than the EEPROM.
bool load(u8* dst, usize n);

// Notes that n bytes must be written at address 0; false if n is larger than the EEPROM. The
// bytes themselves come later, to write_next().
bool store(usize n);

// True while the stored image is out of date.
bool pending();
// True when a store is pending and the EEPROM can take the next byte now.
bool ready();

// If the EEPROM is idle and a store is pending: starts writing the first byte of `image` (the
// n bytes last passed to store(), as they are now) that differs from the EEPROM; when none
// differs the store is complete. Returns at once either way (a byte takes 3.4 ms).
void write_next(const u8* image, usize n);

}  // namespace param_eeprom
}  // namespace firmware
}  // namespace tendril
