// The XCDR1 codec: round trips of every type, byte layout, and every way bad input fails.
#include "swarm/msg/cdr.hpp"

#include <gtest/gtest.h>

#include "support/fill.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::msg {
namespace {

using test::filled;

TEST(Cdr, EveryTypeRoundTripsEveryField) {
  test::for_each_type<AllMessages>([]<class T>() {
    SCOPED_TRACE(std::string(T::idl_name));
    const T in = filled<T>();
    ASSERT_NE(in, T{}) << "the filler must change every type";
    std::vector<std::uint8_t> bytes;
    ASSERT_EQ(cdr::encode(in, bytes), "");
    T out;
    ASSERT_EQ(cdr::decode(bytes, out), "");
    EXPECT_EQ(in, out);
    EXPECT_LE(bytes.size(), type_support<T>().max_cdr_bytes);
  });
}

TEST(Cdr, LayoutFollowsXcdr1Alignment) {
  VehiclePose p;
  p.vehicle_id = 0x0102;
  p.team = Team::blue;
  p.stamp_ns = 0x1122334455667788;
  std::vector<std::uint8_t> b;
  ASSERT_EQ(cdr::encode(p, b), "");
  // header 00 01 00 00, uint16 at 0, pad to 4, enum team at 4, source at 8, 4 floats at 12..27,
  // yaw 28, quality 32, pad to 40, int64 at 40: 48 bytes of payload.
  ASSERT_EQ(b.size(), 4u + 48u);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);
  EXPECT_EQ(b[4], 0x02);
  EXPECT_EQ(b[5], 0x01);
  EXPECT_EQ(b[4 + 4], 1);  // TEAM_BLUE
  EXPECT_EQ(b[4 + 40], 0x88);
  EXPECT_EQ(b[4 + 47], 0x11);
}

TEST(Cdr, StringsCountTheirNul) {
  MatchStatus m;
  m.scenario = "abc";
  std::vector<std::uint8_t> b;
  ASSERT_EQ(cdr::encode(m, b), "");
  // the string is last: length 4 (with NUL), then "abc\0"
  ASSERT_GE(b.size(), 8u);
  EXPECT_EQ(std::string(b.end() - 4, b.end() - 1), "abc");
  EXPECT_EQ(b.back(), 0);
  EXPECT_EQ(b[b.size() - 8], 4);
}

TEST(Cdr, DecodesBigEndian) {
  auto in = filled<Observation>();
  std::vector<std::uint8_t> b;
  cdr::Writer w(b, /*big_endian=*/true);
  Observation::fields(in, w);
  ASSERT_EQ(w.error(), "");
  EXPECT_EQ(b[1], cdr::kCdrBe);
  Observation out;
  ASSERT_EQ(cdr::decode(b, out), "");
  EXPECT_EQ(in, out);
}

TEST(Cdr, EveryTruncationIsAnErrorNotACrash) {
  test::for_each_type<AllMessages>([]<class T>() {
    SCOPED_TRACE(std::string(T::idl_name));
    std::vector<std::uint8_t> b;
    ASSERT_EQ(cdr::encode(filled<T>(), b), "");
    for (std::size_t n = 0; n < b.size(); ++n) {
      T out;
      auto why = cdr::decode(std::span(b.data(), n), out);
      ASSERT_FALSE(why.empty()) << "decoded from " << n << " of " << b.size() << " bytes";
    }
  });
}

TEST(Cdr, ErrorsNameTheField) {
  AgentState s = filled<AgentState>();
  s.decider = std::string(17, 'x');  // bound 16
  std::vector<std::uint8_t> b;
  EXPECT_EQ(cdr::encode(s, b), "field 'decider': length 17 exceeds the IDL bound 16");

  s.decider = "fsm";
  ASSERT_EQ(cdr::encode(s, b), "");
  b[4 + 4] = 9;  // team enum at offset 4
  AgentState out;
  EXPECT_EQ(cdr::decode(b, out), "field 'team': enum value 9 out of range");

  ASSERT_EQ(cdr::encode(s, b), "");
  b[4 + 37] = 2;  // `alive` boolean (after missiles_left at 36)
  EXPECT_EQ(cdr::decode(b, out), "field 'alive': boolean holds 2");

  std::vector<std::uint8_t> bad{0x00, 0x07, 0, 0};
  EXPECT_NE(cdr::decode(bad, out).find("unsupported CDR encapsulation"), std::string::npos);
}

TEST(Cdr, HostileSequenceCountIsRejectedWithoutAllocating) {
  Detections d;
  std::vector<std::uint8_t> b;
  ASSERT_EQ(cdr::encode(d, b), "");
  // the count of `seen` is the last 4 bytes
  b[b.size() - 4] = 100;  // 100 elements, bound 128, but no bytes follow
  Detections out;
  EXPECT_NE(cdr::decode(b, out).find("truncated"), std::string::npos);
  b[b.size() - 4] = 0xff;
  b[b.size() - 3] = 0xff;
  EXPECT_NE(cdr::decode(b, out).find("exceeds the IDL bound 128"), std::string::npos);
}

TEST(TypeSupport, KeyHashIsBigEndianKeyPadded) {
  VehiclePose p;
  p.vehicle_id = 0x0a0b;
  std::vector<std::uint8_t> b;
  ASSERT_EQ(cdr::encode(p, b), "");
  KeyHash k;
  ASSERT_EQ(type_support<VehiclePose>().key_hash(b, k), "");
  KeyHash expected{0x0a, 0x0b};
  EXPECT_EQ(k, expected);
  EXPECT_TRUE(type_support<VehiclePose>().keyed);
  EXPECT_FALSE(type_support<FireCommand>().keyed);
  EXPECT_EQ(type_support<VehiclePose>().key_bytes, 2u);
}

TEST(TypeSupport, EveryTypeIsListedOnceAndFoundByName) {
  EXPECT_EQ(all_types().size(), std::tuple_size_v<AllMessages>);
  for (const auto* t : all_types()) EXPECT_EQ(find_type(t->name), t);
  EXPECT_EQ(find_type("swarm_idl::Nope"), nullptr);
}

TEST(TypeSupport, TextShowsEveryFieldByName) {
  auto s = filled<AgentState>();
  auto text = type_support<AgentState>().to_text(&s);
  for (const char* f : {"vehicle_id:", "team: TEAM_BLUE", "motion:\n  x_m:", "decider: \"s"})
    EXPECT_NE(text.find(f), std::string::npos) << f << " in\n" << text;
}

}  // namespace
}  // namespace swarm::msg
