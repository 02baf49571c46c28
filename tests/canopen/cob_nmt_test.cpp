// COB-IDs of the predefined connection set, NMT commands, heartbeats and SYNC (CiA 301):
// identifiers and bytes against hand-computed frames, and malformed frames refused.
#include <gtest/gtest.h>

#include "frames.hpp"
#include "tendril/canopen/cob_id.hpp"
#include "tendril/canopen/nmt.hpp"

namespace tendril::canopen {
namespace {

using test::frame;
using test::frames_equal;

TEST(CobId, EveryServiceOfNodeThreeHasItsPredefinedIdentifier) {
  EXPECT_EQ(cob_id(k_cob_emcy, 3), 0x083);
  EXPECT_EQ(cob_id(k_cob_tpdo1, 3), 0x183);
  EXPECT_EQ(cob_id(k_cob_rpdo1, 3), 0x203);
  EXPECT_EQ(cob_id(k_cob_tpdo2, 3), 0x283);
  EXPECT_EQ(cob_id(k_cob_rpdo2, 3), 0x303);
  EXPECT_EQ(cob_id(k_cob_sdo_tx, 3), 0x583);
  EXPECT_EQ(cob_id(k_cob_sdo_rx, 3), 0x603);
  EXPECT_EQ(cob_id(k_cob_heartbeat, 3), 0x703);
  EXPECT_EQ(cob_id(k_cob_heartbeat, 127), 0x77F);
}

TEST(CobId, ServiceAndNodeRoundTripForEveryNodeAndService) {
  struct Row {
    u16 base;
    Service s;
  };
  const Row rows[] = {{k_cob_emcy, Service::Emcy},          {k_cob_tpdo1, Service::Tpdo1},
                      {k_cob_rpdo1, Service::Rpdo1},        {k_cob_tpdo2, Service::Tpdo2},
                      {k_cob_rpdo2, Service::Rpdo2},        {k_cob_tpdo3, Service::Tpdo3},
                      {k_cob_rpdo3, Service::Rpdo3},        {k_cob_tpdo4, Service::Tpdo4},
                      {k_cob_rpdo4, Service::Rpdo4},        {k_cob_sdo_tx, Service::SdoResponse},
                      {k_cob_sdo_rx, Service::SdoRequest}, {k_cob_heartbeat, Service::Heartbeat}};
  for (const Row& r : rows) {
    for (int n = 1; n <= k_max_node; ++n) {
      const u16 id = cob_id(r.base, static_cast<u8>(n));
      EXPECT_EQ(service_of(id), r.s) << std::hex << id;
      EXPECT_EQ(node_of(id), n);
      EXPECT_EQ(function_of(id), r.base);
    }
    // Node 0 is no node: the bare base of a per-node service is not that service.
    EXPECT_EQ(service_of(r.base), r.base == k_cob_emcy ? Service::Sync : Service::Unknown)
        << std::hex << r.base;
  }
}

TEST(CobId, BroadcastServicesAndIdentifiersOutsideTheSet) {
  EXPECT_EQ(service_of(0x000u), Service::Nmt);
  EXPECT_EQ(service_of(0x080u), Service::Sync);
  EXPECT_EQ(service_of(0x100u), Service::Time);
  EXPECT_EQ(service_of(0x101u), Service::Unknown);  // TIME has no per-node identifiers
  EXPECT_EQ(service_of(0x001u), Service::Unknown);  // NMT function code with a node id
  EXPECT_EQ(service_of(0x7E4u), Service::Unknown);  // LSS response
  EXPECT_EQ(service_of(0x7E5u), Service::Unknown);  // LSS request
  EXPECT_EQ(service_of(0x780u), Service::Unknown);
  EXPECT_EQ(service_of(0x7FFu), Service::Unknown);
  EXPECT_EQ(service_of(0x800u), Service::Unknown);  // not an 11-bit identifier
  Frame ext = frame(0x183, {0});
  ext.extended = true;
  EXPECT_EQ(service_of(ext), Service::Unknown);
  EXPECT_EQ(service_of(frame(0x183, {0})), Service::Tpdo1);
  EXPECT_STREQ(service_name(Service::SdoResponse), "sdo response");
  EXPECT_STREQ(service_name(Service::Unknown), "unknown");
}

TEST(Nmt, StartNodeThreeIsTwoBytesOnIdentifierZero) {
  EXPECT_TRUE(frames_equal(nmt::command_frame(nmt::Command::Start, 3), frame(0x000, {0x01, 0x03})));
  EXPECT_TRUE(frames_equal(nmt::command_frame(nmt::Command::EnterPreOperational, nmt::k_all_nodes),
                           frame(0x000, {0x80, 0x00})));
  EXPECT_TRUE(
      frames_equal(nmt::command_frame(nmt::Command::ResetNode, 6), frame(0x000, {0x81, 0x06})));
}

TEST(Nmt, CommandsRoundTrip) {
  const nmt::Command cmds[] = {nmt::Command::Start, nmt::Command::Stop,
                               nmt::Command::EnterPreOperational, nmt::Command::ResetNode,
                               nmt::Command::ResetCommunication};
  for (nmt::Command c : cmds) {
    for (int n = 0; n <= k_max_node; ++n) {
      nmt::Command got{};
      u8 node = 0xFF;
      ASSERT_EQ(nmt::decode_command(nmt::command_frame(c, static_cast<u8>(n)), got, node),
                Status::Ok);
      EXPECT_EQ(got, c);
      EXPECT_EQ(node, n);
    }
  }
  EXPECT_TRUE(nmt::addresses(nmt::k_all_nodes, 5));
  EXPECT_TRUE(nmt::addresses(5, 5));
  EXPECT_FALSE(nmt::addresses(4, 5));
}

TEST(Nmt, MalformedCommandsAreRefused) {
  nmt::Command c{};
  u8 node = 0;
  EXPECT_EQ(nmt::decode_command(frame(0x000, {0x01}), c, node), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_command(frame(0x000, {0x01, 0x03, 0x00}), c, node),
            Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_command(frame(0x000, {0x03, 0x03}), c, node), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_command(frame(0x000, {0x01, 0x80}), c, node), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_command(frame(0x001, {0x01, 0x01}), c, node), Status::MalformedFrame);
  Frame rtr = frame(0x000, {0x01, 0x03});
  rtr.rtr = true;
  EXPECT_EQ(nmt::decode_command(rtr, c, node), Status::MalformedFrame);
}

TEST(Nmt, HeartbeatsAndBootUp) {
  EXPECT_TRUE(frames_equal(nmt::heartbeat_frame(3, nmt::State::Operational), frame(0x703, {0x05})));
  EXPECT_TRUE(frames_equal(nmt::heartbeat_frame(6, nmt::State::BootUp), frame(0x706, {0x00})));
  EXPECT_TRUE(
      frames_equal(nmt::heartbeat_frame(1, nmt::State::PreOperational), frame(0x701, {0x7F})));

  u8 node = 0;
  nmt::State s{};
  ASSERT_EQ(nmt::decode_heartbeat(frame(0x704, {0x04}), node, s), Status::Ok);
  EXPECT_EQ(node, 4);
  EXPECT_EQ(s, nmt::State::Stopped);
  // Node guarding's toggle bit is ignored.
  ASSERT_EQ(nmt::decode_heartbeat(frame(0x702, {0x85}), node, s), Status::Ok);
  EXPECT_EQ(node, 2);
  EXPECT_EQ(s, nmt::State::Operational);
  EXPECT_STREQ(nmt::state_name(s), "operational");
}

TEST(Nmt, MalformedHeartbeatsAreRefused) {
  u8 node = 0;
  nmt::State s{};
  EXPECT_EQ(nmt::decode_heartbeat(frame(0x703, {}), node, s), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_heartbeat(frame(0x703, {0x05, 0x00}), node, s), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_heartbeat(frame(0x703, {0x06}), node, s), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_heartbeat(frame(0x700, {0x05}), node, s), Status::MalformedFrame);
  EXPECT_EQ(nmt::decode_heartbeat(frame(0x183, {0x05}), node, s), Status::MalformedFrame);
  Frame rtr = frame(0x703, {});
  rtr.rtr = true;
  rtr.dlc = 1;
  EXPECT_EQ(nmt::decode_heartbeat(rtr, node, s), Status::MalformedFrame);
}

TEST(Nmt, SyncIsAnEmptyFrameOnIdentifier0x080) {
  EXPECT_TRUE(frames_equal(nmt::sync_frame(), frame(0x080, {})));
  EXPECT_TRUE(nmt::is_sync(frame(0x080, {})));
  EXPECT_TRUE(nmt::is_sync(frame(0x080, {17})));  // with a sync counter
  EXPECT_FALSE(nmt::is_sync(frame(0x080, {1, 2})));
  EXPECT_FALSE(nmt::is_sync(frame(0x081, {})));  // EMCY of node 1
  Frame rtr = frame(0x080, {});
  rtr.rtr = true;
  EXPECT_FALSE(nmt::is_sync(rtr));
}

}  // namespace
}  // namespace tendril::canopen
