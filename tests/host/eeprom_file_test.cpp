// EepromFile (host/eeprom_file.hpp): what the simulators find in `--eeprom FILE`, and the
// write-through.
#include "tendril/host/eeprom_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>
#include <vector>

#include "support/temp_dir.hpp"

namespace tendril::host {
namespace {

using test::file_bytes;
using test::put_file;
using test::TempDir;

constexpr std::size_t k_eeprom = 4096;

ino_t inode(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 ? st.st_ino : 0;
}

TEST(EepromFile, AMissingFileIsAFirstStartSaidSoAndWrittenAtTheFirstSave) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  EepromFile e(f, k_eeprom);
  EXPECT_TRUE(e.loaded().empty());
  EXPECT_NE(e.notice().find("no EEPROM image " + f + " yet: a first start"), std::string::npos)
      << e.notice();
  EXPECT_TRUE(dir.names().empty()) << "reading creates nothing";
  const std::vector<u8> image(k_eeprom, 0xAB);
  e.save(image);
  EXPECT_EQ(file_bytes(f), std::string(k_eeprom, '\xAB'));
}

TEST(EepromFile, AnEmptyFileIsAFirstStartSaidSo) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  put_file(f, "");
  EepromFile e(f, k_eeprom);
  EXPECT_TRUE(e.loaded().empty());
  EXPECT_EQ(e.notice(), "the EEPROM image " + f + " is empty: a first start on the defaults");
}

TEST(EepromFile, AShortFileIsLoadedAsItIsWithANotice) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  put_file(f, "TW");
  EepromFile e(f, k_eeprom);
  EXPECT_EQ(e.loaded(), (std::vector<u8>{'T', 'W'}));
  EXPECT_NE(e.notice().find("holds 2 bytes, less than the 4096-byte EEPROM"), std::string::npos)
      << e.notice();
}

TEST(EepromFile, AWholeImageIsLoadedQuietly) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  put_file(f, std::string(k_eeprom, '\xFF'));
  EepromFile e(f, k_eeprom);
  EXPECT_EQ(e.loaded().size(), k_eeprom);
  EXPECT_EQ(e.notice(), "");
}

TEST(EepromFile, WhatCannotBeAnImageIsRefusedAndLeftAlone) {
  TempDir dir;
  const std::string f = dir.file("firmware.hex");
  const std::string big(k_eeprom + 1, ':');
  put_file(f, big);
  try {
    EepromFile e(f, k_eeprom);
    FAIL() << "no error";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find(f + " holds 4097 bytes, more than the 4096-byte"),
              std::string::npos)
        << ex.what();
  }
  EXPECT_EQ(file_bytes(f), big);
  EXPECT_THROW(EepromFile(dir.path(), k_eeprom), std::runtime_error) << "a directory";
}

TEST(EepromFile, SaveWritesOnlyWhatChanged) {
  TempDir dir;
  const std::string f = dir.file("params.eeprom");
  std::vector<u8> image(k_eeprom, 0xFF);
  put_file(f, std::string(image.begin(), image.end()));
  EepromFile e(f, k_eeprom);
  const ino_t before = inode(f);
  e.save(image);  // what the file holds: not written again
  EXPECT_EQ(inode(f), before);
  image[5] = 0x01;
  e.save(image);  // replaced: a new file renamed over the old
  EXPECT_NE(inode(f), before);
  EXPECT_EQ(file_bytes(f), std::string(image.begin(), image.end()));
  EXPECT_EQ(e.loaded(), image);
}

}  // namespace
}  // namespace tendril::host
