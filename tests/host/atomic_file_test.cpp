// write_file_atomic (host/atomic_file.hpp): the new bytes replace the file whole, and a write
// that fails part-way leaves the old file exactly as it was, with no temporary file behind.
#include "tendril/host/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "support/temp_dir.hpp"

namespace tendril::host {
namespace {

using test::file_bytes;
using test::put_file;
using test::TempDir;

std::vector<u8> bytes_of(const std::string& s) {
  return std::vector<u8>(s.begin(), s.end());
}

TEST(AtomicFile, CreatesAndReplacesAFileWhole) {
  TempDir dir;
  const std::string f = dir.file("eeprom.bin");
  write_file_atomic(f, bytes_of("first image, longer than the second"));
  EXPECT_EQ(file_bytes(f), "first image, longer than the second");
  write_file_atomic(f, bytes_of("second"));
  EXPECT_EQ(file_bytes(f), "second");
  write_file_atomic(f, {});
  EXPECT_EQ(file_bytes(f), "");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"eeprom.bin"}) << "no temporary file left";
}

TEST(AtomicFile, KeepsTheModeOfTheFileItReplaces) {
  TempDir dir;
  const std::string f = dir.file("eeprom.bin");
  put_file(f, "old");
  ASSERT_EQ(chmod(f.c_str(), 0640), 0);
  write_file_atomic(f, bytes_of("new"));
  struct stat st {};
  ASSERT_EQ(stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

TEST(AtomicFile, ReplacesTheFileALinkNamesAndKeepsTheLink) {
  TempDir dir;
  const std::string target = dir.file("image.bin"), link = dir.file("link.bin");
  put_file(target, "old");
  ASSERT_EQ(symlink(target.c_str(), link.c_str()), 0);
  write_file_atomic(link, bytes_of("new"));
  struct stat st {};
  ASSERT_EQ(lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(file_bytes(target), "new");
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"image.bin", "link.bin"}));
}

// The write of the temporary file fails half-way, as on a full disk: the file size limit
// (RLIMIT_FSIZE) stops it after 100 bytes, also for root.
TEST(AtomicFile, AFailedWriteLeavesTheOldFileIntactAndNoTemporary) {
  TempDir dir;
  const std::string f = dir.file("eeprom.bin");
  const std::string old(4096, 'o');
  put_file(f, old);
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous = signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead
  rlimit small = saved;
  small.rlim_cur = 100;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    write_file_atomic(f, std::vector<u8>(4096, 'n'));
  } catch (const AtomicWriteError& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  signal(SIGXFSZ, previous);
  EXPECT_NE(message.find("cannot write " + f + ": writing " + f + ".tmp-"), std::string::npos)
      << message;
  EXPECT_NE(message.find("100 of 4096 bytes"), std::string::npos) << message;
  EXPECT_EQ(file_bytes(f), old) << "the old image is intact";
  EXPECT_EQ(dir.names(), std::vector<std::string>{"eeprom.bin"}) << "no temporary file left";
}

TEST(AtomicFile, ADirectoryThatIsNotThereIsNamed) {
  TempDir dir;
  const std::string f = dir.file("missing/eeprom.bin");
  try {
    write_file_atomic(f, bytes_of("x"));
    FAIL() << "no error";
  } catch (const AtomicWriteError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot write " + f + ": creating the temporary file"), std::string::npos)
        << m;
    EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace tendril::host
