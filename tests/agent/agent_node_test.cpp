// The agent node and the in-process runner are one per-tick step (AgentStep): a lockstep
// 3v3 match set through one sim::Bridge and six AgentNodes (one participant each, as the
// processes of `swarm launch`) on the in-process transport (no sockets) has, after every
// tick, the world hash of play_match with the same seed and deciders, and the same outcome
// and length; with the team relay (swarm relay) carrying the teammates' states, too.
#include "swarm/agent/agent_node.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <future>
#include <map>
#include <thread>

#include "support/dds_helpers.hpp"
#include "swarm/agent/match.hpp"
#include "swarm/agent/team_relay.hpp"
#include "swarm/sim/bridge.hpp"

namespace swarm::agent {
namespace {

using namespace std::chrono_literals;

struct Played {
  msg::MatchOutcome outcome = msg::MatchOutcome::none;
  std::uint32_t ticks = 0;
  std::vector<std::uint64_t> hashes;  // after every step
};

struct Sides {
  DeciderKind red, blue;
};

AgentConfig config_of(DeciderKind k) {
  AgentConfig c;
  c.decider = k;
  if (k == DeciderKind::pfsm_rl) c.decider_config.policy = load_linear_policy(SWARM_SOURCE_DIR "/deploy/models/pfsm-rl.txt");
  return c;
}

sim::Scenario scenario() { return sim::load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml"); }

std::vector<Played> in_process(const sim::Scenario& s, Sides sides, std::uint64_t seed, int matches) {
  std::vector<Played> out;
  for (int k = 0; k < matches; ++k) {
    MatchOptions o;
    o.seed = seed + static_cast<std::uint64_t>(k);
    o.red = config_of(sides.red);
    o.blue = config_of(sides.blue);
    Played p;
    o.world_hashes = &p.hashes;
    auto r = play_match(s, o);
    p.outcome = r.outcome;
    p.ticks = r.ticks;
    out.push_back(std::move(p));
  }
  return out;
}

// Bounded: a bridge still running after `limit` is stopped (the test then fails on the
// shorter match).
std::vector<Played> over_dds(const sim::Scenario& s, Sides sides, std::uint64_t seed, int matches, int domain,
                             std::chrono::seconds limit, bool team_relay) {
  const int n = s.vehicle_count();
  std::vector<dds::Participant> participants;
  participants.reserve(static_cast<std::size_t>(n) + 2);  // the nodes keep references
  std::atomic<bool> relay_stop{false};
  std::unique_ptr<TeamRelay> relay;
  std::thread relay_thread;
  if (team_relay) {
    participants.push_back(dds::Participant::create(test::options(dds::Backend::inproc, domain, "relay")));
    relay = std::make_unique<TeamRelay>(participants.back(), TeamRelayOptions{});
    relay_thread = std::thread([&] { relay->run(relay_stop); });
  }
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (int id = 1; id <= n; ++id) {
    participants.push_back(dds::Participant::create(test::options(dds::Backend::inproc, domain, "agent")));
    AgentNodeOptions o;
    o.id = id;
    o.team = id <= s.red.count ? msg::Team::red : msg::Team::blue;
    o.config = config_of(o.team == msg::Team::red ? sides.red : sides.blue);
    o.team_relay = team_relay;
    nodes.push_back(std::make_unique<AgentNode>(participants.back(), s, std::move(o)));
  }
  std::atomic<bool> agents_stop{false}, bridge_stop{false};
  std::vector<std::thread> agents;
  for (auto& node : nodes) agents.emplace_back([&agents_stop, node = node.get()] { node->run(agents_stop); });

  sim::BridgeOptions bo;
  bo.lockstep = true;
  bo.matches = matches;
  bo.seed = seed;
  bo.decision_period_s = 0.2;
  std::map<std::uint32_t, Played> by_match;
  bo.on_step = [&](std::uint32_t match, const sim::WorldState& w) { by_match[match].hashes.push_back(sim::world_hash(w)); };
  participants.push_back(dds::Participant::create(test::options(dds::Backend::inproc, domain, "bridge")));
  std::vector<sim::MatchSummary> summaries;
  {
    sim::Bridge bridge(participants.back(), s, bo);
    auto done = std::async(std::launch::async, [&] { return bridge.run(bridge_stop); });
    if (done.wait_for(limit) != std::future_status::ready) {
      ADD_FAILURE() << "the match set over DDS did not finish in " << limit.count() << " s";
      bridge_stop = true;
    }
    summaries = done.get();
  }
  agents_stop = true;
  for (auto& t : agents) t.join();
  if (relay) {
    relay_stop = true;
    relay_thread.join();
    // Every state went through it (team_relay_test checks the gathering).
    const auto st = relay->stats();
    EXPECT_GT(st.states, 0u);
    std::printf("team relay: %llu states in %llu batches\n", static_cast<unsigned long long>(st.states),
                static_cast<unsigned long long>(st.batches));
  }
  std::vector<Played> out;
  for (const auto& m : summaries) {
    auto& p = by_match[m.match_id];
    p.outcome = m.outcome;
    p.ticks = m.ticks;
    out.push_back(std::move(p));
  }
  return out;
}

void expect_same_matches(Sides sides, std::uint64_t seed, int matches, int domain, bool team_relay = false) {
  spdlog::set_level(spdlog::level::warn);  // the warnings say why a tick went another way
  const auto s = scenario();
  auto local = in_process(s, sides, seed, matches);
  auto dds = over_dds(s, sides, seed, matches, domain, 50s, team_relay);
  ASSERT_EQ(dds.size(), local.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    SCOPED_TRACE("match " + std::to_string(k + 1));
    EXPECT_EQ(msg::label(dds[k].outcome), msg::label(local[k].outcome));
    EXPECT_EQ(dds[k].ticks, local[k].ticks);
    std::printf("%s vs %s, match %zu (seed %llu): %s after %u ticks in process, %s after %u ticks over DDS\n",
                std::string(to_string(sides.red)).c_str(), std::string(to_string(sides.blue)).c_str(), k + 1,
                static_cast<unsigned long long>(seed + k), std::string(msg::label(local[k].outcome)).c_str(), local[k].ticks,
                std::string(msg::label(dds[k].outcome)).c_str(), dds[k].ticks);
    ASSERT_EQ(dds[k].hashes.size(), local[k].hashes.size());
    for (std::size_t t = 0; t < local[k].hashes.size(); ++t)
      ASSERT_EQ(dds[k].hashes[t], local[k].hashes[t]) << "the worlds part after step " << t;
  }
}

TEST(AgentNode, FsmVsIfelseOverDdsIsPlayMatchTickByTick) {
  // Two matches: the second one starts the nodes' brains afresh, as play_match does.
  expect_same_matches({DeciderKind::fsm, DeciderKind::ifelse}, 1, 2, test::fresh_domain(70));
}

TEST(AgentNode, PfsmVsFsmOverDdsIsPlayMatchTickByTick) {
  // pfsm-drl without a command center decides on P^t; pfsm-rl on the shipped linear policy.
  expect_same_matches({DeciderKind::pfsm_drl, DeciderKind::fsm}, 1, 1, test::fresh_domain(80));
  expect_same_matches({DeciderKind::pfsm_rl, DeciderKind::fsm}, 3, 1, test::fresh_domain(90));
}

TEST(AgentNode, WithTheTeamRelayOverDdsIsPlayMatchTickByTick) {
  // The teammates' states come in the relay's batches instead of from each teammate.
  expect_same_matches({DeciderKind::fsm, DeciderKind::ifelse}, 1, 1, test::fresh_domain(100), true);
}

}  // namespace
}  // namespace swarm::agent
