// SocketCanBus: each refusal when opening names the interface and the fix (this test machine has
// no CAN interface; the frame test runs where vcan0 exists), and the kernel's bit rate read from
// hand-built rtnetlink messages.
#include "tendril/can/socketcan_bus.hpp"

#include <gtest/gtest.h>
#include <net/if.h>
// (after <net/if.h>)
#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

namespace tendril::can {
namespace {

using namespace std::chrono_literals;

std::string error_of(const std::string& interface, std::uint32_t bitrate = 1000000) {
  try {
    SocketCanBus bus(interface, bitrate);
  } catch (const BusError& e) {
    return e.what();
  }
  return "";
}

TEST(SocketCanBus, AMissingInterfaceSaysHowToBringItUp) {
  ASSERT_EQ(if_nametoindex("can0"), 0u) << "this test expects a machine without can0";
  EXPECT_EQ(error_of("can0"),
            "socketcan can0: no such CAN interface (is the can module loaded and the link up? "
            "`ip link set can0 up type can bitrate 1000000`)");
  EXPECT_EQ(error_of("can7", 500000),
            "socketcan can7: no such CAN interface (is the can module loaded and the link up? "
            "`ip link set can7 up type can bitrate 500000`)");
}

TEST(SocketCanBus, AnInterfaceThatIsNotCanIsNamed) {
  ASSERT_NE(if_nametoindex("lo"), 0u);
  EXPECT_EQ(error_of("lo"),
            "socketcan lo: lo is not a CAN interface (ip link show lists CAN interfaces as "
            "link/can)");
}

TEST(SocketCanBus, NamesTheKernelCannotHaveAreRefused) {
  EXPECT_EQ(error_of(""), "socketcan : not an interface name (1 to 15 characters)");
  EXPECT_EQ(error_of("a_very_long_interface_name"),
            "socketcan a_very_long_interface_name: not an interface name (1 to 15 characters)");
}

TEST(SocketCanBus, FramesGoRoundAVirtualBus) {
  if (if_nametoindex("vcan0") == 0) GTEST_SKIP() << "no vcan0 on this machine";
  SocketCanBus a("vcan0", 1000000), b("vcan0", 1000000);
  EXPECT_FALSE(a.bitrate_from_kernel());  // a virtual bus has no bit timing
  EXPECT_EQ(a.bitrate(), 1000000u);
  Frame f{};
  f.id = 0x183;
  f.dlc = 7;
  for (int i = 0; i < 7; ++i) f.data[i] = static_cast<std::uint8_t>(0x10 + i);
  ASSERT_TRUE(a.send(f));
  Frame g{};
  ASSERT_EQ(b.receive(g, 1s), RxStatus::Frame);
  EXPECT_EQ(g.id, 0x183u);
  EXPECT_EQ(g.dlc, 7);
  EXPECT_EQ(g.data[6], 0x16);
  EXPECT_EQ(b.receive(g, 10ms), RxStatus::Empty);
  f.id = 0x800;
  EXPECT_FALSE(a.send(f));
}

// Builds an RTM_NEWLINK message with the attributes of a real CAN interface: IFLA_IFNAME, then
// IFLA_LINKINFO { IFLA_INFO_KIND "can", IFLA_INFO_DATA { IFLA_CAN_STATE, IFLA_CAN_BITTIMING } }.
class LinkMessage {
 public:
  LinkMessage() {
    put(nlmsghdr{});
    ifinfomsg i{};
    i.ifi_index = 4;
    put(i);
  }
  // Appends an attribute; returns its offset (to close a nested one with end()).
  std::size_t begin(std::uint16_t type) {
    const std::size_t at = buf_.size();
    put(rtattr{0, type});
    return at;
  }
  void end(std::size_t at) {
    rtattr a;
    std::memcpy(&a, &buf_[at], sizeof a);
    a.rta_len = static_cast<unsigned short>(buf_.size() - at);
    std::memcpy(&buf_[at], &a, sizeof a);
    while (buf_.size() % 4) buf_.push_back(0);
  }
  template <typename T>
  void attr(std::uint16_t type, const T& v) {
    const std::size_t at = begin(type);
    put(v);
    end(at);
  }
  void attr_string(std::uint16_t type, const char* s) {
    const std::size_t at = begin(type);
    buf_.insert(buf_.end(), s, s + std::strlen(s) + 1);
    end(at);
  }
  std::vector<std::uint8_t> finish(std::uint16_t type = RTM_NEWLINK) {
    nlmsghdr h{};
    h.nlmsg_len = static_cast<std::uint32_t>(buf_.size());
    h.nlmsg_type = type;
    std::memcpy(buf_.data(), &h, sizeof h);
    return buf_;
  }

 private:
  template <typename T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof v);
  }
  std::vector<std::uint8_t> buf_;
};

std::vector<std::uint8_t> can_link(std::uint32_t bitrate, bool with_data = true) {
  LinkMessage m;
  m.attr_string(IFLA_IFNAME, "can0");
  const std::size_t info = m.begin(IFLA_LINKINFO | NLA_F_NESTED);
  m.attr_string(IFLA_INFO_KIND, "can");
  if (with_data) {
    const std::size_t data = m.begin(IFLA_INFO_DATA | NLA_F_NESTED);
    m.attr(IFLA_CAN_STATE, std::uint32_t{0});
    can_bittiming bt{};
    bt.bitrate = bitrate;
    bt.sample_point = 875;
    m.attr(IFLA_CAN_BITTIMING, bt);
    m.end(data);
  }
  m.end(info);
  m.attr(IFLA_MTU, std::uint32_t{16});
  return m.finish();
}

TEST(SocketCanBitrate, ReadFromTheLinkInfoOfACanInterface) {
  const std::vector<std::uint8_t> m = can_link(500000);
  EXPECT_EQ(can_bitrate_from_netlink(m.data(), m.size()), 500000u);
  const std::vector<std::uint8_t> m2 = can_link(1000000);
  EXPECT_EQ(can_bitrate_from_netlink(m2.data(), m2.size()), 1000000u);
}

TEST(SocketCanBitrate, NoneForVirtualInterfacesOtherMessagesAndTruncations) {
  const std::vector<std::uint8_t> vcan = can_link(0, false);
  EXPECT_EQ(can_bitrate_from_netlink(vcan.data(), vcan.size()), 0u);
  LinkMessage other;
  other.attr_string(IFLA_IFNAME, "eth0");
  const std::vector<std::uint8_t> eth = other.finish();
  EXPECT_EQ(can_bitrate_from_netlink(eth.data(), eth.size()), 0u);
  const std::vector<std::uint8_t> error = can_link(500000);
  std::vector<std::uint8_t> as_error = error;
  nlmsghdr h;
  std::memcpy(&h, as_error.data(), sizeof h);
  h.nlmsg_type = NLMSG_ERROR;
  std::memcpy(as_error.data(), &h, sizeof h);
  EXPECT_EQ(can_bitrate_from_netlink(as_error.data(), as_error.size()), 0u);
  // Every truncation of a real message: never a wrong rate, never a read past the end (run
  // under -fsanitize=address to check the latter).
  const std::vector<std::uint8_t> full = can_link(250000);
  for (std::size_t n = 0; n < full.size(); ++n) {
    std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<long>(n));
    const std::uint32_t r = can_bitrate_from_netlink(cut.data(), cut.size());
    EXPECT_EQ(r, 0u) << n << " of " << full.size() << " bytes";
  }
}

}  // namespace
}  // namespace tendril::can
