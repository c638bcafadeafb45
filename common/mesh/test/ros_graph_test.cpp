// The ROS 2 graph announcement (ros_graph.hpp) and the CDR helpers (cdr.hpp), without DDS
// traffic: node names from participant names, the rmw_dds_common layout on the wire, and a
// sample's bytes back into the same sample.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "orcamesh/mesh/cdr.hpp"
#include "orcamesh/mesh/messages.hpp"
#include "orcamesh/mesh/ros_graph.hpp"

namespace orcamesh::mesh {
namespace {

using rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType;

ros_graph::Guid guid(std::uint8_t first, std::uint8_t last) {
  ros_graph::Guid g{};
  g.front() = first;
  g.back() = last;
  return g;
}

TEST(RosGraph, AParticipantNameIsANodeInItsNamespace) {
  const auto n = ros_graph::node_of("drone1/detector");
  EXPECT_EQ(n.node_namespace, "/drone1");
  EXPECT_EQ(n.node_name, "detector");
  EXPECT_EQ(ros_graph::node_of("world/groundtruth_logger").node_namespace, "/world");
  EXPECT_EQ(ros_graph::node_of("tool").node_namespace, "/");
  EXPECT_THROW(ros_graph::node_of("drone1/"), std::invalid_argument);
  EXPECT_THROW(ros_graph::node_of("/detector"), std::invalid_argument);
  EXPECT_THROW(ros_graph::node_of(""), std::invalid_argument);
}

TEST(RosGraph, TheAnnouncementHasRmwDdsCommonsTypeNameAndLayout) {
  EXPECT_EQ(std::string(ParticipantEntitiesInfoPubSubType().getName()),
            "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  const auto info = ros_graph::entities_info(guid(0x01, 0xc1), ros_graph::node_of("drone1/detector"),
                                             {guid(0x02, 0x04), guid(0x02, 0x07)}, {guid(0x03, 0x03)});
  const std::vector<std::uint8_t> b = to_cdr<ParticipantEntitiesInfoPubSubType>(info);
  // Plain CDR, little endian; then Gid gid: 16 octets, no length (char[16]).
  ASSERT_GE(b.size(), 64u);
  EXPECT_EQ((std::vector<std::uint8_t>(b.begin(), b.begin() + 4)), (std::vector<std::uint8_t>{0, 1, 0, 0}));
  EXPECT_EQ(b[4], 0x01);
  EXPECT_EQ(b[19], 0xc1);
  // node_entities_info_seq: one node; node_namespace "/drone1" (length 8 with its NUL).
  EXPECT_EQ((std::vector<std::uint8_t>(b.begin() + 20, b.begin() + 28)),
            (std::vector<std::uint8_t>{1, 0, 0, 0, 8, 0, 0, 0}));
  EXPECT_EQ(std::memcmp(b.data() + 28, "/drone1", 8), 0);
  EXPECT_EQ((std::vector<std::uint8_t>(b.begin() + 36, b.begin() + 40)), (std::vector<std::uint8_t>{9, 0, 0, 0}));
  EXPECT_EQ(std::memcmp(b.data() + 40, "detector", 9), 0);
  // reader_gid_seq (aligned to 4 after the name): 2 GIDs of 16 octets, then writer_gid_seq: 1.
  EXPECT_EQ((std::vector<std::uint8_t>(b.begin() + 52, b.begin() + 56)), (std::vector<std::uint8_t>{2, 0, 0, 0}));
  EXPECT_EQ(b[56], 0x02);
  EXPECT_EQ(b[71], 0x04);
  EXPECT_EQ((std::vector<std::uint8_t>(b.begin() + 88, b.begin() + 92)), (std::vector<std::uint8_t>{1, 0, 0, 0}));
  EXPECT_EQ(b.size(), 92u + 16u);
}

TEST(Cdr, ASampleDecodesFromItsBytesToTheSameSampleAndForeignBytesAreRefused) {
  const auto info = ros_graph::entities_info(guid(7, 9), ros_graph::node_of("world/sim"), {}, {guid(1, 2)});
  const auto bytes = to_cdr<ParticipantEntitiesInfoPubSubType>(info);
  rmw_dds_common::msg::ParticipantEntitiesInfo back;
  ASSERT_TRUE(from_cdr<ParticipantEntitiesInfoPubSubType>(bytes, back));
  EXPECT_TRUE(back == info);
  EXPECT_EQ(to_cdr<ParticipantEntitiesInfoPubSubType>(back), bytes);
  // Truncated: refused, and a default sample, never half of one.
  const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + 30);
  EXPECT_FALSE(from_cdr<ParticipantEntitiesInfoPubSubType>(cut, back));
  EXPECT_TRUE(back == rmw_dds_common::msg::ParticipantEntitiesInfo());
  EXPECT_FALSE(from_cdr<ParticipantEntitiesInfoPubSubType>({}, back));
}

}  // namespace
}  // namespace orcamesh::mesh
