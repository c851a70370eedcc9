// Training beyond one process: the learner (`swarm train --workers N`) sends its model and
// each episode's matches to rollout workers (`swarm rollout`) over the DDS layer, and the
// workers play them with the very rollout `swarm train` runs in process (play_rollout) and
// send back the trajectories. Topics (idl/msg/Training.idl): swarm/train/model (the network in
// chunks, transient local), swarm/train/order (per worker: its matches and the model version
// to play them with), swarm/train/trajectory (reliable, keep all), swarm/train/worker
// (heartbeats).
//
// Episodes stay synchronous: the learner updates once every match of the episode is in, so
// every trajectory it learns from comes from the model it has (PPO's ratio assumes that).
// A trajectory of another model version or learner run, or of an order taken back, is
// dropped and counted ("stale"), not importance-weighted: with synchronous episodes only a
// worker's late answer to an order already given to another is stale, and that match is
// played again anyway. A worker whose heartbeat stops for --worker-timeout is taken for dead:
// what it sent of its order is dropped and its matches go to the others, with the same seeds,
// so the update is the one it would have been.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "swarm/cc/trainer.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/msg/training.hpp"

namespace swarm::cc {

// The Trajectory messages of one match (one per agent; one without decisions when the
// network served nobody), and back. Exposed for the tests.
std::vector<msg::Trajectory> to_messages(const MatchRollout& m);
// A match's messages (in any order) as the match: its trajectories in agent order.
MatchRollout from_messages(std::vector<msg::Trajectory> parts);
// Sample <-> Decision.
msg::Decision to_message(const Sample& s);
Sample from_message(const msg::Decision& d);

struct LearnerOptions {
  int workers = 1;              // live workers to wait for before the first episode
  double worker_timeout_s = 5;  // a worker whose heartbeat is missing this long is dead
  double wait_s = 120;          // for the first workers, and for any worker when none is left
};

// Per worker, what the learner saw of it (the progress line and the log).
struct WorkerView {
  std::uint64_t id = 0;
  std::string name, config_hash;
  std::uint32_t model_version = 0;
  std::uint64_t run = 0;        // the learner run of the model it holds
  std::uint64_t order_id = 0;   // the last order it finished
  std::chrono::steady_clock::time_point seen{};
  bool refused = false;    // another config hash
  std::uint64_t used = 0;  // decisions of its trajectories the learner used
  double used_s = 0;       // the rollout seconds of the orders those came from (its reports)
  bool alive = false;
};

// The learner's side: a RolloutSource.
class RemoteRollout {
 public:
  RemoteRollout(const TrainConfig& config, const sim::Scenario& scenario, const dds::ParticipantOptions& dds,
                LearnerOptions options);
  ~RemoteRollout();
  RemoteRollout(const RemoteRollout&) = delete;
  RemoteRollout& operator=(const RemoteRollout&) = delete;

  // Publishes `model` (the bytes of the model file) as version plan.episode if it is new,
  // hands the plan's matches to the live workers and waits for all their trajectories.
  // Throws swarm::Error when no worker is left for LearnerOptions::wait_s, or on `stop`.
  EpisodeRollout play(const EpisodePlan& plan, const std::string& model, const std::atomic<bool>* stop = nullptr);
  // Tells every worker the run is over (an order without matches).
  void finish();

  std::vector<WorkerView> workers() const;
  std::uint64_t stale() const;       // trajectories dropped (another run, version or order)
  std::uint64_t reassigned() const;  // orders given to another worker after a death
  std::uint64_t run_id() const;
  std::string describe() const;  // the participant, for the log

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct WorkerOptions {
  std::string name;  // host:pid by default
  double heartbeat_s = 0.5;
  bool exit_with_learner = false;  // stop when the learner says the run is over
  double duration_s = 0;           // 0: until stopped
};

// `swarm rollout`: plays the orders addressed to it until `stop` (or the learner's end with
// exit_with_learner, or duration_s). Returns the orders played.
class RolloutWorker {
 public:
  RolloutWorker(const TrainConfig& config, const sim::Scenario& scenario, const dds::ParticipantOptions& dds,
                WorkerOptions options);
  ~RolloutWorker();
  RolloutWorker(const RolloutWorker&) = delete;
  RolloutWorker& operator=(const RolloutWorker&) = delete;
  int run(const std::atomic<bool>& stop);
  std::uint64_t id() const;
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::cc
