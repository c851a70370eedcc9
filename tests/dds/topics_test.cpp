// The topic table: each entry's type and scope are consistent, and per-instance topics name
// their partitions as readers and writers expect ("vehicle/3").
#include <gtest/gtest.h>

#include <set>

#include "swarm/dds/participant.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::dds {
namespace {

TEST(Topics, NamesAreUniqueAndScopesConsistent) {
  std::set<std::string_view> names;
  for (const auto& t : topics()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    ASSERT_NE(t.type, nullptr) << t.name;
    if (t.instance_partition.empty()) continue;
    // The partition is the key read as a number: one integer key of at most 8 bytes.
    EXPECT_TRUE(t.type->keyed) << t.name;
    EXPECT_GT(t.type->key_bytes, 0u) << t.name;
    EXPECT_LE(t.type->key_bytes, 8u) << t.name;
    EXPECT_FALSE(t.per_team) << t.name << ": per team and per instance";
  }
}

TEST(Topics, PerVehicleTopicsHaveAPartitionPerVehicle) {
  const auto* pose = find_topic(topic::kMocapPose);
  const auto* det = find_topic(topic::kDetections);
  ASSERT_TRUE(pose && det);
  msg::VehiclePose p;
  p.vehicle_id = 3;
  msg::Detections d;
  d.observer_id = 300;
  EXPECT_EQ(instance_partition(*pose, instance_of(p)), "vehicle/3");
  EXPECT_EQ(instance_partition(*det, instance_of(d)), "vehicle/300");
  EXPECT_EQ(instance_partition_pattern(*pose), "vehicle/*");
  EXPECT_TRUE(find_topic(topic::kPerceptionPose)->instance_partition == pose->instance_partition);
  EXPECT_TRUE(find_topic(topic::kAgentState)->per_team);
  EXPECT_TRUE(find_topic(topic::kVelocityCmd)->instance_partition.empty());  // the bridge reads them all
}

}  // namespace
}  // namespace swarm::dds
