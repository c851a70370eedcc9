// Version checks on the wire (issue #15): every participant announces its version and IDL hash
// in USER_DATA; a reader drops the samples of a participant whose IDL hash differs (counted as
// refused) and keeps those of its own build; peers() lists both with what they announced.
// On both vendors.
#include <gtest/gtest.h>

#include <thread>

#include "support/dds_helpers.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm {
namespace {

using dds::Backend;
using namespace std::chrono_literals;

class Version : public ::testing::TestWithParam<Backend> {};

TEST_P(Version, AParticipantWithAnotherIdlIsNamedAndItsSamplesAreNotRead) {
  const int domain = GetParam() == Backend::fastdds ? 226 : 227;
  auto reader_p = dds::Participant::create(test::options(GetParam(), domain, "reader"));
  auto same_p = dds::Participant::create(test::options(GetParam(), domain, "same-build"));
  auto other_options = test::options(GetParam(), domain, "other-build");
  other_options.idl_hash = "ffffffffffffffff";
  auto other_p = dds::Participant::create(other_options);

  dds::EndpointOptions eo;
  eo.qos = dds::qos::state();
  auto reader = reader_p.raw_reader("test/version", msg::type_support<msg::SimClock>(), eo);
  auto same = same_p.writer<msg::SimClock>("test/version", eo);
  auto other = other_p.writer<msg::SimClock>("test/version", eo);
  ASSERT_TRUE(same.wait_matched(1, 10s));
  ASSERT_TRUE(other.wait_matched(1, 10s));  // DDS still matches them: the layer refuses

  // Both announce; the reader's view names the other build.
  ASSERT_TRUE(test::eventually([&] { return reader_p.peers().size() >= 2; }, 10s));
  int compatible = 0, refused = 0;
  for (const auto& p : reader_p.peers()) {
    EXPECT_TRUE(p.swarm);
    EXPECT_FALSE(p.host.empty());
    EXPECT_EQ(p.version, "0.1.0");
    if (p.name == "same-build") {
      ++compatible;
      EXPECT_TRUE(p.compatible);
      EXPECT_EQ(p.idl_hash, msg::idl_hash());
    }
    if (p.name == "other-build") {
      ++refused;
      EXPECT_FALSE(p.compatible);
      EXPECT_EQ(p.idl_hash, "ffffffffffffffff");
    }
  }
  EXPECT_EQ(compatible, 1);
  EXPECT_EQ(refused, 1);

  msg::SimClock from_other{};
  from_other.tick = 666;
  msg::SimClock from_same{};
  from_same.tick = 7;
  // The other build's samples first: the reader must skip them and deliver only ours.
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(other.write(from_other));
  ASSERT_TRUE(test::eventually(
      [&] {
        reader.wait(1ms);  // (takes what arrived: the refused samples are counted and dropped)
        return reader.stats().refused >= 1;
      },
      10s));
  ASSERT_TRUE(same.write(from_same));
  std::vector<std::uint8_t> cdr;
  std::vector<std::uint32_t> ticks;
  ASSERT_TRUE(test::eventually(
      [&] {
        while (reader.take_cdr(cdr)) {
          msg::SimClock c{};
          if (msg::type_support<msg::SimClock>().decode(cdr, &c).empty()) ticks.push_back(c.tick);
        }
        return !ticks.empty();
      },
      10s));
  EXPECT_EQ(ticks, std::vector<std::uint32_t>{7});
  EXPECT_GE(reader.stats().refused, 1u);
  EXPECT_NE(reader_p.announcement().find("swarm/1 version=0.1.0 idl=" + std::string(msg::idl_hash())),
            std::string::npos);
}

std::vector<Backend> vendors() {
  std::vector<Backend> v;
  for (auto b : dds::available_backends())
    if (b != Backend::inproc) v.push_back(b);  // (one build in one process: nothing to check)
  return v;
}

INSTANTIATE_TEST_SUITE_P(Vendors, Version, ::testing::ValuesIn(vendors()),
                         [](const auto& param) { return std::string(dds::to_string(param.param)); });

}  // namespace
}  // namespace swarm
