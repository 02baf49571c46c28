// A CAN bus on a Linux SocketCAN interface (can0, a PCAN-USB or candleLight adapter, a CAN hat;
// vcan0 for a virtual bus): a raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to the interface.
//
// The interface is configured outside the program, once per boot:
//   ip link set can0 up type can bitrate 1000000
// Opening checks, in order, and throws BusError with a sentence naming the interface and the fix:
// the name exists, it is a CAN interface, the link is up, the kernel has SocketCAN (the can and
// can_raw modules), the socket binds. The bit rate is read from the kernel (rtnetlink,
// IFLA_CAN_BITTIMING); a virtual interface has none, and then the constructor's bit rate is
// taken as given.
//
// send() never blocks: false when the interface's transmit queue is full (ENOBUFS, EAGAIN).
// receive() waits on the socket (the wall clock); a short read or a frame longer than 8 bytes is
// Malformed. The interface going down throws BusError.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "tendril/can/bus.hpp"

namespace tendril::can {

class SocketCanBus final : public Bus {
 public:
  // Opens `interface` ("can0"); `bitrate` (bit/s) is used when the kernel does not report one.
  explicit SocketCanBus(const std::string& interface, std::uint32_t bitrate = 1000000);
  ~SocketCanBus() override;

  bool send(const Frame& f) override;
  RxStatus receive(Frame& out, Microseconds timeout) override;
  const std::string& malformed_text() const override { return malformed_; }
  const std::string& name() const override { return name_; }
  std::uint32_t bitrate() const override { return bitrate_; }

  // True when bitrate() came from the kernel, false when it is the constructor's.
  bool bitrate_from_kernel() const { return bitrate_from_kernel_; }

 private:
  [[noreturn]] void fail(const std::string& what, int err) const;

  int fd_ = -1;
  std::string interface_;
  std::string name_;
  std::string malformed_;
  std::uint32_t bitrate_;
  bool bitrate_from_kernel_ = false;
};

// The bit rate (bit/s) in an rtnetlink RTM_NEWLINK message of `len` bytes: IFLA_LINKINFO /
// IFLA_INFO_DATA / IFLA_CAN_BITTIMING. 0 when the message has none (a virtual CAN interface, not
// a CAN interface, an error reply) or is truncated; never reads outside the message.
std::uint32_t can_bitrate_from_netlink(const void* msg, std::size_t len);

}  // namespace tendril::can
