// FdStream: non-blocking reads and writes with ppoll() timeouts.
#include "tendril/link/fd_stream.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

timespec to_timespec(Nanoseconds t) {
  const long long ns = t.count() < 0 ? 0 : t.count();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}

std::string seconds_text(Nanoseconds t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", std::chrono::duration<double>(t).count());
  return buf;
}

}  // namespace

FdStream::FdStream(int fd, std::string name) : fd_(fd), name_(std::move(name)) {
  if (fd_ < 0) throw LinkError(LinkError::Kind::Io, name_ + ": no file descriptor");
  const int flags = fcntl(fd_, F_GETFL);
  if (flags < 0 || fcntl(fd_, F_SETFL, flags | O_NONBLOCK) < 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    fail("making it non-blocking", err);
  }
}

FdStream::~FdStream() {
  FdStream::close();
}

void FdStream::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void FdStream::hung_up(const char* during) {
  throw LinkError(LinkError::Kind::HungUp,
                  name_ + ": the other end closed the line (during " + during + ")");
}

void FdStream::fail(const std::string& what, int err) const {
  throw LinkError(LinkError::Kind::Io, name_ + ": " + what + " failed: " + errno_text(err));
}

short FdStream::poll_now(short events) const {
  if (fd_ < 0) return 0;
  pollfd p{fd_, events, 0};
  const int r = ::poll(&p, 1, 0);
  return r > 0 ? p.revents : 0;
}

void FdStream::require_open(const char* during) const {
  if (fd_ < 0) {
    throw LinkError(LinkError::Kind::Io, name_ + ": " + during + " on a closed port");
  }
}

std::size_t FdStream::write_some(const void* data, std::size_t n) {
  require_open("write");
  if (n == 0) return 0;
  const ssize_t k = ::write(fd_, data, n);
  if (k >= 0) return static_cast<std::size_t>(k);
  const int err = errno;
  if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) return 0;
  if (err == EIO || err == EPIPE || err == ENXIO) {
    hung_up("write");
    return n;
  }
  fail("write", err);
}

void FdStream::write_all(const void* data, std::size_t n, Nanoseconds timeout) {
  require_open("write");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const char* p = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(fd_, p + done, n - done);
    if (k > 0) {
      done += static_cast<std::size_t>(k);
      continue;
    }
    const int err = k < 0 ? errno : EAGAIN;
    if (err == EIO || err == EPIPE || err == ENXIO) {
      hung_up("write");
      return;
    }
    if (err != EAGAIN && err != EWOULDBLOCK && err != EINTR) fail("write", err);
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= Nanoseconds::zero()) {
      throw LinkError(LinkError::Kind::Timeout,
                      name_ + ": write timed out after " + seconds_text(timeout) + " (" +
                          std::to_string(done) + " of " + std::to_string(n) +
                          " bytes sent; is the other end reading?)");
    }
    pollfd pfd{fd_, POLLOUT, 0};
    const timespec ts = to_timespec(left);
    if (ppoll(&pfd, 1, &ts, nullptr) < 0 && errno != EINTR) fail("poll for writing", errno);
    if ((pfd.revents & (POLLHUP | POLLERR)) != 0 && (pfd.revents & POLLOUT) == 0) {
      hung_up("write");
      return;
    }
  }
}

std::size_t FdStream::read_some(void* buf, std::size_t cap, Nanoseconds timeout) {
  require_open("read");
  pollfd pfd{fd_, POLLIN, 0};
  const timespec ts = to_timespec(timeout);
  const int r = ppoll(&pfd, 1, &ts, nullptr);
  if (r < 0) {
    if (errno == EINTR) return 0;
    fail("poll for reading", errno);
  }
  if (r == 0) return 0;
  if ((pfd.revents & POLLNVAL) != 0) fail("poll for reading", EBADF);
  if ((pfd.revents & POLLIN) != 0) {
    const ssize_t k = ::read(fd_, buf, cap);
    if (k > 0) return static_cast<std::size_t>(k);
    const int err = k == 0 ? 0 : errno;
    if (k < 0 && (err == EAGAIN || err == EWOULDBLOCK || err == EINTR)) return 0;
    if (k < 0 && err != EIO && err != ENXIO) fail("read", err);
    hung_up("read");  // end of file or EIO: the other side is gone
    return 0;
  }
  if ((pfd.revents & (POLLHUP | POLLERR)) != 0) hung_up("read");
  return 0;
}

}  // namespace tendril::link
