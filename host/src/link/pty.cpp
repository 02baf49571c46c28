// Pty: posix_openpt/grantpt/unlockpt, raw master, hang-up detection, the stable link.
#include "tendril/link/pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

// The slave's device path for a master.
std::string slave_name(int fd) {
  char name[128];
  if (ptsname_r(fd, name, sizeof name) != 0) {
    throw LinkError(LinkError::Kind::Io, "pseudo-terminal: ptsname failed: " + errno_text(errno));
  }
  return name;
}

// Creates and configures the master; closes it again on any failure. Returns the descriptor.
int open_master() {
  const int fd = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    throw LinkError(LinkError::Kind::Io,
                    "cannot create a pseudo-terminal (posix_openpt): " + errno_text(errno));
  }
  const auto give_up = [&](const char* what, int err) {
    ::close(fd);
    throw LinkError(LinkError::Kind::Io, std::string("cannot create a pseudo-terminal (") + what +
                                             "): " + errno_text(err));
  };
  if (grantpt(fd) < 0) give_up("grantpt", errno);
  if (unlockpt(fd) < 0) give_up("unlockpt", errno);
  char name[128];
  if (ptsname_r(fd, name, sizeof name) != 0) give_up("ptsname", errno);
  termios t{};
  if (tcgetattr(fd, &t) < 0) give_up("tcgetattr", errno);
  cfmakeraw(&t);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  if (tcsetattr(fd, TCSANOW, &t) < 0) give_up("tcsetattr", errno);
  // Open and close the slave once: from then on the master reports POLLHUP while no client
  // has the slave open (a fresh master does not).
  const int slave = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave < 0) give_up("opening the slave", errno);
  ::close(slave);
  return fd;
}

}  // namespace

Pty::Pty(const std::string& link_path)
    : FdStream(open_master(), "pty"), slave_path_(slave_name(fd())) {
  set_name("pty " + slave_path_);
  if (!link_path.empty()) link_ = std::make_unique<Symlink>(link_path, slave_path_);
}

Pty::~Pty() {
  link_.reset();
  FdStream::close();
}

bool Pty::connected() {
  return is_open() && (poll_now(POLLOUT) & POLLHUP) == 0;
}

void Pty::hung_up(const char*) {}  // not an error on this side: a client left

void Pty::write_all(const void* data, std::size_t n, Nanoseconds timeout) {
  if (connected()) FdStream::write_all(data, n, timeout);
}

std::size_t Pty::write_some(const void* data, std::size_t n) {
  return connected() ? FdStream::write_some(data, n) : n;
}

}  // namespace tendril::link
