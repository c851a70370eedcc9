// The team relay (swarm/agent/team_relay.hpp): each team's agent states come out gathered
// in TeamStates batches in the team's partition, every state once, in the order written,
// never in the other team's partition; a burst over TeamStates::kMaxStates is cut.
#include "swarm/agent/team_relay.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "support/dds_helpers.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::agent {
namespace {

using namespace std::chrono_literals;

struct Received {
  std::mutex m;
  std::condition_variable cv;
  std::vector<msg::TeamStates> batches;
  std::size_t count() const {  // (under the lock)
    std::size_t n = 0;
    for (const auto& b : batches) n += b.states.size();
    return n;
  }
  std::size_t states() {
    std::lock_guard lock(m);
    return count();
  }
  // Waits (bounded) until `n` states came.
  bool wait_for(std::size_t n) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, 5s, [&] { return count() >= n; });
  }
};

class TeamRelayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    relay_p = dds::Participant::create(test::options(dds::Backend::inproc, domain, "relay"));
    // Wide windows: a loaded machine's scheduling must not cut one test burst into many batches.
    TeamRelayOptions o;
    o.quiet = 50ms;
    o.max_wait = 500ms;
    relay = std::make_unique<TeamRelay>(relay_p, o);
    thread = std::thread([this] { relay->run(stop); });
    p = dds::Participant::create(test::options(dds::Backend::inproc, domain, "agents"));
    for (int i = 0; i < 2; ++i) {
      dds::EndpointOptions where;
      where.partition = i == 0 ? "red" : "blue";
      writers[i] = p.writer<msg::AgentState>(dds::topic::kAgentState, where);
      readers[i] = p.reader<msg::TeamStates>(dds::topic::kTeamStates, where,
                                             [this, i](const msg::TeamStates& b, const dds::SampleInfo&) {
                                               std::lock_guard lock(got[i].m);
                                               got[i].batches.push_back(b);
                                               got[i].cv.notify_all();
                                             });
      ASSERT_TRUE(writers[i].wait_matched(1, 5s));
      ASSERT_TRUE(readers[i].wait_matched(1, 5s));
    }
  }
  void TearDown() override {
    stop = true;
    thread.join();
  }

  static msg::AgentState state(msg::Team team, std::uint16_t id, std::uint32_t tick) {
    msg::AgentState a;
    a.vehicle_id = id;
    a.team = team;
    a.alive = true;
    a.tick = tick;
    a.decider = "fsm";
    a.enemies_seen.push_back({static_cast<std::uint16_t>(id + 100), {1.0f, 2.0f, 0.5f, -0.5f}});
    return a;
  }

  int domain = test::fresh_domain(10);
  dds::Participant relay_p, p;
  std::unique_ptr<TeamRelay> relay;
  std::atomic<bool> stop{false};
  std::thread thread;
  dds::Writer<msg::AgentState> writers[2];
  Received got[2];
  dds::Reader<msg::TeamStates> readers[2];
};

TEST_F(TeamRelayTest, EachTeamsStatesComeGatheredInItsOwnPartitionInOrder) {
  std::vector<msg::AgentState> red, blue;
  for (std::uint16_t id = 1; id <= 5; ++id) red.push_back(state(msg::Team::red, id, 7));
  for (std::uint16_t id = 6; id <= 8; ++id) blue.push_back(state(msg::Team::blue, id, 7));
  for (const auto& a : red) ASSERT_TRUE(writers[0].write(a));
  for (const auto& a : blue) ASSERT_TRUE(writers[1].write(a));
  ASSERT_TRUE(got[0].wait_for(red.size()));
  ASSERT_TRUE(got[1].wait_for(blue.size()));
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i == 0 ? "red" : "blue");
    const auto& want = i == 0 ? red : blue;
    std::lock_guard lock(got[i].m);
    std::vector<msg::AgentState> states;
    std::uint32_t batch = 0;
    for (const auto& b : got[i].batches) {
      EXPECT_EQ(b.team, i == 0 ? msg::Team::red : msg::Team::blue);
      EXPECT_EQ(b.batch, ++batch);  // counted from 1, none skipped
      states.insert(states.end(), b.states.begin(), b.states.end());
    }
    EXPECT_EQ(states, want);  // each once, in order, none of the other team's
    EXPECT_LT(got[i].batches.size(), want.size());  // gathered, not one by one
  }
  const auto s = relay->stats();
  EXPECT_EQ(s.states, red.size() + blue.size());
}

TEST_F(TeamRelayTest, ABurstLargerThanABatchIsCut) {
  const std::size_t n = 2 * msg::TeamStates::kMaxStates + 10;
  for (std::size_t k = 0; k < n; ++k)
    ASSERT_TRUE(writers[0].write(state(msg::Team::red, static_cast<std::uint16_t>(1 + k % 50), static_cast<std::uint32_t>(k / 50))));
  ASSERT_TRUE(got[0].wait_for(n));
  std::lock_guard lock(got[0].m);
  EXPECT_GE(got[0].batches.size(), 3u);
  std::uint32_t k = 0;
  for (const auto& b : got[0].batches) {
    EXPECT_LE(b.states.size(), msg::TeamStates::kMaxStates);
    for (const auto& a : b.states) {
      EXPECT_EQ(a.tick, k / 50);
      EXPECT_EQ(a.vehicle_id, 1 + k % 50);
      ++k;
    }
  }
  EXPECT_EQ(k, n);
  EXPECT_EQ(got[1].states(), 0u);
}

}  // namespace
}  // namespace swarm::agent
