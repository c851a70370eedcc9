// `swarm train`'s core: episodes of in-process matches (the same simulation and decision
// cores as the DDS processes) of the network's team against the enemy decider, one PPO update
// per episode, a checkpoint after each. Deterministic for a seed and thread count: match
// seeds come from (seed, episode, match), sampling and shuffling from one saved generator.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>

#include "swarm/agent/match.hpp"
#include "swarm/cc/ppo.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::cc {

struct EpisodeLog {
  int episode = 0, team_size = 0, matches = 0, wins = 0, draws = 0, losses = 0;
  double mean_reward = 0;       // per agent and match
  double seconds = 0;           // wall time of the episode (matches and update)
  double rollout_seconds = 0;   // of which the matches (the vectorised rollout)
  double update_seconds = 0;    // and the PPO update
  double inference_ms = 0;      // mean per batched forward (one per tick over every match)
  std::int64_t decisions = 0;   // the network's decisions in the rollout (PPO's samples)
  // The evolution strategy's unperturbed path on the episode's seeds (greedy, as evaluated;
  // not part of the step, nor of wins/draws/losses above, which are the population's).
  int centre_matches = 0, centre_wins = 0;
  double decisions_per_s() const { return rollout_seconds > 0 ? static_cast<double>(decisions) / rollout_seconds : 0; }
  UpdateStats update;
};

class Trainer {
 public:
  Trainer(TrainConfig config, sim::Scenario scenario);
  Ppo& ppo() { return ppo_; }
  // Continues from `checkpoint` if it exists and `resume`; saves to it after every episode
  // (if not empty). Stops early when `stop` becomes true (after a whole episode).
  void run(const std::string& checkpoint, bool resume, const std::function<void(const EpisodeLog&)>& on_episode,
           const std::atomic<bool>* stop = nullptr);
  // One episode (exposed for the tests).
  EpisodeLog episode(int e);
  int next_episode() const { return next_; }

 private:
  // An episode of the evolution strategy (config.es.population > 0) instead of PPO's update.
  EpisodeLog es_episode(const sim::Scenario& s, agent::MatchOptions o, EpisodeLog log,
                        std::chrono::steady_clock::time_point t0);
  TrainConfig config_;
  sim::Scenario scenario_;
  Ppo ppo_;
  std::mt19937_64 rng_;
  int next_ = 0;
};

std::uint64_t match_seed(std::uint64_t seed, int episode, int match);

}  // namespace swarm::cc
