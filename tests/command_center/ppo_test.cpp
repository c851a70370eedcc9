// PPO: the loss terms' gradients agree with finite differences; a checkpoint resumes the next
// update bit for bit; a short training run learns (the trained policy beats the untrained
// one against the FSM on a fixed seed set); config errors name the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "observations.hpp"
#include "swarm/cc/evaluate.hpp"
#include "swarm/cc/trainer.hpp"
#include "swarm/core/error.hpp"
#include "swarm/sim/scenario.hpp"
#include "support/temp_files.hpp"

namespace {

using namespace swarm;

cc::TrainConfig tiny() {
  cc::TrainConfig c;
  c.network.stream_hidden = 8;
  c.network.hidden = 16;
  c.matches_per_episode = 1;
  c.team_sizes = {3};
  c.ppo.minibatch = 64;
  c.ppo.epochs = 2;
  return c;
}

sim::Scenario scenario(int max_steps) {
  auto s = sim::load_scenario(std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper-3v3.yaml");
  s.max_steps = max_steps;
  return s;
}

TEST(Ppo, LossGradientsMatchFiniteDifferences) {
  auto c = tiny();
  c.ppo.lambda1 = 0.3;  // every term weighs
  c.ppo.lambda2 = 0.7;
  c.ppo.entropy = 0.2;
  cc::Ppo ppo(c);
  auto& net = ppo.net();
  net->to(torch::kFloat64);
  {
    torch::NoGradGuard g;
    for (auto& p : net->parameters()) p.normal_(0, 0.3);
  }
  std::mt19937_64 rng(11);
  std::vector<msg::Observation> obs;
  for (int k = 0; k < 6; ++k) obs.push_back(test::random_observation(rng, k % 3, (k + 1) % 4, static_cast<std::uint16_t>(k + 1)));
  std::vector<const msg::Observation*> ptrs;
  for (const auto& o : obs) ptrs.push_back(&o);
  auto b = cc::make_batch(ptrs, {});
  for (auto* t : {&b.own, &b.mates, &b.mate_dist, &b.enemies, &b.extra, &b.direct, &b.template_p}) *t = t->to(torch::kFloat64);
  auto actions = b.state.clone();  // staying is always allowed
  torch::Tensor old;
  {
    torch::NoGradGuard g;
    old = net->forward(b).logp_row.gather(1, actions.view({-1, 1})).squeeze(1) + 0.05;  // ratios inside the clip
  }
  auto adv = torch::tensor({1.0, -0.5, 0.3, 2.0, -1.0, 0.7}, torch::kFloat64);
  auto ret = torch::tensor({0.5, 1.5, -0.2, 0.0, 1.0, 3.0}, torch::kFloat64);
  // The actor's terms move the streams and the policy head; the value loss moves the critic
  // head only (it reads the streams' features detached): check each against its own loss.
  auto actor = [&] {
    auto l = ppo.loss(b, actions, old, adv, ret);
    return l.total - l.value;
  };
  auto critic = [&] { return ppo.loss(b, actions, old, adv, ret).value; };
  int checked = 0;
  for (auto& kv : net->named_parameters()) {
    const bool is_critic = kv.key().rfind("critic", 0) == 0;
    auto total = [&] { return is_critic ? critic() : actor(); };
    net->zero_grad();
    total().backward();
    auto p = kv.value();
    auto flat = p.view(-1);
    auto grad = p.grad().view(-1);
    for (std::int64_t i = 0; i < flat.size(0); i += std::max<std::int64_t>(1, flat.size(0) / 3)) {
      const double eps = 1e-6, x = flat[i].item<double>();
      torch::NoGradGuard g;
      flat[i] = x + eps;
      double up = total().item<double>();
      flat[i] = x - eps;
      double down = total().item<double>();
      flat[i] = x;
      double numeric = (up - down) / (2 * eps), analytic = grad[i].item<double>();
      EXPECT_NEAR(analytic, numeric, 1e-5 + 1e-4 * std::abs(numeric)) << kv.key() << "[" << i << "]";
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Ppo, TheRegularisersPullTowardsTheTemplateAndTowardsStaying) {
  auto c = tiny();
  cc::Ppo ppo(c);
  std::mt19937_64 rng(12);
  std::vector<msg::Observation> obs;
  for (int k = 0; k < 4; ++k) obs.push_back(test::random_observation(rng, 1, 1));
  std::vector<const msg::Observation*> ptrs;
  for (const auto& o : obs) ptrs.push_back(&o);
  auto b = cc::make_batch(ptrs, {});
  auto zeros = torch::zeros({4});
  auto l = ppo.loss(b, b.state, zeros, zeros, zeros);
  // At the start P is the softened P^t: close, but not equal (template_weight < 1).
  EXPECT_GT(l.template_distance.item<float>(), 0.0f);
  EXPECT_GT(l.offdiagonal.item<float>(), 0.0f);
  EXPECT_LT(l.offdiagonal.item<float>(), 1.0f);
}

// What the rollout stores is what PPO's ratio needs: log P(state, successor) under the network
// that served the decision (the update's first ratios are then exactly 1).
TEST(Ppo, TheRolloutStoresTheLogProbabilityOfTheSuccessorItDrew) {
  auto c = tiny();
  cc::Ppo ppo(c);
  auto s = scenario(60);
  agent::MatchOptions o;
  o.seed = 7;
  o.red.decider = agent::DeciderKind::pfsm_drl;
  cc::RolloutServer server(msg::Team::red, c.reward, &ppo.net(), true, 3);
  o.red_server = &server;
  agent::play_match(s, o);
  std::vector<const msg::Observation*> obs;
  std::vector<std::int64_t> actions;
  std::vector<float> stored;
  const auto trajectories = server.take_trajectories();
  for (const auto& t : trajectories)
    for (const auto& smp : t) {
      obs.push_back(&smp.obs);
      actions.push_back(smp.action);
      stored.push_back(smp.logp);
    }
  ASSERT_GT(obs.size(), 20u);
  torch::NoGradGuard g;
  ppo.net()->eval();
  auto out = ppo.net()->forward(cc::make_batch(obs, ppo.net()->normaliser()));
  auto logp = out.logp_row.gather(1, torch::tensor(actions).view({-1, 1})).squeeze(1);
  int uncertain = 0;
  for (std::size_t k = 0; k < stored.size(); ++k) {
    EXPECT_NEAR(stored[k], logp[static_cast<std::int64_t>(k)].item<float>(), 1e-4) << "decision " << k;
    uncertain += stored[k] < -1e-3f;
  }
  EXPECT_GT(uncertain, 0);  // the softened P^t is not one-hot: some draws had P < 1
}

// R_d is a deadlock, not a confident decision: it fires only where the rules would leave.
TEST(Reward, TheDeadlockPenaltyFiresOnlyWhereTheRulesWouldLeave) {
  cc::RewardConfig c;
  c.r_s = c.r_c = c.step = 0;
  const int track = 1;
  const float stay[5] = {0.0f, 0.995f, 0.005f, 0, 0};     // P keeps Track
  const float leave_rule[5] = {0.0f, 0.1f, 0.9f, 0, 0};   // P^t: Track -> Escape
  const float stay_rule[5] = {0.0f, 0.9f, 0.1f, 0, 0};    // P^t: stay in Track
  const float open[5] = {0.0f, 0.9f, 0.1f, 0, 0};         // P leaves 10% off the diagonal
  EXPECT_DOUBLE_EQ(cc::decision_reward(c, stay, leave_rule, track, track), -c.lambda_d);
  EXPECT_DOUBLE_EQ(cc::decision_reward(c, stay, stay_rule, track, track), 0.0);
  EXPECT_DOUBLE_EQ(cc::decision_reward(c, open, leave_rule, track, track), 0.0);
  // R_t: r_s times P's mass on the rules' successor, minus r_c for a switch.
  c.r_s = 1, c.r_c = 0.5;
  EXPECT_NEAR(cc::decision_reward(c, open, leave_rule, track, 2), 0.1 - 0.5, 1e-6);
}

TEST(Ppo, ACheckpointResumesTheNextUpdateBitForBit) {
  torch::set_num_threads(1);
  test::TempDir dir;
  auto s = scenario(120);
  auto c = tiny();
  c.episodes = 2;
  cc::Trainer straight(c, s);
  straight.run("", false, nullptr);
  auto path = (dir.path() / "ck.pt").string();
  auto first = c;
  first.episodes = 1;
  cc::Trainer a(first, s);
  a.run(path, false, nullptr);
  ASSERT_TRUE(std::filesystem::exists(path));
  cc::Trainer b(c, s);
  b.run(path, true, nullptr);
  EXPECT_EQ(b.next_episode(), 2);
  auto pa = straight.ppo().net()->parameters();
  auto pb = b.ppo().net()->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "parameter " << i;
  // The served model is the checkpoint's network.
  auto m = cc::load_model(path);
  EXPECT_EQ(m.version, 2u);  // saved after two episodes
}

TEST(Ppo, TheEvolutionStrategyMovesTheDirectPathAndResumesBitForBit) {
  torch::set_num_threads(1);
  test::TempDir dir;
  auto s = scenario(120);
  auto c = tiny();
  c.es.population = 2;
  c.episodes = 2;
  cc::Trainer straight(c, s);
  EXPECT_EQ(torch::count_nonzero(straight.ppo().net()->direct()->weight).item<std::int64_t>(), 0);
  straight.run("", false, nullptr);
  auto moved = straight.ppo().net()->direct()->weight;
  EXPECT_GT(torch::count_nonzero(moved).item<std::int64_t>(), 0);
  // Only the bias and the condition and missile inputs move (P^t's inputs are not perturbed).
  EXPECT_EQ(torch::count_nonzero(moved.narrow(1, 9, cc::kDirect - 9)).item<std::int64_t>(), 0);
  auto path = (dir.path() / "es.pt").string();
  auto first = c;
  first.episodes = 1;
  cc::Trainer a(first, s);
  a.run(path, false, nullptr);
  cc::Trainer b(c, s);
  b.run(path, true, nullptr);
  auto pa = straight.ppo().net()->parameters();
  auto pb = b.ppo().net()->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "parameter " << i;
  // A model saved with the path serves it.
  EXPECT_TRUE(cc::load_model(path).net->direct());
}

// Each es.perturb moves the direct path's columns it names and no other, and the centre (the
// unperturbed path) is played and counted apart from the population.
TEST(Ppo, EachPerturbationMovesItsOwnColumns) {
  torch::set_num_threads(1);
  auto s = scenario(512);  // long enough for fights: members that tie take no step
  const int none = cc::kExtra + 1, clock = cc::kExtra + 2, bias = cc::kDirect;
  for (const char* perturb : {"no_enemy", "context", "biases", "all"}) {
    SCOPED_TRACE(perturb);
    auto c = tiny();
    c.es.population = 3;
    c.es.sigma = 2.0;
    c.matches_per_episode = 2;
    c.episodes = 1;
    c.es.perturb = perturb;
    cc::Trainer t(c, s);
    auto log = t.episode(0);
    EXPECT_EQ(log.matches, 2 * 3 * c.matches_per_episode);
    EXPECT_EQ(log.centre_matches, c.matches_per_episode);
    auto& d = t.ppo().net()->direct();
    auto w = torch::cat({d->weight.detach(), d->bias.detach().unsqueeze(1)}, 1);  // [25, kDirect + 1]
    const std::string p = perturb;
    for (int j = 0; j <= cc::kDirect; ++j) {
      const bool moves = p == "all" || (p == "biases" && j == bias) ||
                         (p == "no_enemy" && (j == none || j == clock)) || (p == "context" && j >= cc::kExtra && j < bias);
      const auto nonzero = torch::count_nonzero(w.select(1, j)).item<std::int64_t>();
      if (moves) {
        EXPECT_GT(nonzero, 0) << "column " << j;
      } else {
        EXPECT_EQ(nonzero, 0) << "column " << j;
      }
    }
  }
}

TEST(Ppo, ShortTrainingLearnsToBeatTheUntrainedPolicy) {
  // PFSM-RL's linear policy, trained for a few episodes with a larger step size, against
  // the FSM in 3v3; then both policies play the same 24 seeds.
  torch::set_num_threads(1);
  auto s = scenario(512);
  auto c = tiny();
  c.linear = true;
  c.episodes = 30;
  c.matches_per_episode = 4;
  c.ppo.actor_lr = 3e-2;
  c.ppo.epochs = 4;
  c.ppo.target_kl = 0;
  cc::Trainer untrained(c, s), trained(c, s);
  trained.run("", false, nullptr);
  cc::EvalSetup setup;  // against the FSM, as red: the side it trained on
  setup.sides = cc::Sides::red;
  cc::Player before, after;
  before.decider = after.decider = agent::DeciderKind::pfsm_rl;
  before.linear = cc::export_linear(untrained.ppo().net());
  after.linear = cc::export_linear(trained.ppo().net());
  auto r0 = cc::evaluate(s, before, setup, 3, 24, 5000);
  auto r1 = cc::evaluate(s, after, setup, 3, 24, 5000);
  std::printf("untrained: %d wins %d draws %d losses; trained: %d wins %d draws %d losses\n", r0.wins(), r0.draws(),
              r0.losses(), r1.wins(), r1.draws(), r1.losses());
  // Beating it: more wins than losses, by a clear margin over the untrained policy's.
  EXPECT_GT(r1.wins() - r1.losses(), r0.wins() - r0.losses() + 8);
  EXPECT_GT(r1.mean(&cc::GameFigures::reward), r0.mean(&cc::GameFigures::reward));
}

TEST(Ppo, TheEvolutionStrategyLearnsToBeatTheRuleTemplate) {
  // The "a short training test that beats P^t on a fixed small seed set": the
  // strategy on the no-enemy-in-view decisions, a few episodes in 3v3 against the FSM; then
  // the trained network and P^t (the untrained one) play the same 24 seeds as red.
  torch::set_num_threads(1);
  auto s = scenario(512);
  auto c = tiny();
  c.episodes = 10;
  c.matches_per_episode = 4;
  c.rollout_threads = 2;
  c.es.population = 6;
  c.es.sigma = 2.0;
  c.es.lr = 0.5;
  c.es.perturb = "no_enemy";
  cc::Trainer untrained(c, s), trained(c, s);
  trained.run("", false, nullptr);
  cc::EvalSetup setup;
  setup.sides = cc::Sides::red;
  cc::Player before, after;
  before.decider = after.decider = agent::DeciderKind::pfsm_drl;
  before.network = &untrained.ppo().net();
  after.network = &trained.ppo().net();
  auto r0 = cc::evaluate(s, before, setup, 3, 24, 5000);
  auto r1 = cc::evaluate(s, after, setup, 3, 24, 5000);
  std::printf("P^t (untrained): %d wins %d draws %d losses; trained: %d wins %d draws %d losses\n", r0.wins(), r0.draws(),
              r0.losses(), r1.wins(), r1.draws(), r1.losses());
  EXPECT_GE(r1.wins(), r0.wins() + 4);
}

TEST(Ppo, ConfigErrorsNameTheFileAndLine) {
  test::TempDir dir;
  auto path = (dir.path() / "bad.yaml").string();
  std::ofstream(path) << "episodes: 10\nppo:\n  clip: 0.2\n  gama: 0.9\n";
  try {
    cc::load_train_config(path);
    FAIL() << "an unknown key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gama"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "episodes: -3\n";
  EXPECT_THROW(cc::load_train_config(path), Error);
  auto good = cc::load_train_config(std::string(SWARM_SOURCE_DIR) + "/deploy/train/ppo.yaml");
  EXPECT_EQ(good.ppo.gamma, 0.98);
  EXPECT_EQ(good.network.hidden, 512);
  EXPECT_THROW(cc::load_model((dir.path() / "none.pt").string()), Error);
  std::ofstream(dir.path() / "junk.pt") << "not a model";
  EXPECT_THROW(cc::load_model((dir.path() / "junk.pt").string()), Error);
}

}  // namespace
