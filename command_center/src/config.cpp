#include "swarm/cc/config.hpp"

#include <yaml-cpp/yaml.h>

#include "swarm/core/yaml.hpp"

namespace swarm::cc {
namespace {

using yaml::Fields;

void maybe(Fields& f, const char* key, double& v, double lo, double hi) {
  if (f.has(key)) v = f.number(key, lo, hi);
}
void maybe(Fields& f, const char* key, int& v, int lo, int hi) {
  if (f.has(key)) v = f.integer(key, lo, hi);
}

}  // namespace

TrainConfig load_train_config(const std::string& path, TrainConfig c) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(fmt::format("{}: cannot open the training config", path));
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}:{}: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  Fields f(root, path, "");
  if (f.has("seed")) c.seed = static_cast<std::uint64_t>(f.integer("seed", 0, 1 << 30));
  maybe(f, "episodes", c.episodes, 1, 1000000);
  maybe(f, "matches_per_episode", c.matches_per_episode, 1, 100000);
  if (f.has("team_sizes")) {
    auto n = f.get("team_sizes");
    if (!n.IsSequence() || n.size() == 0) f.fail(n, "must be a list of team sizes", "team_sizes");
    c.team_sizes.clear();
    for (const auto& x : n) {
      int v = 0;
      try {
        v = x.as<int>();
      } catch (const YAML::Exception&) {
        f.fail(x, "must be an integer", "team_sizes");
      }
      if (v < 1 || v > 50) f.fail(x, fmt::format("{} is out of range [1, 50]", v), "team_sizes");
      c.team_sizes.push_back(v);
    }
  }
  if (f.has("scenario")) c.scenario = f.text("scenario");
  if (f.has("enemy")) c.enemy = f.text("enemy");
  maybe(f, "decision_period_s", c.decision_period_s, 0.01, 10);
  maybe(f, "threads", c.threads, 1, 256);
  if (f.has("linear")) {
    auto n = f.get("linear");
    try {
      c.linear = n.as<bool>();
    } catch (const YAML::Exception&) {
      f.fail(n, "must be true or false", "linear");
    }
  }
  if (f.has("network")) {
    auto g = f.sub("network");
    maybe(g, "stream_hidden", c.network.stream_hidden, 4, 4096);
    maybe(g, "hidden", c.network.hidden, 4, 8192);
    maybe(g, "attention_tau_m", c.network.attention_tau_m, 1e-3, 1e3);
    maybe(g, "template_weight", c.network.template_weight, 0, 10);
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
  if (f.has("reward")) {
    auto g = f.sub("reward");
    auto& r = c.reward;
    for (auto [key, v] : {std::pair{"r_s", &r.r_s}, {"r_c", &r.r_c}, {"lambda_d", &r.lambda_d},
                          {"deadlock_mass", &r.deadlock_mass}, {"lambda_j", &r.lambda_j}, {"eta", &r.eta},
                          {"hit", &r.hit}, {"team_kill", &r.team_kill}, {"death", &r.death}, {"win", &r.win},
                          {"loss", &r.loss}, {"draw", &r.draw}, {"step", &r.step}})
      maybe(g, key, *v, -1e3, 1e3);
  }
  return c;
}

}  // namespace swarm::cc
