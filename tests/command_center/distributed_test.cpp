// Distributed training over the DDS layer (loopback): a learner and one rollout worker (each
// its own participant) train exactly what `swarm train` trains in process on the same seeds;
// a worker of another config is refused and the run goes on with the others; the messages
// carry a match's trajectories whole. The kill -9 and multi-host cases are in
// tests/deploy/lan/training_test.sh.
#include "swarm/cc/distributed.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "support/dds_helpers.hpp"
#include "swarm/core/error.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

using namespace swarm;
using namespace std::chrono_literals;

cc::TrainConfig tiny() {
  cc::TrainConfig c;
  c.network.stream_hidden = 8;
  c.network.hidden = 16;
  c.matches_per_episode = 3;
  c.team_sizes = {3, 2};
  c.episodes = 3;
  c.ppo.minibatch = 64;
  c.ppo.epochs = 2;
  c.rollout_threads = 1;
  return c;
}

sim::Scenario scenario() {
  auto s = sim::load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper-3v3.yaml");
  s.max_steps = 100;
  return s;
}

dds::Backend backend() {
  auto b = dds::available_backends();
  return std::find(b.begin(), b.end(), dds::Backend::cyclonedds) != b.end() ? dds::Backend::cyclonedds : b.front();
}

struct Trained {
  std::vector<cc::EpisodeLog> logs;
  std::vector<torch::Tensor> parameters;
};

Trained in_process(const cc::TrainConfig& c, const sim::Scenario& s) {
  Trained r;
  cc::Trainer t(c, s);
  t.run("", false, [&](const cc::EpisodeLog& e) { r.logs.push_back(e); });
  for (auto& p : t.ppo().net()->parameters()) r.parameters.push_back(p.detach().clone());
  return r;
}

// A worker on its own thread until the learner is done.
struct WorkerThread {
  WorkerThread(const cc::TrainConfig& c, const sim::Scenario& s, int domain, std::string name,
               dds::Backend b = backend())
      : worker(c, s, test::options(b, domain, "test-worker"), options(std::move(name))),
        thread([this] { played = worker.run(stop); }) {}
  ~WorkerThread() {
    stop = true;
    thread.join();
  }
  static cc::WorkerOptions options(std::string name) {
    cc::WorkerOptions o;
    o.name = std::move(name);
    o.heartbeat_s = 0.1;
    o.exit_with_learner = true;
    return o;
  }
  std::atomic<bool> stop{false};
  int played = 0;
  cc::RolloutWorker worker;
  std::thread thread;
};

class OneWorker : public ::testing::TestWithParam<dds::Backend> {};

TEST_P(OneWorker, TrainsExactlyWhatTheInProcessTrainerTrains) {
  const auto b = GetParam();
  const auto built = dds::available_backends();
  if (std::find(built.begin(), built.end(), b) == built.end()) GTEST_SKIP() << "backend not built";
  torch::set_num_threads(1);
  const auto c = tiny();
  const auto s = scenario();
  const auto local = in_process(c, s);
  const int domain = b == dds::Backend::cyclonedds ? 174 : 176;
  WorkerThread w(c, s, domain, "w1", b);
  cc::LearnerOptions lo;
  lo.workers = 1;
  lo.wait_s = 60;
  lo.worker_timeout_s = 10;
  cc::RemoteRollout remote(c, s, test::options(b, domain, "test-learner"), lo);
  cc::Trainer t(c, s);
  t.set_rollout_source([&](const cc::EpisodePlan& plan, cc::PolicyNet&) {
    return remote.play(plan, t.ppo().model_bytes(plan.episode));
  });
  Trained r;
  t.run("", false, [&](const cc::EpisodeLog& e) { r.logs.push_back(e); });
  remote.finish();
  ASSERT_EQ(r.logs.size(), local.logs.size());
  for (std::size_t e = 0; e < r.logs.size(); ++e) {
    SCOPED_TRACE("episode " + std::to_string(e));
    const auto &a = local.logs[e], &d = r.logs[e];
    EXPECT_EQ(a.wins, d.wins);
    EXPECT_EQ(a.draws, d.draws);
    EXPECT_EQ(a.losses, d.losses);
    EXPECT_EQ(a.decisions, d.decisions);
    EXPECT_EQ(a.update.samples, d.update.samples);
    EXPECT_GT(d.update.samples, 0);
    EXPECT_EQ(a.mean_reward, d.mean_reward);
    EXPECT_EQ(a.update.policy_loss, d.update.policy_loss);
    EXPECT_EQ(a.update.value_loss, d.update.value_loss);
  }
  for (auto& p : t.ppo().net()->parameters()) r.parameters.push_back(p.detach().clone());
  ASSERT_EQ(r.parameters.size(), local.parameters.size());
  for (std::size_t i = 0; i < r.parameters.size(); ++i)
    EXPECT_TRUE(torch::equal(r.parameters[i], local.parameters[i])) << "parameter " << i;
  EXPECT_EQ(remote.stale(), 0u);
  EXPECT_EQ(remote.reassigned(), 0u);
  auto views = remote.workers();
  ASSERT_EQ(views.size(), 1u);
  EXPECT_EQ(views[0].name, "w1");
  EXPECT_EQ(views[0].used, static_cast<std::uint64_t>(r.logs[0].decisions + r.logs[1].decisions + r.logs[2].decisions));
}

INSTANTIATE_TEST_SUITE_P(Distributed, OneWorker, ::testing::Values(dds::Backend::cyclonedds, dds::Backend::fastdds),
                         [](const ::testing::TestParamInfo<dds::Backend>& p) {
                           return std::string(dds::to_string(p.param));
                         });

TEST(Distributed, AWorkerOfAnotherConfigIsRefusedAndTheOthersTrain) {
  torch::set_num_threads(1);
  auto c = tiny();
  c.episodes = 1;
  const auto s = scenario();
  auto other = c;
  other.reward.win = 5;  // changes what a rollout gives
  ASSERT_NE(cc::rollout_config_hash(c, s), cc::rollout_config_hash(other, s));
  const int domain = 175;
  WorkerThread bad(other, s, domain, "other-config");
  WorkerThread good(c, s, domain, "good");
  cc::LearnerOptions lo;
  lo.workers = 1;
  lo.wait_s = 60;
  cc::RemoteRollout remote(c, s, test::options(backend(), domain, "test-learner"), lo);
  // Both heartbeats in before the episode, so that the refused one was there to be offered work.
  ASSERT_TRUE(test::eventually([&] { return remote.workers().size() == 2; }, 30s));
  cc::Trainer t(c, s);
  t.set_rollout_source([&](const cc::EpisodePlan& plan, cc::PolicyNet&) {
    return remote.play(plan, t.ppo().model_bytes(plan.episode));
  });
  int episodes = 0;
  t.run("", false, [&](const cc::EpisodeLog& e) {
    ++episodes;
    EXPECT_EQ(e.matches, c.matches_per_episode);
  });
  remote.finish();
  EXPECT_EQ(episodes, 1);
  for (const auto& v : remote.workers()) {
    SCOPED_TRACE(v.name);
    EXPECT_EQ(v.refused, v.name == "other-config");
    EXPECT_EQ(v.used > 0, v.name == "good");
  }
}

TEST(Distributed, AMatchTravelsAsOneMessagePerAgent) {
  cc::MatchRollout m;
  m.match = 7;
  m.outcome = msg::MatchOutcome::blue_win;
  m.mean_reward = -1.5;
  EXPECT_EQ(cc::to_messages(m).size(), 1u);  // nobody served: one message, no decisions
  EXPECT_EQ(cc::to_messages(m)[0].agents, 0);
  cc::Sample s;
  s.obs.vehicle_id = 2;
  s.obs.template_p[3] = 0.25f;
  s.action = 4;
  s.logp = -0.5f;
  s.value = 0.75f;
  s.reward = 0.125f;
  s.last = true;
  m.trajectories = {{s, s}, {s}};
  auto out = cc::to_messages(m);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].agents, 2);
  EXPECT_EQ(out[1].agent, 1);
  EXPECT_EQ(out[0].decisions.size(), 2u);
  EXPECT_EQ(out[1].outcome, msg::MatchOutcome::blue_win);
  auto back = cc::from_message(out[1].decisions[0]);
  EXPECT_EQ(back.obs, s.obs);
  EXPECT_EQ(back.action, 4);
  EXPECT_EQ(back.logp, s.logp);
  EXPECT_EQ(back.value, s.value);
  EXPECT_EQ(back.reward, s.reward);
  EXPECT_TRUE(back.last);
  m.trajectories = {cc::Trajectory(msg::Trajectory::kMaxDecisions + 1, s)};
  EXPECT_THROW(cc::to_messages(m), Error);
}

}  // namespace
