// The compound network: P is row-stochastic and respects the mask for any team size, the
// attention weights sum to 1, P starts as the (softened) rule template, and the linear policy
// exports to the agent's LinearPolicy with the same P.
#include <gtest/gtest.h>

#include "observations.hpp"
#include "swarm/agent/pfsm.hpp"
#include "swarm/cc/network.hpp"
#include "swarm/cc/ppo.hpp"
#include "swarm/core/error.hpp"
#include "support/temp_files.hpp"

namespace {

using namespace swarm;

std::vector<const msg::Observation*> pointers(const std::vector<msg::Observation>& v) {
  std::vector<const msg::Observation*> p;
  for (const auto& o : v) p.push_back(&o);
  return p;
}

// A small network with random weights everywhere (the head too, so that P is not just the
// template).
cc::PolicyNet random_small_net(std::uint64_t seed) {
  torch::manual_seed(seed);
  cc::NetworkConfig small;
  small.stream_hidden = 16;
  small.hidden = 32;
  cc::PolicyNet net(small);
  torch::NoGradGuard g;
  for (auto& p : net->parameters()) p.normal_(0, 0.5);
  return net;
}

void expect_valid(const torch::Tensor& P) {
  auto p = P.contiguous();
  for (std::int64_t b = 0; b < p.size(0); ++b) {
    agent::Matrix m;
    std::copy(p[b].data_ptr<float>(), p[b].data_ptr<float>() + 25, m.begin());
    EXPECT_EQ(agent::check_matrix(m), "") << "sample " << b;
    for (auto from : agent::kAllStates)
      for (auto to : agent::kAllStates) {
        if (!agent::allowed(from, to)) {
          EXPECT_EQ(agent::at(m, from, to), 0.0f);
        }
      }
  }
}

TEST(Network, RowsSumToOneAndRespectTheMaskFor1To20TeammatesAndEnemies) {
  auto net = random_small_net(3);
  torch::NoGradGuard g;
  std::mt19937_64 rng(1);
  for (int n : {0, 1, 2, 5, 9, 20}) {
    std::vector<msg::Observation> obs;
    for (int k = 0; k < 4; ++k) obs.push_back(test::random_observation(rng, std::max(0, n - k), n));
    auto out = net->forward(cc::make_batch(pointers(obs), {}));
    ASSERT_EQ(out.p.size(0), 4);
    EXPECT_TRUE(torch::isfinite(out.p).all().item<bool>()) << n;
    EXPECT_TRUE(torch::isfinite(out.value).all().item<bool>()) << n;
    expect_valid(out.p);
  }
}

TEST(Network, OneNetworkServesAnyBatchTheSameWay) {
  // An agent's P does not depend on who else is in the batch (padding is masked).
  auto net = random_small_net(4);
  torch::NoGradGuard g;
  std::mt19937_64 rng(2);
  std::vector<msg::Observation> obs{test::random_observation(rng, 2, 1), test::random_observation(rng, 9, 12)};
  auto alone = net->forward(cc::make_batch({&obs[0]}, {})).p;
  auto together = net->forward(cc::make_batch(pointers(obs), {})).p;
  EXPECT_TRUE(torch::allclose(alone[0], together[0], 1e-5, 1e-6));
}

TEST(Network, AttentionWeightsSumToOneOverRealTeammates) {
  auto dist = torch::tensor({{1.0f, 3.0f, 0.5f, 9.0f}, {2.0f, 2.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f, 1.0f}});
  auto mask = torch::tensor({{true, true, true, false}, {true, true, false, false}, {false, false, false, false}});
  auto w = cc::attention_weights(dist, mask, 2.0);
  EXPECT_NEAR(w[0].sum().item<float>(), 1.0f, 1e-6);
  EXPECT_NEAR(w[1].sum().item<float>(), 1.0f, 1e-6);
  EXPECT_EQ(w[2].sum().item<float>(), 0.0f);  // no teammate: no attention
  EXPECT_EQ(w[0][3].item<float>(), 0.0f);     // padding gets none
  EXPECT_GT(w[0][2].item<float>(), w[0][0].item<float>());  // nearer teammates weigh more
  EXPECT_GT(w[0][0].item<float>(), w[0][1].item<float>());
  EXPECT_NEAR(w[1][0].item<float>(), 0.5f, 1e-6);
}

TEST(Network, StartsWithTheRuleTemplatesDecisions) {
  // The head's last layer starts at zero: P is P^t softened, with P^t's argmax in every row.
  cc::PolicyNet net(cc::NetworkConfig{});
  std::mt19937_64 rng(5);
  std::vector<msg::Observation> obs;
  for (int k = 0; k < 16; ++k) obs.push_back(test::random_observation(rng, k % 4, k % 3));
  torch::NoGradGuard g;
  auto P = net->forward(cc::make_batch(pointers(obs), {})).p.contiguous();
  for (std::size_t b = 0; b < obs.size(); ++b) {
    agent::Matrix served, rule;
    std::copy(P[static_cast<std::int64_t>(b)].data_ptr<float>(), P[static_cast<std::int64_t>(b)].data_ptr<float>() + 25, served.begin());
    std::copy(obs[b].template_p.begin(), obs[b].template_p.end(), rule.begin());
    for (auto s : agent::kAllStates) EXPECT_EQ(agent::pfsm_step(served, s), agent::pfsm_step(rule, s)) << b;
  }
}

// The direct path's inputs: the two context bits and the clock, which counts only with no
// enemy in view, and the batch carries the same row.
TEST(Network, TheDirectPathSeesTheClockOnlyWithNoEnemyInView) {
  std::mt19937_64 rng(9);
  auto alone = test::random_observation(rng, 2, 0);
  auto fighting = test::random_observation(rng, 2, 2);
  alone.conditions[0] = 0;
  fighting.conditions[0] = 0.2f;
  for (auto* o : {&alone, &fighting})
    for (auto& s : o->own_window) s.time_s += 30 - o->own_window.back().time_s;  // now: 30 s into the match
  auto a = cc::direct_inputs(alone), f = cc::direct_inputs(fighting);
  EXPECT_EQ(a[cc::kExtra], 0.0f);
  EXPECT_EQ(a[cc::kExtra + 1], 1.0f);
  EXPECT_FLOAT_EQ(a[cc::kExtra + 2], 30 / cc::kClockScaleS);
  EXPECT_EQ(f[cc::kExtra], 1.0f);
  EXPECT_EQ(f[cc::kExtra + 1], 0.0f);
  EXPECT_EQ(f[cc::kExtra + 2], 0.0f);
  std::vector<msg::Observation> both{alone, fighting};
  auto b = cc::make_batch(pointers(both), {});
  for (int j = 0; j < cc::kDirect; ++j) {
    EXPECT_EQ(b.direct[0][j].item<float>(), a[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(b.direct[1][j].item<float>(), f[static_cast<std::size_t>(j)]) << j;
  }
}

// A model with a NaN weight (diverged or damaged) is refused on load, the parameter named.
TEST(Network, AModelWithANanWeightIsRefused) {
  test::TempDir dir;
  cc::TrainConfig c;
  c.network.stream_hidden = 16;
  c.network.hidden = 32;
  cc::Ppo ppo(c);
  const auto path = (dir.path() / "nan.pt").string();
  {
    torch::NoGradGuard g;
    auto params = ppo.net()->named_parameters();
    params[params.keys().back()].view(-1)[0] = std::nanf("");
  }
  ppo.save_model(path, 1);
  try {
    cc::load_model(path);
    FAIL() << "a model with a NaN weight loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": parameter '"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("holds NaN or Inf"), std::string::npos) << e.what();
  }
}

// A model saved before the clock input (a direct path of kDirectWithoutClock inputs) still
// loads and serves; a checkpoint of the other width is refused by name.
TEST(Network, ModelsWithoutTheClockInputStillLoad) {
  test::TempDir dir;
  cc::TrainConfig c;
  c.network.stream_hidden = 16;
  c.network.hidden = 32;
  c.network.direct_inputs = cc::kDirectWithoutClock;
  cc::Ppo old(c);
  const auto path = (dir.path() / "old.pt").string();
  old.save_model(path, 3);
  auto m = cc::load_model(path);
  ASSERT_TRUE(m.net->direct());
  EXPECT_EQ(m.net->direct()->weight.size(1), cc::kDirectWithoutClock);
  std::mt19937_64 rng(5);
  std::vector<msg::Observation> obs;
  for (int k = 0; k < 4; ++k) obs.push_back(test::random_observation(rng, k, 1));
  torch::NoGradGuard g;
  expect_valid(m.net->forward(cc::make_batch(pointers(obs), {})).p);
  std::mt19937_64 r;
  old.save(path, 1, r);
  cc::TrainConfig now = c;
  now.network.direct_inputs = cc::kDirect;
  cc::Ppo current(now);
  try {
    current.load(path, r);
    FAIL() << "a checkpoint of another direct width was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("direct path of 36 inputs"), std::string::npos) << e.what();
  }
}

TEST(Network, LinearPolicyExportsToTheAgentsFormatWithTheSameP) {
  torch::manual_seed(6);
  cc::PolicyNet net(cc::NetworkConfig{}, true);
  {
    torch::NoGradGuard g;
    for (auto& p : net->parameters()) p.normal_(0, 1);
  }
  auto policy = cc::export_linear(net);
  std::mt19937_64 rng(7);
  auto o = test::random_observation(rng, 2, 2);
  torch::NoGradGuard g;
  auto P = net->forward(cc::make_batch({&o}, {})).p.contiguous();
  std::array<float, agent::kFeatures> f;
  std::copy(o.conditions.begin(), o.conditions.end(), f.begin());
  auto m = policy.matrix(f);
  for (int k = 0; k < 25; ++k) EXPECT_NEAR(m[static_cast<std::size_t>(k)], P[0][k].item<float>(), 1e-5) << k;
}

}  // namespace
