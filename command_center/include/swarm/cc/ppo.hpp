// PPO (actor-critic, GAE, clipped surrogate) on the compound network, with the paper's loss
// regularisers, and checkpoints that resume exactly (network, both optimisers, the trainer's
// random generator and episode). Not thread-safe.
#pragma once

#include <functional>
#include <random>
#include <string>

#include "swarm/cc/reward.hpp"

namespace swarm::cc {

struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, template_distance = 0, approx_kl = 0;
  int minibatches = 0;  // optimiser steps taken (fewer than epochs x batches after an early stop)
  std::int64_t samples = 0;
};

// Data-parallel learners (`swarm train --learners K`): each rank computes the gradient of its
// share of every minibatch; allreduce sums them in place over the ranks (c10d with Gloo,
// command_center/src/learners.cpp).
class GradientSync {
 public:
  virtual ~GradientSync() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void allreduce(std::vector<torch::Tensor>& tensors) = 0;
};

class Ppo {
 public:
  explicit Ppo(const TrainConfig& config);
  PolicyNet& net() { return net_; }
  // The evolution strategy's optimiser, over the direct path (null without one).
  torch::optim::Adam* es_optimiser() { return es_.get(); }
  const TrainConfig& config() const { return config_; }

  // With `sync` (not owned; null: alone) update() takes this rank's share of each minibatch and
  // sums the gradients over the ranks before the step: every rank steps the same way.
  void set_sync(GradientSync* sync) { sync_ = sync; }

  // Advantages by GAE over each trajectory, then `epochs` passes of minibatch updates.
  UpdateStats update(const std::vector<Trajectory>& data, std::mt19937_64& rng);

  // The loss terms of one minibatch (exposed for the tests).
  struct Loss {
    torch::Tensor total, policy, value, entropy, template_distance, offdiagonal;
  };
  Loss loss(const Batch& b, const torch::Tensor& actions, const torch::Tensor& old_logp, const torch::Tensor& advantages,
            const torch::Tensor& returns);

  // Checkpoint: everything to resume, written atomically (a reader never sees half a file).
  void save(const std::string& path, int episode, const std::mt19937_64& rng) const;
  // The network alone (what `swarm center` and `swarm eval` read; no optimiser state).
  void save_model(const std::string& path, int episode) const;
  // The same model file's bytes (what `swarm train --workers` sends its workers).
  std::string model_bytes(int episode) const;
  // Returns the episode to resume from; restores `rng`.
  int load(const std::string& path, std::mt19937_64& rng);
  // The checkpoint as bytes, and back (the lead learner hands its state to the other ranks).
  std::string checkpoint_bytes(int episode, const std::mt19937_64& rng) const;
  int load_bytes(const std::string& bytes, const std::string& source, std::mt19937_64& rng);

 private:
  torch::serialize::OutputArchive checkpoint_archive(int episode, const std::mt19937_64& rng) const;
  int load_archive(const std::string& source, std::mt19937_64& rng,
                   const std::function<void(torch::serialize::InputArchive&)>& fill);
  TrainConfig config_;
  PolicyNet net_;
  std::unique_ptr<torch::optim::Adam> actor_, critic_, es_;
  GradientSync* sync_ = nullptr;
};

// The network alone from a checkpoint (for serving and evaluation), and its version (the
// episode it was saved after). Throws swarm::Error naming the file.
struct LoadedModel {
  PolicyNet net{nullptr};
  std::uint32_t version = 0;
};
LoadedModel load_model(const std::string& path);
// The same from a model file's bytes; `source` names them in errors (e.g. "model version 3 from the learner").
LoadedModel load_model_bytes(const std::string& bytes, const std::string& source);

// The linear policy (PFSM-RL) as agent/'s LinearPolicy, for `swarm agent --policy`.
agent::LinearPolicy export_linear(PolicyNet& net);

}  // namespace swarm::cc
