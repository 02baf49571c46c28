// The simulators' `--eeprom FILE`: the simulated board's EEPROM (the stored parameters) kept
// in a file across runs, and written through whenever it changes, atomically
// (atomic_file.hpp), so that a crash of the simulator loses nothing it had stored.
//
// Reading: a missing or empty file is a first start (an erased EEPROM: the controller loads
// its defaults, no alarm) and says so in notice(); a shorter file fills the EEPROM from
// address 0 and the rest reads as erased (a truncated image: the controller finds it corrupt,
// 516). A file longer than the EEPROM is not an image of it and is refused, so that a wrong
// path is never overwritten.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "tendril/port/types.hpp"

namespace tendril::host {

class EepromFile {
 public:
  // Reads `path` for an EEPROM of `eeprom_bytes`. std::runtime_error naming the file when it
  // cannot be read (other than missing) or is longer than the EEPROM.
  EepromFile(std::string path, std::size_t eeprom_bytes);

  const std::string& path() const { return path_; }
  // The bytes read (empty: nothing stored, a first start).
  const std::vector<u8>& loaded() const { return image_; }
  // One line for the console about what was found: a first start or a short image; "" when
  // the file held a whole EEPROM.
  const std::string& notice() const { return notice_; }

  // Writes `image` to the file atomically unless it holds exactly that already.
  // AtomicWriteError on failure; the file keeps the last image written.
  void save(std::span<const u8> image);

 private:
  std::string path_;
  std::vector<u8> image_;  // what the file holds
  std::string notice_;
};

}  // namespace tendril::host
