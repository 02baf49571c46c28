// SocketCanBus: checks, bind, the kernel's bit rate, frames in and out (socketcan_bus.hpp).
#include "tendril/can/socketcan_bus.hpp"

// glibc's <net/if.h> before the kernel's headers, which then leave its definitions alone.
#include <net/if.h>
#include <net/if_arp.h>
// (keep the order)
#include <linux/can.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "tendril/link/link_error.hpp"

namespace tendril::can {
namespace {

using Clock = std::chrono::steady_clock;

// The `ip` command that brings the interface up at `bitrate`.
std::string ip_up(const std::string& interface, std::uint32_t bitrate) {
  return "`ip link set " + interface + " up type can bitrate " + std::to_string(bitrate) + "`";
}

// A descriptor closed when it goes out of scope.
struct Fd {
  int fd;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
};

// One netlink attribute: its type (flags masked off) and payload.
struct Attr {
  std::uint16_t type;
  const std::uint8_t* data;
  std::size_t len;
};

// Calls `f` for each attribute in [p, p + len); stops at a truncated one.
template <typename F>
void for_each_attr(const std::uint8_t* p, std::size_t len, F&& f) {
  std::size_t at = 0;
  while (at + sizeof(rtattr) <= len) {
    rtattr a;
    std::memcpy(&a, p + at, sizeof a);
    if (a.rta_len < sizeof(rtattr) || at + a.rta_len > len) return;
    f(Attr{static_cast<std::uint16_t>(a.rta_type & NLA_TYPE_MASK), p + at + RTA_LENGTH(0),
           a.rta_len - RTA_LENGTH(0)});
    at += RTA_ALIGN(a.rta_len);
  }
}

// Asks the kernel for the CAN bit timing of interface `index`; 0 when it has none.
std::uint32_t kernel_bitrate(int index) {
  Fd nl(::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE));
  if (nl.fd < 0) return 0;
  struct {
    nlmsghdr h;
    ifinfomsg i;
  } req{};
  req.h.nlmsg_len = sizeof req;
  req.h.nlmsg_type = RTM_GETLINK;
  req.h.nlmsg_flags = NLM_F_REQUEST;
  req.h.nlmsg_seq = 1;
  req.i.ifi_family = AF_UNSPEC;
  req.i.ifi_index = index;
  if (::send(nl.fd, &req, sizeof req, 0) != static_cast<ssize_t>(sizeof req)) return 0;
  pollfd pfd{nl.fd, POLLIN, 0};
  if (::poll(&pfd, 1, 500) <= 0) return 0;
  alignas(nlmsghdr) std::uint8_t buf[16384];
  const ssize_t n = ::recv(nl.fd, buf, sizeof buf, 0);
  if (n <= 0) return 0;
  return can_bitrate_from_netlink(buf, static_cast<std::size_t>(n));
}

}  // namespace

std::uint32_t can_bitrate_from_netlink(const void* msg, std::size_t len) {
  const auto* p = static_cast<const std::uint8_t*>(msg);
  if (len < NLMSG_LENGTH(sizeof(ifinfomsg))) return 0;
  nlmsghdr h;
  std::memcpy(&h, p, sizeof h);
  if (h.nlmsg_type != RTM_NEWLINK || h.nlmsg_len > len || h.nlmsg_len < NLMSG_LENGTH(sizeof(ifinfomsg)))
    return 0;
  const std::size_t attrs_at = NLMSG_LENGTH(0) + NLMSG_ALIGN(sizeof(ifinfomsg));
  if (attrs_at > h.nlmsg_len) return 0;
  std::uint32_t bitrate = 0;
  for_each_attr(p + attrs_at, h.nlmsg_len - attrs_at, [&](const Attr& a) {
    if (a.type != IFLA_LINKINFO) return;
    for_each_attr(a.data, a.len, [&](const Attr& info) {
      if (info.type != IFLA_INFO_DATA) return;
      for_each_attr(info.data, info.len, [&](const Attr& can) {
        if (can.type != IFLA_CAN_BITTIMING || can.len < sizeof(can_bittiming)) return;
        can_bittiming bt;
        std::memcpy(&bt, can.data, sizeof bt);
        bitrate = bt.bitrate;
      });
    });
  });
  return bitrate;
}

SocketCanBus::SocketCanBus(const std::string& interface, std::uint32_t bitrate)
    : interface_(interface), name_("socketcan " + interface), bitrate_(bitrate) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw BusError(name_ + ": not an interface name (1 to " + std::to_string(IFNAMSIZ - 1) +
                   " characters)");
  }
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    throw BusError(name_ + ": no such CAN interface (is the can module loaded and the link up? " +
                   ip_up(interface, bitrate) + ")");
  }
  {
    // Type and state, asked on an ordinary socket (a PF_CAN one may not exist).
    Fd any(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, interface.c_str(), interface.size() + 1);
    if (any.fd >= 0 && ::ioctl(any.fd, SIOCGIFHWADDR, &ifr) == 0 &&
        ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
      throw BusError(name_ + ": " + interface +
                     " is not a CAN interface (ip link show lists CAN interfaces as link/can)");
    }
    if (any.fd >= 0 && ::ioctl(any.fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
      throw BusError(name_ + ": the interface is down (" + ip_up(interface, bitrate) + ")");
    }
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    throw BusError(name_ + ": cannot open a CAN socket: " + link::errno_text(err) +
                   (err == EAFNOSUPPORT ? " (this kernel has no SocketCAN: modprobe can_raw)" : ""));
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    fail("bind", err);
  }
  if (const std::uint32_t k = kernel_bitrate(static_cast<int>(index)); k != 0) {
    bitrate_ = k;
    bitrate_from_kernel_ = true;
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

void SocketCanBus::fail(const std::string& what, int err) const {
  std::string why = link::errno_text(err);
  if (err == ENETDOWN) why += " (the interface went down: " + ip_up(interface_, bitrate_) + ")";
  throw BusError(name_ + ": " + what + " failed: " + why);
}

bool SocketCanBus::send(const Frame& f) {
  if (f.dlc > canopen::k_max_dlc) return false;
  if (f.id > (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) return false;
  can_frame cf{};
  cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
  cf.len = f.dlc;
  if (!f.rtr) std::memcpy(cf.data, f.data, f.dlc);
  const ssize_t n = ::write(fd_, &cf, sizeof cf);
  if (n == static_cast<ssize_t>(sizeof cf)) return true;
  const int err = n < 0 ? errno : EIO;
  if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS || err == EINTR) return false;
  fail("send", err);
}

RxStatus SocketCanBus::receive(Frame& out, Microseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    can_frame cf{};
    const ssize_t n = ::read(fd_, &cf, sizeof cf);
    if (n < 0) {
      const int err = errno;
      if (err != EAGAIN && err != EWOULDBLOCK && err != EINTR) fail("receive", err);
      const auto left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) return RxStatus::Empty;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
      pollfd pfd{fd_, POLLIN, 0};
      if (::ppoll(&pfd, 1, &ts, nullptr) < 0 && errno != EINTR) fail("poll", errno);
      continue;
    }
    if (n != static_cast<ssize_t>(sizeof cf)) {
      malformed_ = "a read of " + std::to_string(n) + " bytes, a CAN frame is " +
                   std::to_string(sizeof cf);
      return RxStatus::Malformed;
    }
    if (cf.can_id & CAN_ERR_FLAG) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "an error frame (class 0x%08X)", cf.can_id & CAN_ERR_MASK);
      malformed_ = buf;
      return RxStatus::Malformed;
    }
    if (cf.len > canopen::k_max_dlc) {
      malformed_ = "a frame of length " + std::to_string(cf.len) + " above 8";
      return RxStatus::Malformed;
    }
    out = Frame{};
    out.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
    out.rtr = (cf.can_id & CAN_RTR_FLAG) != 0;
    out.id = cf.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    out.dlc = cf.len;
    if (!out.rtr) std::memcpy(out.data, cf.data, cf.len);
    return RxStatus::Frame;
  }
}

}  // namespace tendril::can
