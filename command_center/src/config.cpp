#include "swarm/cc/config.hpp"

#include "swarm/core/data.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::cc {
namespace {

void maybe(yaml::Fields& f, const char* key, double& v, double lo, double hi) { v = f.number_or(key, v, lo, hi); }
void maybe(yaml::Fields& f, const char* key, int& v, int lo, int hi) { v = f.integer_or(key, v, lo, hi); }

}  // namespace

TrainConfig load_train_config(const std::string& path, TrainConfig c) {
  yaml::Fields f(yaml::load_file(path, "training config"), path);
  if (auto n = f.find("seed")) c.seed = static_cast<std::uint64_t>(n->integer(limits::kSeed.lo, limits::kSeed.hi));
  maybe(f, "episodes", c.episodes, limits::kEpisodes.lo, limits::kEpisodes.hi);
  maybe(f, "matches_per_episode", c.matches_per_episode, limits::kMatches.lo, limits::kMatches.hi);
  if (auto n = f.find("team_sizes")) {
    c.team_sizes.clear();
    for (const auto& x : n->items("a list of team sizes", 1))
      c.team_sizes.push_back(static_cast<int>(x.integer(limits::kTeamSize.lo, limits::kTeamSize.hi)));
  }
  c.scenario = data::find(f.text_or("scenario", c.scenario), path);
  c.enemy = f.text_or("enemy", c.enemy);
  maybe(f, "decision_period_s", c.decision_period_s, limits::kDecisionPeriodS.lo, limits::kDecisionPeriodS.hi);
  maybe(f, "threads", c.threads, limits::kThreads.lo, limits::kThreads.hi);
  maybe(f, "rollout_threads", c.rollout_threads, limits::kThreads.lo, limits::kThreads.hi);
  c.linear = f.boolean_or("linear", c.linear);
  if (f.has("network")) {
    auto g = f.sub("network");
    maybe(g, "stream_hidden", c.network.stream_hidden, 4, 4096);
    maybe(g, "hidden", c.network.hidden, 4, 8192);
    maybe(g, "attention_tau_m", c.network.attention_tau_m, 1e-3, 1e3);
    maybe(g, "template_weight", c.network.template_weight, 0, 10);
    c.network.direct = g.boolean_or("direct", c.network.direct);
    c.network.zero_head = g.choice_or("head_init", c.network.zero_head ? std::string("zero") : std::string("random"),
                                      {"zero", "random"}) == "zero";
  }
  if (f.has("ppo")) {
    auto g = f.sub("ppo");
    auto& p = c.ppo;
    maybe(g, "clip", p.clip, 0, 1);
    maybe(g, "gamma", p.gamma, 0, 1);
    maybe(g, "gae_lambda", p.gae_lambda, 0, 1);
    maybe(g, "actor_lr", p.actor_lr, 0, 1);
    maybe(g, "critic_lr", p.critic_lr, 0, 1);
    maybe(g, "epochs", p.epochs, 1, 1000);
    maybe(g, "minibatch", p.minibatch, 1, 1 << 20);
    maybe(g, "entropy", p.entropy, 0, 10);
    maybe(g, "max_grad_norm", p.max_grad_norm, 0, 1e6);
    maybe(g, "target_kl", p.target_kl, 0, 1e3);
    maybe(g, "lambda1", p.lambda1, 0, 1e3);
    maybe(g, "lambda2", p.lambda2, 0, 1e3);
  }
  if (f.has("es")) {
    auto g = f.sub("es");
    auto& e = c.es;
    maybe(g, "population", e.population, 0, 100000);
    maybe(g, "sigma", e.sigma, 1e-6, 100);
    maybe(g, "lr", e.lr, 0, 100);
    e.perturb = g.choice_or("perturb", e.perturb, {"conditions", "biases", "no_enemy", "context", "all"});
    for (auto [key, v] : {std::pair{"win", &e.win}, {"loss", &e.loss}, {"draw", &e.draw}, {"kills", &e.kills}, {"switches", &e.switches}})
      maybe(g, key, *v, -1e3, 1e3);
  }
  if (f.has("reward")) {
    auto g = f.sub("reward");
    auto& r = c.reward;
    for (auto [key, v] : {std::pair{"r_s", &r.r_s}, {"r_c", &r.r_c}, {"lambda_d", &r.lambda_d},
                          {"deadlock_mass", &r.deadlock_mass}, {"lambda_j", &r.lambda_j}, {"eta", &r.eta},
                          {"hit", &r.hit}, {"team_kill", &r.team_kill}, {"death", &r.death}, {"win", &r.win},
                          {"loss", &r.loss}, {"draw", &r.draw}, {"step", &r.step}})
      maybe(g, key, *v, -1e3, 1e3);
  }
  f.finish();
  return c;
}

}  // namespace swarm::cc
