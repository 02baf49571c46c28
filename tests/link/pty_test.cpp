// Pseudo-terminals and serial ports on the real kernel devices: raw bytes both ways, clients
// coming and going, exclusive access, open errors, the stable symlink.
#include "tendril/link/pty.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>

#include "tendril/link/link_error.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::link {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Reads until `n` bytes have come or a generous deadline passes; returns what came.
std::string read_exactly(ByteStream& s, std::size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  std::string out;
  char buf[512];
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    const std::size_t k = s.read(buf, std::min(sizeof buf, n - out.size()), 100ms);
    out.append(buf, k);
  }
  return out;
}

std::string all_bytes() {
  std::string s;
  for (int i = 0; i < 256; ++i) s += static_cast<char>(i);
  return s;
}

TEST(PtySerial, BytesPassUnchangedBothWays) {
  Pty pty;
  SerialPort port(pty.slave_path());
  EXPECT_TRUE(pty.connected());
  // No CR/LF translation in either direction.
  port.write("hello\r\n");
  EXPECT_EQ(read_exactly(pty, 7), "hello\r\n");
  pty.write("a\nb\r");
  EXPECT_EQ(read_exactly(port, 4), "a\nb\r");
  // Every byte value, including 0x18 (Ctrl-X), Ctrl-C, Ctrl-D, XON/XOFF, Ctrl-Z and DEL.
  const std::string all = all_bytes();
  port.write(all);
  EXPECT_EQ(read_exactly(pty, all.size()), all);
  pty.write(all);
  EXPECT_EQ(read_exactly(port, all.size()), all);
  // No echo: had the slave echoed what the master wrote, the master would read it before Z.
  port.write("Z");
  EXPECT_EQ(read_exactly(pty, 1), "Z");
  // ... and had it echoed the client's bytes, the client would read them before Y.
  pty.write("Y");
  EXPECT_EQ(read_exactly(port, 1), "Y");
}

TEST(PtySerial, TheClientPortIsRaw8N1At115200) {
  Pty pty;
  SerialPort port(pty.slave_path());
  EXPECT_EQ(port.baud(), 115200);
  termios t{};
  ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B115200));
  EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B115200));
  EXPECT_EQ(t.c_lflag & (ECHO | ECHONL | ICANON | ISIG | IEXTEN), 0u);
  EXPECT_EQ(t.c_iflag & (ICRNL | INLCR | IGNCR | IXON | IXOFF | ISTRIP), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
}

TEST(PtySerial, BaudIsConfigurable) {
  Pty pty;
  SerialPort port(pty.slave_path(), {.baud = 9600});
  termios t{};
  ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B9600));
  EXPECT_EQ(port.baud(), 9600);
  EXPECT_TRUE(baud_supported(115200));
  EXPECT_FALSE(baud_supported(12345));
  port.close();
  try {
    SerialPort bad(pty.slave_path(), {.baud = 12345});
    FAIL() << "opened at 12345 baud";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.status(), Status::InvalidArgument);
    EXPECT_EQ(e.kind(), LinkError::Kind::Refused);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("baud rate 12345 for serial port " + pty.slave_path() +
                             " is not a standard rate (1200, 2400,",
                         0),
              0u)
        << what;
  }
}

class TempDir : public testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/tendril-link-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// The message of the LinkError that `f` throws, checking its kind.
template <typename F>
std::string error_text(F f, LinkError::Kind kind) {
  try {
    f();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no LinkError";
  return "";
}

using SerialPortOpen = TempDir;

TEST_F(SerialPortOpen, ErrorsNameThePathAndTheReason) {
  const std::string missing = path("ttyACM9");
  EXPECT_EQ(error_text([&] { SerialPort p(missing); }, LinkError::Kind::Io),
            "cannot open serial port " + missing + ": No such file or directory");
  const std::string file = path("plain");
  std::ofstream(file) << "not a tty\n";
  EXPECT_EQ(error_text([&] { SerialPort p(file); }, LinkError::Kind::Io),
            "cannot open serial port " + file + ": not a terminal device");
  EXPECT_EQ(error_text([&] { SerialPort p(dir_.string()); }, LinkError::Kind::Io),
            "cannot open serial port " + dir_.string() + ": Is a directory");
  EXPECT_EQ(error_text([&] { SerialPort p("/dev/null"); }, LinkError::Kind::Io),
            "cannot open serial port /dev/null: not a terminal device");
}

TEST(Pty, ConnectedFollowsClientsComingAndGoing) {
  Pty pty;
  char buf[16];
  EXPECT_FALSE(pty.connected());  // before any client
  EXPECT_EQ(pty.read(buf, sizeof buf, 10ms), 0u);
  for (int i = 0; i < 20; ++i) {
    {
      SerialPort port(pty.slave_path());
      EXPECT_TRUE(pty.connected()) << "client " << i;
      const std::string msg = "client " + std::to_string(i) + "\n";
      port.write(msg);
      EXPECT_EQ(read_exactly(pty, msg.size()), msg);
      pty.write("back\n");
      EXPECT_EQ(read_exactly(port, 5), "back\n");
    }
    EXPECT_FALSE(pty.connected()) << "after client " << i;
    EXPECT_EQ(pty.read(buf, sizeof buf, 10ms), 0u);  // a hang-up is not an error here
  }
}

TEST(Pty, OutputWithoutAClientIsDropped) {
  Pty pty;
  pty.write("stale 1\n");
  EXPECT_EQ(pty.try_write("stale 2\n", 8), 8u);
  // A bare open, without the flush SerialPort does, to see what the pty itself kept.
  FdStream raw(open(pty.slave_path().c_str(), O_RDWR | O_NOCTTY), "raw slave");
  pty.write("fresh\n");
  EXPECT_EQ(read_exactly(raw, 6), "fresh\n");
}

TEST(PtySerial, ANewClientDoesNotSeeOutputTheLastOneLeftUnread) {
  Pty pty;
  {
    SerialPort first(pty.slave_path());
    pty.write("for the first client\n");
  }
  SerialPort second(pty.slave_path());
  pty.write("fresh\n");
  EXPECT_EQ(read_exactly(second, 6), "fresh\n");
}

TEST(Pty, TheClientSeesTheServerHangUp) {
  auto pty = std::make_unique<Pty>();
  const std::string slave = pty->slave_path();
  SerialPort port(slave);
  pty.reset();
  char buf[16];
  const std::string what =
      error_text([&] { port.read(buf, sizeof buf, 5s); }, LinkError::Kind::HungUp);
  EXPECT_EQ(what, slave + ": the other end closed the line (during read)");
}

// Whether a process without CAP_SYS_ADMIN (which overrides TIOCEXCL) can open `path`:
// 0 if it can, else the errno of its open().
int unprivileged_open_errno(const std::string& path) {
  const pid_t pid = fork();
  if (pid == 0) {
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[2]{};
    if (syscall(SYS_capget, &header, data) != 0) _exit(100);
    for (auto& d : data) {
      d.effective &= ~(1u << CAP_SYS_ADMIN);
      d.permitted &= ~(1u << CAP_SYS_ADMIN);
    }
    if (syscall(SYS_capset, &header, data) != 0) _exit(101);
    const int fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    _exit(fd >= 0 ? 0 : errno);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(PtySerial, AnOpenPortIsExclusiveAndReleasedOnClose) {
  Pty pty;
  {
    SerialPort port(pty.slave_path());
    EXPECT_EQ(unprivileged_open_errno(pty.slave_path()), EBUSY);
  }
  // The flag outlives the descriptor on a pty slave unless the port clears it.
  EXPECT_EQ(unprivileged_open_errno(pty.slave_path()), 0);
  SerialPort shared(pty.slave_path(), {.exclusive = false});
  EXPECT_EQ(unprivileged_open_errno(pty.slave_path()), 0);
}

// A second client is refused even as root (which TIOCEXCL lets through), naming the holder;
// once the first closes, the port is free again.
TEST(PtySerial, ASecondClientIsRefusedNamingWhoHoldsThePort) {
  Pty pty;
  auto first = std::make_unique<SerialPort>(pty.slave_path());
  try {
    SerialPort second(pty.slave_path());
    ADD_FAILURE() << "a second client opened the port";
  } catch (const LinkError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("in use by PID " + std::to_string(getpid())), std::string::npos) << what;
    EXPECT_NE(what.find(pty.slave_path()), std::string::npos) << what;
  }
  first.reset();
  EXPECT_NO_THROW(SerialPort again(pty.slave_path()));
}

using PtyLink = TempDir;

std::string link_target(const std::string& path) {
  std::error_code ec;
  return fs::read_symlink(path, ec).string();
}

TEST_F(PtyLink, PointsAtTheSlaveAndGoesAway) {
  const std::string link = path("arm");
  {
    Pty pty(link);
    EXPECT_EQ(link_target(link), pty.slave_path());
    EXPECT_EQ(pty.link_path(), link);
    EXPECT_EQ(pty.client_path(), link);
    SerialPort port(link);
    port.write("via link\n");
    EXPECT_EQ(read_exactly(pty, 9), "via link\n");
    // Nothing but the link is left in the directory.
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir_)) entries += e.path() == link ? 0 : 1;
    EXPECT_EQ(entries, 0);
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
  Pty plain;
  EXPECT_EQ(plain.link_path(), "");
  EXPECT_EQ(plain.client_path(), plain.slave_path());
}

TEST_F(PtyLink, ReplacesAStaleSymlink) {
  const std::string link = path("arm");
  fs::create_symlink("/dev/pts/does-not-exist", link);
  Pty pty(link);
  EXPECT_EQ(link_target(link), pty.slave_path());
}

TEST_F(PtyLink, RefusesToReplaceAnythingElse) {
  const std::string file = path("notes.txt");
  std::ofstream(file) << "keep me\n";
  const std::string what = error_text([&] { Pty pty(file); }, LinkError::Kind::Refused);
  EXPECT_EQ(what.rfind("refusing to replace " + file + " with a link to /dev/pts/", 0), 0u) << what;
  EXPECT_NE(what.find(": it is a regular file, not a symbolic link"), std::string::npos) << what;
  std::ifstream in(file);
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "keep me");

  const std::string sub = path("sub");
  fs::create_directory(sub);
  EXPECT_NE(error_text([&] { Pty pty(sub); }, LinkError::Kind::Refused)
                .find("it is a directory, not a symbolic link"),
            std::string::npos);
  EXPECT_TRUE(fs::is_directory(sub));
}

TEST_F(PtyLink, LeavesALinkSomeoneElseRepointed) {
  const std::string link = path("arm");
  {
    Symlink ours(link, "/dev/pts/ours");
    EXPECT_EQ(link_target(link), "/dev/pts/ours");
    fs::remove(link);
    fs::create_symlink("/dev/pts/theirs", link);
  }
  EXPECT_EQ(link_target(link), "/dev/pts/theirs");
}

TEST_F(PtyLink, AMissingDirectoryIsAnIoError) {
  const std::string link = path("no/such/dir/arm");
  EXPECT_EQ(error_text([&] { Symlink s(link, "/dev/pts/1"); }, LinkError::Kind::Io),
            "cannot create the link " + link + " -> /dev/pts/1: No such file or directory");
}

}  // namespace
}  // namespace tendril::link
