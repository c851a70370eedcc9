// `swarm train`'s core: episodes of in-process matches (the same simulation and decision
// cores as the DDS processes) of the network's team against the enemy decider, one PPO update
// per episode, a checkpoint after each. Deterministic for a seed and thread count: match
// seeds come from (seed, episode, match), sampling and shuffling from one saved generator.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <span>

#include "swarm/agent/match.hpp"
#include "swarm/cc/ppo.hpp"
#include "swarm/cc/rollout.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::cc {

// One match of an episode's rollout: its index in the episode and its two seeds (the
// world's, and the sampling of its decisions).
struct MatchPlan {
  std::uint32_t match = 0;
  std::uint64_t seed = 0, sampler_seed = 0;
};
// The matches of one PPO episode, drawn by the trainer (Trainer::plan).
struct EpisodePlan {
  int episode = 0, team_size = 0;
  std::vector<MatchPlan> matches;
};
// What one match of a rollout gave: red's outcome, its mean reward, each agent's decisions.
struct MatchRollout {
  std::uint32_t match = 0;
  msg::MatchOutcome outcome = msg::MatchOutcome::none;
  double mean_reward = 0;
  std::vector<Trajectory> trajectories;
};
struct EpisodeRollout {
  std::vector<MatchRollout> matches;  // in the plan's order
  RolloutStats stats;
};

// Plays `plans` (matches of `team_size` vehicles a side) with the network sampling red's
// decisions against config.enemy: the one rollout `swarm train` runs in process and `swarm
// rollout` runs on a worker (the same seeds give the same trajectories).
EpisodeRollout play_rollout(const TrainConfig& config, const sim::Scenario& scenario, int team_size, PolicyNet& net,
                            std::span<const MatchPlan> plans);

// Where an episode's matches are played: in process (the default), or by workers over DDS
// (swarm/cc/distributed.hpp). Gets the plan and the network as it is now (its version is the
// plan's episode); returns the plan's matches, in order.
using RolloutSource = std::function<EpisodeRollout(const EpisodePlan&, PolicyNet&)>;

// What decides a rollout besides the network and the plan (the reward, the decision period,
// the enemy, the scenario), as 16 hex digits: a worker whose hash differs from the learner's
// is refused.
std::string rollout_config_hash(const TrainConfig& config, const sim::Scenario& scenario);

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
  // One episode (exposed for the tests): plan(e), the rollout source, the update.
  EpisodeLog episode(int e);
  // Episode e's matches and seeds (draws the sampler seeds from the trainer's generator).
  EpisodePlan plan(int e);
  int team_size(int e) const;  // the curriculum's: team_sizes[e % n]
  void set_rollout_source(RolloutSource source) { source_ = std::move(source); }
  const TrainConfig& config() const { return config_; }
  const sim::Scenario& scenario() const { return scenario_; }
  int next_episode() const { return next_; }
  // Continues from a checkpoint file (what run() does with `resume`).
  void resume(const std::string& checkpoint) { next_ = ppo_.load(checkpoint, rng_); }
  // Everything to continue from (network, optimisers, generator, episode), as bytes, and back:
  // the lead learner hands it to the other ranks.
  std::string state() const { return ppo_.checkpoint_bytes(next_, rng_); }
  void set_state(const std::string& bytes, const std::string& source) { next_ = ppo_.load_bytes(bytes, source, rng_); }

 private:
  // An episode of the evolution strategy (config.es.population > 0) instead of PPO's update.
  EpisodeLog es_episode(const sim::Scenario& s, agent::MatchOptions o, EpisodeLog log,
                        std::chrono::steady_clock::time_point t0);
  TrainConfig config_;
  sim::Scenario scenario_;
  Ppo ppo_;
  std::mt19937_64 rng_;
  int next_ = 0;
  RolloutSource source_;
};

std::uint64_t match_seed(std::uint64_t seed, int episode, int match);

}  // namespace swarm::cc
