// A player as the command center plays it: a decider and what it runs on (pfsm-drl's network,
// pfsm-rl's linear policy), loaded from an agent::PlayerSpec, the same on either side. One
// game between two players in process: agent::play_match with a RolloutServer per team (the
// network's P for a pfsm-drl player with one, and the team's reward): what `swarm eval` plays
// (`swarm play`, in agent/, reaches the same RolloutServer through its NetworkServers). Not
// thread-safe.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "swarm/agent/player.hpp"
#include "swarm/cc/ppo.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::cc {

struct Player {
  agent::DeciderKind decider = agent::DeciderKind::fsm;
  PolicyNet* network = nullptr;               // pfsm-drl's network (P^t without one); owned by a PlayerLoader
  std::optional<agent::LinearPolicy> linear;  // pfsm-rl's policy (P^t without one)
  std::shared_ptr<const agent::DeciderPlugin> plugin;  // plugin's library
  std::string label;                          // as written: "pfsm-drl:m.pt", "fsm"
  std::string runs;  // what it decides on: "network m.pt (version 100)", "linear policy p.txt", "plugin p.so", "P^t", "rules"
};

// Reads each player's files; a model file is read once however many players run it, and the
// networks live as long as the loader.
class PlayerLoader {
 public:
  // Throws swarm::Error naming the file.
  Player load(const agent::PlayerSpec& spec);
  PolicyNet* network(const std::string& model_file);  // read on first use
  std::uint32_t version(const std::string& model_file);

 private:
  std::map<std::string, LoadedModel> models_;
};

// The agent settings of a player's team (its P, if any, comes from the game's server).
agent::AgentConfig agent_config(const Player& p, double decision_period_s);

struct GameOptions {
  std::uint64_t seed = 1;
  double decision_period_s = 0.2;
  RewardConfig reward;  // each team's score
  std::vector<agent::MatchOptions::StateSample>* states = nullptr;  // every agent's state per tick, if set
};

struct Game {
  agent::MatchResult result;
  double red_reward = 0, blue_reward = 0;  // each team's mean per agent and game
};

// One game on `s` as given (its team sizes included).
Game play_game(const sim::Scenario& s, const Player& red, const Player& blue, const GameOptions& o);

}  // namespace swarm::cc
