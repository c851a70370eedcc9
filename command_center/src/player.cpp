#include "swarm/cc/player.hpp"

#include <fmt/format.h>

#include "swarm/cc/reward.hpp"

namespace swarm::cc {

PolicyNet* PlayerLoader::network(const std::string& model_file) {
  auto it = models_.find(model_file);
  if (it == models_.end()) it = models_.emplace(model_file, load_model(model_file)).first;
  return &it->second.net;
}

std::uint32_t PlayerLoader::version(const std::string& model_file) {
  network(model_file);
  return models_.at(model_file).version;
}

Player PlayerLoader::load(const agent::PlayerSpec& spec) {
  Player p;
  p.decider = spec.decider;
  p.label = spec.label();
  if (!spec.model_file.empty()) {
    p.network = network(spec.model_file);
    p.runs = fmt::format("network {} (version {})", spec.model_file, version(spec.model_file));
  } else if (!spec.policy_file.empty()) {
    p.linear = agent::load_linear_policy(spec.policy_file);
    p.runs = "linear policy " + spec.policy_file;
  } else if (!spec.plugin_file.empty()) {
    p.plugin = agent::DeciderPlugin::load(spec.plugin_file);
    p.runs = "plugin " + spec.plugin_file;
  } else {
    const bool pfsm = spec.decider == agent::DeciderKind::pfsm_drl || spec.decider == agent::DeciderKind::pfsm_rl;
    p.runs = pfsm ? "P^t" : "rules";
  }
  return p;
}

agent::AgentConfig agent_config(const Player& p, double decision_period_s) {
  agent::AgentConfig c;
  c.decider = p.decider;
  c.decision_period_s = decision_period_s;
  if (p.decider == agent::DeciderKind::pfsm_rl) c.decider_config.policy = p.linear;
  if (p.decider == agent::DeciderKind::plugin) c.decider_config.plugin = p.plugin;
  return c;
}

Game play_game(const sim::Scenario& s, const Player& red, const Player& blue, const GameOptions& o) {
  agent::MatchOptions m;
  m.seed = o.seed;
  m.red = agent_config(red, o.decision_period_s);
  m.blue = agent_config(blue, o.decision_period_s);
  m.states = o.states;
  auto net = [](const Player& p) { return p.decider == agent::DeciderKind::pfsm_drl ? p.network : nullptr; };
  // Every team is scored; a team whose player has a network is served its P too.
  RolloutServer red_server(msg::Team::red, o.reward, net(red), false, o.seed);
  RolloutServer blue_server(msg::Team::blue, o.reward, net(blue), false, o.seed);
  m.red_server = &red_server;
  m.blue_server = &blue_server;
  Game g;
  g.result = agent::play_match(s, m);
  g.red_reward = red_server.mean_reward();
  g.blue_reward = blue_server.mean_reward();
  return g;
}

}  // namespace swarm::cc
