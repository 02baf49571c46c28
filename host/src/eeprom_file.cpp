// EepromFile: reading the image with its notices, writing it through atomically.
#include "tendril/host/eeprom_file.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "tendril/host/atomic_file.hpp"

namespace tendril::host {

EepromFile::EepromFile(std::string path, std::size_t eeprom_bytes) : path_(std::move(path)) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    const int err = errno;
    if (err != ENOENT) {
      throw std::runtime_error("cannot read the EEPROM image " + path_ + ": " + std::strerror(err));
    }
    notice_ = "no EEPROM image " + path_ +
              " yet: a first start on the defaults; the file is written at the first store";
    return;
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error("the EEPROM image " + path_ + " is not a regular file");
  }
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw std::runtime_error("cannot read the EEPROM image " + path_ + ": " + std::strerror(err));
  }
  image_.assign(std::istreambuf_iterator<char>(in), {});
  if (in.bad()) {
    throw std::runtime_error("cannot read the EEPROM image " + path_ + ": read error");
  }
  if (image_.size() > eeprom_bytes) {
    throw std::runtime_error("the EEPROM image " + path_ + " holds " +
                             std::to_string(image_.size()) + " bytes, more than the " +
                             std::to_string(eeprom_bytes) +
                             "-byte EEPROM: not an EEPROM image (left untouched)");
  }
  if (image_.empty()) {
    notice_ = "the EEPROM image " + path_ + " is empty: a first start on the defaults";
  } else if (image_.size() < eeprom_bytes) {
    notice_ = "the EEPROM image " + path_ + " holds " + std::to_string(image_.size()) +
              " bytes, less than the " + std::to_string(eeprom_bytes) +
              "-byte EEPROM: the rest reads as erased";
  }
}

void EepromFile::save(std::span<const u8> image) {
  if (image.size() == image_.size() && std::equal(image.begin(), image.end(), image_.begin())) {
    return;
  }
  write_file_atomic(path_, image);
  image_.assign(image.begin(), image.end());
}

}  // namespace tendril::host
