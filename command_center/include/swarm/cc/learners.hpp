// Data-parallel learners (`swarm train --learners K --rank R`): K processes, on this host or
// others, that each compute the gradient of their share of every PPO minibatch and sum them
// with libtorch's c10d (the Gloo process group; rendezvous through a TCPStore served by rank
// 0 at --store HOST:PORT). Rank 0 is the lead: it plays (or has workers play) each episode
// and sends the episode's trajectories to the others, writes the checkpoint and the log; at
// the start it sends its state (network, optimisers, random generator, episode), so a resumed
// run starts every rank from its checkpoint.
#pragma once

#include <memory>
#include <string>

#include "swarm/cc/ppo.hpp"
#include "swarm/cc/trainer.hpp"

namespace swarm::cc {

struct LearnerGroupOptions {
  int rank = 0, size = 1;
  std::string store_host = "127.0.0.1";  // rank 0's address: it serves the TCPStore there
  int store_port = 29500;
  std::string interface = "lo";  // the network interface Gloo's connections use
  double timeout_s = 120;        // for the rendezvous and every collective
};

class LearnerGroup final : public GradientSync {
 public:
  // Joins the group (blocks until every rank is there or timeout_s; throws swarm::Error).
  explicit LearnerGroup(const LearnerGroupOptions& options);
  ~LearnerGroup() override;
  int rank() const override;
  int size() const override;
  void allreduce(std::vector<torch::Tensor>& tensors) override;
  // Rank 0's `bytes` on every rank (the others' argument is ignored).
  std::string broadcast(const std::string& bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An episode's rollout as bytes (the Trajectory messages in CDR) and back.
std::string encode_rollout(const EpisodeRollout& r);
EpisodeRollout decode_rollout(const std::string& bytes);

}  // namespace swarm::cc
