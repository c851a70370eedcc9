// `swarm eval`'s core: games of one decider (red) against the enemy (blue) in process, with
// the network or the linear policy where the decider needs one; the figures of the paper's
// ablation per decider and team size.
#pragma once

#include <optional>

#include "swarm/cc/ppo.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::cc {

struct EvalSetup {
  PolicyNet* network = nullptr;                 // pfsm-drl's P (P^t without one)
  std::optional<agent::LinearPolicy> linear;    // pfsm-rl's policy (P^t without one)
  agent::DeciderKind enemy = agent::DeciderKind::fsm;
  double decision_period_s = 0.2;
  RewardConfig reward;
};

struct GameFigures {
  std::uint64_t seed = 0;
  msg::MatchOutcome outcome = msg::MatchOutcome::none;
  std::uint32_t ticks = 0;
  double reward = 0;  // red's mean per agent
  int shots = 0, red_alive = 0, blue_alive = 0;
  double shots_d = 0;  // shots, as a number to average
  double switches_per_min = 0, oscillations = 0, deadlock = 0;
  double cooperate = 0, support = 0;  // red's occupancy of the states
};

struct EvalRow {
  std::string decider;
  int team_size = 0;
  std::vector<GameFigures> games;
  int wins() const;
  int draws() const;
  int losses() const;
  double mean(double GameFigures::*field) const;
};

EvalRow evaluate(const sim::Scenario& base, agent::DeciderKind red, const EvalSetup& setup, int team_size, int games,
                 std::uint64_t first_seed);

}  // namespace swarm::cc
