// parse_qos() reads back what describe() writes, for every topic's QoS and the edge cases.
#include "swarm/mcap/qos_text.hpp"

#include <gtest/gtest.h>

#include "swarm/dds/topics.hpp"

namespace swarm::mcap {
namespace {

TEST(mcap_qos_text, RoundTripsEveryTopicsQos) {
  for (const auto& t : dds::topics()) {
    SCOPED_TRACE(std::string(t.name));
    auto q = parse_qos(dds::describe(t.qos));
    ASSERT_TRUE(q.has_value()) << dds::describe(t.qos);
    EXPECT_EQ(*q, t.qos);
  }
  dds::Qos q;
  q.depth = 0;
  q.liveliness_lease_s = 2.5;
  q.deadline_s = 0.125;
  EXPECT_EQ(parse_qos(dds::describe(q)), q);
}

TEST(mcap_qos_text, RejectsOtherText) {
  std::string why;
  EXPECT_FALSE(parse_qos("", &why));
  EXPECT_FALSE(parse_qos("reliable", &why));
  EXPECT_FALSE(parse_qos("reliable, volatile, keep-last x", &why));
  EXPECT_NE(why.find("keep-last x"), std::string::npos) << why;
  EXPECT_FALSE(parse_qos("reliable, volatile, keep-last 1, deadline 1", &why));
}

}  // namespace
}  // namespace swarm::mcap
