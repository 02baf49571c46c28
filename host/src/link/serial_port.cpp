// SerialPort: open, raw 8N1 at a chosen speed, exclusive, flushed.
#include "tendril/link/serial_port.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

struct Speed {
  int baud;
  speed_t code;
};

constexpr Speed k_speeds[] = {
    {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
    {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
    {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
    {921600, B921600},   {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000},
    {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000},
    {4000000, B4000000},
};

bool speed_code(int baud, speed_t& code) {
  for (const Speed& s : k_speeds) {
    if (s.baud == baud) {
      code = s.code;
      return true;
    }
  }
  return false;
}

std::string supported_list() {
  std::string out;
  for (const Speed& s : k_speeds) out += (out.empty() ? "" : ", ") + std::to_string(s.baud);
  return out;
}

[[noreturn]] void open_failed(const std::string& path, int err) {
  std::string why = errno_text(err);
  if (err == EBUSY) why += " (another program has the port open)";
  if (err == EACCES) why += " (is this user in the 'dialout' group?)";
  throw LinkError(LinkError::Kind::Io, "cannot open serial port " + path + ": " + why);
}

// Who holds the flock on the device open as `fd`: "PID N (command line)" from /proc/locks and
// /proc/N/cmdline, or "" when it cannot be told.
std::string lock_holder(int fd) {
  struct stat st {};
  if (fstat(fd, &st) != 0) return "";
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    // "1: FLOCK  ADVISORY  WRITE 12345 00:05:123 0 EOF"
    std::istringstream in(line);
    std::string n, kind, mode, rw, dev_ino;
    long pid = 0;
    if (!(in >> n >> kind >> mode >> rw >> pid >> dev_ino) || kind != "FLOCK") continue;
    unsigned maj = 0, min = 0;
    unsigned long ino = 0;
    if (std::sscanf(dev_ino.c_str(), "%x:%x:%lu", &maj, &min, &ino) != 3) continue;
    if (ino != st.st_ino || maj != major(st.st_dev) || min != minor(st.st_dev)) continue;
    std::ifstream cmd("/proc/" + std::to_string(pid) + "/cmdline");
    std::string args((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    for (char& c : args) c = c == '\0' ? ' ' : c;
    while (!args.empty() && args.back() == ' ') args.pop_back();
    return "PID " + std::to_string(pid) + (args.empty() ? "" : " (" + args + ")");
  }
  return "";
}

// Opens `path` and configures it; closes it again on any failure. Returns the descriptor.
// Exclusive: TIOCEXCL (which root passes) and an flock, which a second client meets whoever
// it runs as, and which names the program holding the port.
int open_tty(const std::string& path, const SerialOptions& options) {
  speed_t speed{};
  if (!speed_code(options.baud, speed)) {
    throw LinkError(LinkError::Kind::Refused, Status::InvalidArgument,
                    "baud rate " + std::to_string(options.baud) + " for serial port " + path +
                        " is not a standard rate (" + supported_list() + ")");
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) open_failed(path, errno);
  const auto give_up = [&](const std::string& what, int err) {
    ::close(fd);
    throw LinkError(LinkError::Kind::Io,
                    "serial port " + path + ": " + what + " failed: " + errno_text(err));
  };
  if (!isatty(fd)) {
    ::close(fd);
    throw LinkError(LinkError::Kind::Io,
                    "cannot open serial port " + path + ": not a terminal device");
  }
  if (options.exclusive && flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = err == EWOULDBLOCK ? lock_holder(fd) : "";
    ::close(fd);
    if (err != EWOULDBLOCK) {
      throw LinkError(LinkError::Kind::Io,
                      "serial port " + path + ": locking it (flock) failed: " + errno_text(err));
    }
    throw LinkError(LinkError::Kind::Io, "cannot open serial port " + path + ": in use by " +
                                             (holder.empty() ? "another program" : holder));
  }
  if (options.exclusive && ioctl(fd, TIOCEXCL) < 0) give_up("exclusive access (TIOCEXCL)", errno);
  termios t{};
  if (tcgetattr(fd, &t) < 0) give_up("reading the line settings (tcgetattr)", errno);
  cfmakeraw(&t);  // no echo, no canonical mode, no CR/LF mapping, no signals, 8 bits
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);  // no software flow control
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CREAD | CLOCAL;  // 8N1, receiver on, ignore modem lines
  t.c_cc[VMIN] = 0;                   // reads never block (we poll)
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed) < 0 || cfsetospeed(&t, speed) < 0) {
    give_up("setting " + std::to_string(options.baud) + " baud", errno);
  }
  if (tcsetattr(fd, TCSANOW, &t) < 0) give_up("applying the line settings (tcsetattr)", errno);
  if (tcflush(fd, TCIOFLUSH) < 0) give_up("discarding stale bytes (tcflush)", errno);
  return fd;
}

}  // namespace

bool baud_supported(int baud) {
  speed_t code{};
  return speed_code(baud, code);
}

SerialPort::SerialPort(const std::string& path, const SerialOptions& options)
    : FdStream(open_tty(path, options), path), baud_(options.baud), exclusive_(options.exclusive) {}

SerialPort::~SerialPort() {
  SerialPort::close();
}

void SerialPort::close() {
  // The flag outlives the descriptor on a pty slave: without this a later client that is not
  // root could not open the port again.
  if (is_open() && exclusive_) ioctl(fd(), TIOCNXCL);
  FdStream::close();
}

}  // namespace tendril::link
