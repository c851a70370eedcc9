// One contract, three backends: every DDS behaviour the layer promises, run against the
// in-process transport (unit), Fast DDS and Cyclone DDS (integration, loopback only).
#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <set>
#include <thread>

#include "support/dds_helpers.hpp"
#include "support/fill.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/cdr.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;
using msg::AgentState;
using msg::CameraFrame;
using msg::VehiclePose;
using test::filled;

Qos reliable_keep_all() {
  Qos q = qos::command();
  return q;
}

class Contract : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    domain_ = test::fresh_domain(GetParam() == Backend::inproc ? 1 : GetParam() == Backend::fastdds ? 10 : 60);
    a_ = Participant::create(test::options(GetParam(), domain_, "a"));
    b_ = Participant::create(test::options(GetParam(), domain_, "b"));
    events_.attach(a_);
    events_b_.attach(b_);
  }
  EndpointOptions with(Qos q, std::string partition = {}) {
    EndpointOptions o;
    o.qos = q;
    o.partition = std::move(partition);
    return o;
  }
  int domain_ = 0;
  Participant a_, b_;
  test::EventLog events_, events_b_;
};

TEST_P(Contract, WriteThenTakeInOrder) {
  auto w = a_.writer<AgentState>("test/state", with(reliable_keep_all()));
  auto r = b_.reader<AgentState>("test/state", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  ASSERT_TRUE(r.wait_matched(1, 10s));
  for (unsigned i = 1; i <= 3; ++i) ASSERT_TRUE(w.write(filled<AgentState>(i)));
  EXPECT_TRUE(w.wait_acknowledged(5s));
  for (unsigned i = 1; i <= 3; ++i) {
    auto got = r.take_wait(5s);
    ASSERT_TRUE(got) << "sample " << i;
    EXPECT_EQ(*got, filled<AgentState>(i));
  }
  EXPECT_FALSE(r.take());
  EXPECT_EQ(w.stats().samples, 3u);
  EXPECT_EQ(r.stats().samples, 3u);
}

TEST_P(Contract, CallbackGetsEverySample) {
  std::atomic<int> n{0};
  std::atomic<bool> equal{true};
  auto r = b_.reader<AgentState>("test/cb", with(reliable_keep_all()),
                                 [&](const AgentState& s, const SampleInfo& info) {
                                   equal = equal && s == filled<AgentState>(static_cast<unsigned>(n + 1)) &&
                                           info.source_timestamp_ns > 0;
                                   ++n;
                                 });
  auto w = a_.writer<AgentState>("test/cb", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  for (unsigned i = 1; i <= 20; ++i) w.write(filled<AgentState>(i));
  EXPECT_TRUE(test::eventually([&] { return n == 20; }));
  EXPECT_TRUE(equal);
}

// A burst (write_all): every sample, in order; then a single write still goes out. (Within
// one process Cyclone delivers locally; the flush across the network is Interop's test.)
TEST_P(Contract, WriteAllSendsTheWholeBurstInOrder) {
  std::atomic<int> n{0};
  std::atomic<bool> in_order{true};
  auto r = b_.reader<AgentState>("test/burst", with(reliable_keep_all()), [&](const AgentState& s, const SampleInfo&) {
    in_order = in_order && s == filled<AgentState>(static_cast<unsigned>(n + 1));
    ++n;
  });
  auto w = a_.writer<AgentState>("test/burst", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  ASSERT_TRUE(r.wait_matched(1, 10s));
  std::vector<AgentState> burst;
  for (unsigned i = 1; i <= 300; ++i) burst.push_back(filled<AgentState>(i));
  EXPECT_EQ(w.write_all(burst), 300u);
  EXPECT_TRUE(test::eventually([&] { return n == 300; })) << n << " of 300";
  ASSERT_TRUE(w.write(filled<AgentState>(301)));
  EXPECT_TRUE(test::eventually([&] { return n == 301; }));
  EXPECT_TRUE(in_order);
  EXPECT_EQ(w.stats().samples, 301u);
}

// A burst on a per-instance topic: each instance's writer holds its samples; all are sent.
TEST_P(Contract, WriteAllSendsEveryInstancesPart) {
  const auto q = reliable_keep_all();
  auto all = b_.reader<VehiclePose>(topic::kMocapPose, with(q));
  auto w = a_.writer<VehiclePose>(topic::kMocapPose, with(q));
  std::vector<VehiclePose> burst;
  for (std::uint16_t id : {4, 5, 6, 5, 4}) {
    VehiclePose p;
    p.vehicle_id = id;
    burst.push_back(p);
    ASSERT_TRUE(w.register_instance(p));
  }
  ASSERT_TRUE(all.wait_matched(3, 10s));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  EXPECT_EQ(w.write_all(burst), 5u);
  std::multiset<int> got;
  EXPECT_TRUE(test::eventually([&] {
    while (auto p = all.take()) got.insert(p->vehicle_id);
    return got.size() == 5;
  }));
  EXPECT_EQ(got, (std::multiset<int>{4, 4, 5, 5, 6}));
}

// A reader destroyed while its data callback runs (swarm record stopping under load): the
// vendor waits for that callback, and the drain it belongs to must not take from the reader
// being destroyed. Before the fix this crashed in ReaderCore::drain on a null backend reader.
TEST_P(Contract, DestroyingAReaderWhileItsCallbackRunsIsSafe) {
  std::atomic<bool> inside{false}, destroying{false};
  std::atomic<int> n{0};
  std::optional<Reader<AgentState>> r = b_.reader<AgentState>(
      "test/destroy_cb", with(reliable_keep_all()), [&](const AgentState&, const SampleInfo&) {
        if (n++ > 0) return;
        inside = true;
        test::eventually([&] { return destroying.load(); });
        // Widens the window: the destructor gets to the vendor's wait for this callback.
        std::this_thread::sleep_for(100ms);
      });
  auto w = a_.writer<AgentState>("test/destroy_cb", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  std::thread writer([&] {
    for (unsigned i = 1; i <= 3; ++i) w.write(filled<AgentState>(i));
  });
  EXPECT_TRUE(test::eventually([&] { return inside.load(); }));
  destroying = true;
  r.reset();
  writer.join();
  EXPECT_GE(n.load(), 1);
}

TEST_P(Contract, WaitTimesOutWithoutData) {
  auto r = b_.reader<AgentState>("test/quiet", with(reliable_keep_all()));
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.wait(150ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 140ms);
}

TEST_P(Contract, KeepLastKeepsTheNewestOfEachInstance) {
  Qos q = qos::state();
  q.durability = Qos::Durability::volatile_;
  auto w = a_.writer<VehiclePose>("test/keyed", with(q));
  auto r = b_.reader<VehiclePose>("test/keyed", with(q));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  for (int round = 0; round < 3; ++round)
    for (std::uint16_t id : {1, 2}) {
      VehiclePose p;
      p.vehicle_id = id;
      p.stamp_ns = round;
      w.write(p);
    }
  // Reliable: once every sample is acknowledged, the reader's history holds what it keeps.
  ASSERT_TRUE(w.wait_acknowledged(5s));
  ASSERT_TRUE(r.wait(5s));
  std::map<int, std::int64_t> latest;
  int n = 0;
  while (auto p = r.take()) {
    latest[p->vehicle_id] = p->stamp_ns;
    ++n;
  }
  EXPECT_EQ(n, 2);
  EXPECT_EQ(latest[1], 2);
  EXPECT_EQ(latest[2], 2);
}

TEST_P(Contract, TransientLocalReachesLateJoiners) {
  auto w = a_.writer<VehiclePose>("test/tl", with(qos::state()));
  for (std::uint16_t id : {7, 8}) {
    VehiclePose p;
    p.vehicle_id = id;
    w.write(p);
  }
  auto r = b_.reader<VehiclePose>("test/tl", with(qos::state()));
  std::set<int> ids;
  EXPECT_TRUE(test::eventually([&] {
    while (auto p = r.take()) ids.insert(p->vehicle_id);
    return ids.size() == 2;
  }));
  EXPECT_EQ(ids, (std::set<int>{7, 8}));
}

TEST_P(Contract, PartitionsSeparateTeams) {
  auto red_reader = b_.reader<AgentState>("test/team", with(reliable_keep_all(), "red"));
  auto blue_reader = b_.reader<AgentState>("test/team", with(reliable_keep_all(), "blue"));
  auto red_writer = a_.writer<AgentState>("test/team", with(reliable_keep_all(), "red"));
  ASSERT_TRUE(red_writer.wait_matched(1, 10s));
  red_writer.write(filled<AgentState>());
  EXPECT_TRUE(red_reader.take_wait(5s));
  // That nothing comes can only be watched for a while: the red reader's sample (same
  // participant) shows that it was sent, so a leak would show within this window.
  EXPECT_FALSE(blue_reader.take_wait(300ms));
  EXPECT_EQ(red_writer.matched(), 1);
  EXPECT_EQ(blue_reader.matched(), 0);
}

TEST_P(Contract, IncompatibleQosIsReportedWithThePolicy) {
  auto w = a_.writer<AgentState>("test/incompatible", with(qos::telemetry()));
  auto r = b_.reader<AgentState>("test/incompatible", with(reliable_keep_all()));
  auto offered = events_.wait_for(EventKind::offered_incompatible_qos, 10s, "test/incompatible");
  auto requested = events_b_.wait_for(EventKind::requested_incompatible_qos, 10s, "test/incompatible");
  ASSERT_TRUE(offered);
  ASSERT_TRUE(requested);
  EXPECT_EQ(offered->policy, "RELIABILITY");
  EXPECT_EQ(requested->policy, "RELIABILITY");
  EXPECT_EQ(w.matched(), 0);
}

TEST_P(Contract, DeadlineMissIsReportedOnBothSides) {
  Qos q = qos::with_deadline(qos::telemetry(), 0.1);
  const auto start = std::chrono::steady_clock::now();  // no miss can be counted before
  auto w = a_.writer<VehiclePose>("test/deadline", with(q));
  auto r = b_.reader<VehiclePose>("test/deadline", with(q));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  ASSERT_TRUE(r.wait_matched(1, 10s));
  w.write(VehiclePose{});
  EXPECT_TRUE(r.take_wait(5s));
  EXPECT_TRUE(events_b_.wait_for(EventKind::requested_deadline_missed, 5s, "test/deadline"));
  EXPECT_TRUE(events_.wait_for(EventKind::offered_deadline_missed, 5s, "test/deadline"));
  // Every miss is counted (the log shows only some): about one per 0.1 s without a sample,
  // so never more than the periods gone by since the endpoints were made (a few spare for
  // the vendors' timer granularity).
  EXPECT_TRUE(test::eventually([&] { return r.stats().deadline_missed >= 2 && w.stats().deadline_missed >= 2; }))
      << r.stats().deadline_missed << " and " << w.stats().deadline_missed;
  const auto counted = r.stats().deadline_missed;
  const double periods = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 0.1;
  EXPECT_LE(static_cast<double>(counted), periods + 3) << "over " << periods << " deadline periods";
}

TEST_P(Contract, MalformedSamplesAreCountedAndDropped) {
  auto w = a_.raw_writer("test/malformed", msg::type_support<VehiclePose>(), with(reliable_keep_all()));
  auto r = b_.reader<VehiclePose>("test/malformed", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  std::vector<std::uint8_t> bytes;
  VehiclePose good;
  good.vehicle_id = 3;
  ASSERT_EQ(msg::cdr::encode(good, bytes), "");
  auto bad = bytes;
  bad[4 + 4] = 42;  // team enum out of range
  ASSERT_TRUE(w.write_cdr(bad));
  ASSERT_TRUE(w.write_cdr(bytes));
  std::optional<VehiclePose> got;
  EXPECT_TRUE(test::eventually([&] { return (got = r.take()).has_value(); }));
  EXPECT_EQ(got, good);
  EXPECT_EQ(r.stats().malformed, 1u);
  auto e = events_b_.wait_for(EventKind::malformed_sample, 1s);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->detail, "field 'team': enum value 42 out of range");
}

TEST_P(Contract, LargeSamplesArriveWhole) {
  auto w = a_.writer<CameraFrame>("test/image", with(reliable_keep_all()));
  auto r = b_.reader<CameraFrame>("test/image", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(1, 10s));
  CameraFrame f;
  f.width_px = 640;
  f.height_px = 480;
  f.format = msg::PixelFormat::bgr8;
  f.data.resize(640 * 480 * 3);
  for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = static_cast<std::uint8_t>(i * 7);
  ASSERT_TRUE(w.write(f));
  auto got = r.take_wait(10s);
  ASSERT_TRUE(got);
  EXPECT_EQ(*got, f);
}

TEST_P(Contract, MatchedCountsFollowReaders) {
  auto w = a_.writer<AgentState>("test/matched", with(reliable_keep_all()));
  {
    auto r1 = b_.reader<AgentState>("test/matched", with(reliable_keep_all()));
    auto r2 = b_.reader<AgentState>("test/matched", with(reliable_keep_all()));
    EXPECT_TRUE(w.wait_matched(2, 10s));
  }
  EXPECT_TRUE(test::eventually([&] { return w.matched() == 0; }));
  EXPECT_TRUE(events_.wait_for(EventKind::publication_matched, 1s));
}

TEST_P(Contract, LivelinessFollowsTheWriter) {
  Qos q = reliable_keep_all();
  q.liveliness_lease_s = 1;  // Fast DDS tracks liveliness only with a finite lease
  auto r = b_.reader<AgentState>("test/alive", with(q));
  {
    auto w = a_.writer<AgentState>("test/alive", with(q));
    auto alive = events_b_.wait_for(EventKind::liveliness_changed, 10s, "test/alive");
    ASSERT_TRUE(alive);
    EXPECT_EQ(alive->total, 1);
    EXPECT_EQ(alive->change, 1);
  }
  // The writer is gone: the reader hears that it is no longer alive.
  std::optional<Event> gone;
  EXPECT_TRUE(test::eventually([&] {
    gone = events_b_.last(EventKind::liveliness_changed, "test/alive");
    return gone && gone->total == 0;
  }));
}

TEST_P(Contract, AnInstanceFilterDeliversOneVehicle) {
  VehiclePose mine;
  mine.vehicle_id = 5;
  auto opts = with(reliable_keep_all());
  opts.instance = instance_of(mine);
  std::atomic<int> got{0}, wrong{0};
  auto cb = b_.reader<VehiclePose>("test/instance", opts, [&](const VehiclePose& p, const SampleInfo&) {
    ++(p.vehicle_id == 5 ? got : wrong);
  });
  auto polled = b_.reader<VehiclePose>("test/instance", opts);
  auto w = a_.writer<VehiclePose>("test/instance", with(reliable_keep_all()));
  ASSERT_TRUE(w.wait_matched(2, 10s));
  for (std::uint16_t id : {4, 5, 6, 5}) {
    VehiclePose p;
    p.vehicle_id = id;
    w.write(p);
  }
  EXPECT_TRUE(test::eventually([&] { return got == 2; }));
  int polled_n = 0;
  EXPECT_TRUE(test::eventually([&] {
    while (auto p = polled.take()) {
      EXPECT_EQ(p->vehicle_id, 5);
      ++polled_n;
    }
    return polled_n == 2;
  }));
  EXPECT_EQ(wrong, 0);
  EndpointOptions unkeyed;
  unkeyed.qos = reliable_keep_all();
  unkeyed.instance = instance_of(mine);
  EXPECT_THROW(b_.reader<msg::FireCommand>("test/instance_unkeyed", unkeyed), Error);
}

TEST_P(Contract, APatternPartitionReadsEveryTeam) {
  auto all = b_.reader<AgentState>("test/teams", with(reliable_keep_all(), "*"));
  auto red = a_.writer<AgentState>("test/teams", with(reliable_keep_all(), "red"));
  auto blue = a_.writer<AgentState>("test/teams", with(reliable_keep_all(), "blue"));
  ASSERT_TRUE(red.wait_matched(1, 10s));
  ASSERT_TRUE(blue.wait_matched(1, 10s));
  red.write(filled<AgentState>(1));
  blue.write(filled<AgentState>(2));
  std::set<int> ids;
  EXPECT_TRUE(test::eventually([&] {
    while (auto p = all.take()) ids.insert(p->vehicle_id);
    return ids.size() == 2;
  }));
  EXPECT_EQ(all.matched(), 2);
}

// The bridge's side of the agents' scaling: DDS itself keeps vehicle 4's and 6's poses away
// from vehicle 5's reader (it never matches their writers), while a reader of every vehicle
// (swarm echo, swarm record) gets them all.
TEST_P(Contract, PerInstanceTopicsSendEachReaderItsInstanceOnly) {
  const auto q = reliable_keep_all();  // the table's QoS is best effort: keep the test exact
  VehiclePose five;
  five.vehicle_id = 5;
  auto own = with(q);
  own.instance = instance_of(five);
  std::atomic<int> mine{0}, others{0};
  auto r5 = b_.reader<VehiclePose>(topic::kMocapPose, own, [&](const VehiclePose& p, const SampleInfo&) {
    ++(p.vehicle_id == 5 ? mine : others);
  });
  auto all = b_.reader<VehiclePose>(topic::kMocapPose, with(q));
  auto six = b_.reader<VehiclePose>(topic::kMocapPose, with(q, "vehicle/6"));
  auto w = a_.writer<VehiclePose>(topic::kMocapPose, with(q));
  EXPECT_EQ(w.matched(), 0);  // no instance registered yet
  for (std::uint16_t id : {4, 5, 6}) {
    VehiclePose p;
    p.vehicle_id = id;
    ASSERT_TRUE(w.register_instance(p));
  }
  ASSERT_TRUE(w.wait_matched(1, 10s));  // every instance has a reader (4: only `all`)
  ASSERT_TRUE(all.wait_matched(3, 10s));
  EXPECT_TRUE(test::eventually([&] { return r5.matched() == 1 && six.matched() == 1; }));
  for (std::uint16_t id : {4, 5, 6, 5}) {
    VehiclePose p;
    p.vehicle_id = id;
    ASSERT_TRUE(w.write(p));
  }
  EXPECT_TRUE(w.wait_acknowledged(5s));
  EXPECT_TRUE(test::eventually([&] { return mine == 2; }));
  std::multiset<int> every, sixes;
  EXPECT_TRUE(test::eventually([&] {
    while (auto p = all.take()) every.insert(p->vehicle_id);
    while (auto p = six.take()) sixes.insert(p->vehicle_id);
    return every.size() == 4 && sixes.size() == 1;
  }));
  EXPECT_EQ(every, (std::multiset<int>{4, 5, 5, 6}));
  EXPECT_EQ(sixes, (std::multiset<int>{6}));
  EXPECT_EQ(others, 0);
  EXPECT_EQ(r5.matched(), 1);  // vehicle 5's writer only: partitions, not the instance filter
  EXPECT_EQ(w.stats().samples, 4u);
}

TEST_P(Contract, TableTopicsCheckTypeAndTeam) {
  EXPECT_THROW(a_.writer<AgentState>(topic::kMocapPose), Error);
  EXPECT_THROW(a_.writer<msg::TransitionMatrix>(topic::kTransition), Error);  // no partition
  EXPECT_THROW(a_.writer<AgentState>(topic::kAgentState), Error);             // a team topic too
  EXPECT_THROW(a_.writer<AgentState>("test/unknown_without_qos"), Error);
  EndpointOptions red;
  red.partition = "red";
  EXPECT_NO_THROW(a_.writer<msg::TransitionMatrix>(topic::kTransition, red));
}

INSTANTIATE_TEST_SUITE_P(, Contract, ::testing::ValuesIn(available_backends()),
                         [](const auto& p) { return std::string(to_string(p.param)); });

}  // namespace
}  // namespace swarm::dds
