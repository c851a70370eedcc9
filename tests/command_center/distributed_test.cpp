// Distributed training over the DDS layer (loopback): a learner and one rollout worker (each
// its own participant) train exactly what `swarm train` trains in process on the same seeds;
// two data-parallel learners (c10d, Gloo) step together;
// a worker of another config is refused and the run goes on with the others; the messages
// carry a match's trajectories whole. The kill -9 and multi-host cases are in
// tests/deploy/lan/training_test.sh.
#include "swarm/cc/distributed.hpp"

#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "support/dds_helpers.hpp"
#include "swarm/cc/learners.hpp"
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

// Two data-parallel learners (threads here, processes in `swarm train --learners 2`): rank 0
// plays in process and hands the rollout to rank 1; both step the same way (equal networks),
// and what they learn is the single learner's up to the rounding of the summed gradients.
TEST(Learners, TwoRanksStepTogetherAndLearnWhatOneLearns) {
  torch::set_num_threads(1);
  auto c = tiny();
  c.episodes = 2;
  c.ppo.minibatch = 100;  // odd shares: 50 and 50, and a last minibatch split unevenly
  const auto s = scenario();
  const auto local = in_process(c, s);
  std::vector<cc::EpisodeLog> logs[2];
  std::vector<torch::Tensor> params[2];
  std::string error[2];
  // Made here, one after the other: a network's initialisation draws from libtorch's global
  // generator, which two threads must not share at once (two processes do not).
  std::unique_ptr<cc::Trainer> trainers[2] = {std::make_unique<cc::Trainer>(c, s), std::make_unique<cc::Trainer>(c, s)};
  auto rank = [&](int r) {
    try {
      cc::LearnerGroupOptions go;
      go.rank = r;
      go.size = 2;
      go.store_port = 29731;
      go.timeout_s = 60;
      cc::LearnerGroup group(go);
      auto& t = *trainers[r];
      t.ppo().set_sync(&group);
      if (r == 0)
        t.set_rollout_source([&](const cc::EpisodePlan& plan, cc::PolicyNet& net) {
          auto out = cc::play_rollout(c, s, plan.team_size, net, plan.matches);
          group.broadcast(cc::encode_rollout(out));
          return out;
        });
      else
        t.set_rollout_source(
            [&](const cc::EpisodePlan&, cc::PolicyNet&) { return cc::decode_rollout(group.broadcast({})); });
      const auto state = group.broadcast(r == 0 ? t.state() : std::string());
      if (r != 0) t.set_state(state, "rank 0's state");
      t.run("", false, [&](const cc::EpisodeLog& e) { logs[r].push_back(e); });
      for (auto& p : t.ppo().net()->parameters()) params[r].push_back(p.detach().clone());
    } catch (const std::exception& e) {
      error[r] = e.what();
    }
  };
  std::thread other(rank, 1);
  rank(0);
  other.join();
  ASSERT_EQ(error[0], "");
  ASSERT_EQ(error[1], "");
  ASSERT_EQ(logs[0].size(), 2u);
  ASSERT_EQ(logs[1].size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    EXPECT_EQ(logs[0][e].wins, local.logs[e].wins);
    EXPECT_EQ(logs[1][e].update.samples, local.logs[e].update.samples);
    EXPECT_NEAR(logs[0][e].update.policy_loss, local.logs[e].update.policy_loss, 1e-5);
    EXPECT_EQ(logs[0][e].update.minibatches, logs[1][e].update.minibatches);
  }
  ASSERT_EQ(params[0].size(), local.parameters.size());
  for (std::size_t i = 0; i < params[0].size(); ++i) {
    EXPECT_TRUE(torch::equal(params[0][i], params[1][i])) << "parameter " << i << ": the ranks differ";
    EXPECT_TRUE(torch::allclose(params[0][i], local.parameters[i], 1e-4, 1e-6)) << "parameter " << i;
  }
}

TEST(Learners, ARolloutSurvivesItsBytes) {
  cc::EpisodeRollout r;
  r.stats.decisions = 3;
  r.stats.forwards = 2;
  r.stats.inference_ms = 1.25;
  cc::Sample smp;
  smp.obs.vehicle_id = 5;
  smp.action = 2;
  r.matches.push_back({4, msg::MatchOutcome::red_win, 0.5, {{smp, smp}, {smp}}});
  r.matches.push_back({9, msg::MatchOutcome::draw, -0.25, {}});
  auto bytes = cc::encode_rollout(r);
  auto back = cc::decode_rollout(bytes);
  ASSERT_EQ(back.matches.size(), 2u);
  EXPECT_EQ(back.matches[0].match, 4u);
  EXPECT_EQ(back.matches[0].trajectories.size(), 2u);
  EXPECT_EQ(back.matches[0].trajectories[0][1].obs, smp.obs);
  EXPECT_EQ(back.matches[1].outcome, msg::MatchOutcome::draw);
  EXPECT_EQ(back.matches[1].mean_reward, -0.25);
  EXPECT_TRUE(back.matches[1].trajectories.empty());
  EXPECT_EQ(back.stats.inference_ms, 1.25);
  bytes.resize(bytes.size() - 3);
  EXPECT_THROW(cc::decode_rollout(bytes), Error);
}

// The worker's side of the protocol, driven by hand: two orders written back to back (a learner
// giving a busy worker a dead worker's matches) are both played; trajectories carry each order.
TEST(Distributed, AWorkerPlaysTwoOrdersWrittenBackToBack) {
  torch::set_num_threads(1);
  const auto c = tiny();
  const auto s = scenario();
  const int domain = 177;
  WorkerThread w(c, s, domain, "queued");
  auto p = dds::Participant::create(test::options(backend(), domain, "test-learner"));
  std::mutex mu;
  std::map<std::uint64_t, std::set<std::uint32_t>> matches;  // order -> matches seen
  std::optional<msg::WorkerStatus> status;
  auto sr = p.reader<msg::WorkerStatus>(dds::topic::kTrainWorker, {},
                                        [&](const msg::WorkerStatus& x, const dds::SampleInfo&) {
                                          std::lock_guard lock(mu);
                                          status = x;
                                        });
  auto tr = p.reader<msg::Trajectory>(dds::topic::kTrainTrajectory, {},
                                      [&](const msg::Trajectory& t, const dds::SampleInfo&) {
                                        std::lock_guard lock(mu);
                                        matches[t.order_id].insert(t.match);
                                      });
  auto mw = p.writer<msg::ModelChunk>(dds::topic::kTrainModel);
  auto ow = p.writer<msg::RolloutOrder>(dds::topic::kTrainOrder);
  ASSERT_TRUE(test::eventually(
      [&] {
        std::lock_guard lock(mu);
        return status.has_value();
      },
      30s));
  cc::Ppo ppo(c);
  const auto bytes = ppo.model_bytes(0);
  ASSERT_LE(bytes.size(), msg::ModelChunk::kMaxBytes);
  msg::ModelChunk chunk;
  chunk.run = 42;
  chunk.count = 1;
  chunk.size = static_cast<std::uint32_t>(bytes.size());
  chunk.data.assign(bytes.begin(), bytes.end());
  ASSERT_TRUE(mw.write(chunk));
  msg::RolloutOrder o;
  o.worker = status->worker;
  o.run = 42;
  o.team_size = 2;
  o.config_hash = cc::rollout_config_hash(c, s);
  o.order_id = 1;
  o.matches = {{0, 11, 12}, {1, 13, 14}};
  ASSERT_TRUE(ow.write(o));
  o.order_id = 2;
  o.matches = {{2, 15, 16}};
  ASSERT_TRUE(ow.write(o));
  EXPECT_TRUE(test::eventually(
      [&] {
        std::lock_guard lock(mu);
        return matches[1] == std::set<std::uint32_t>{0, 1} && matches[2] == std::set<std::uint32_t>{2};
      },
      60s))
      << "both orders' matches";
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
