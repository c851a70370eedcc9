// The compound network of the paper (Fig. 5): per agent, AgentNet over its own time window,
// TeammateNet (shared embedding E1, relational attention alpha_ij = softmax_j(-d_ij / tau)),
// EnemyNet over each observed enemy's window (padded and masked: any count), concatenated
// with the condition features; a policy head that outputs P, and a critic V(s, P).
//
// P is a row-wise softmax restricted to the allowed-transition mask, over log P^t plus the
// head's logits: with the head's last layer at zero, P = P^t (the rule template), and what is
// learned is the departure from it, which the loss's lambda2 ||P - P^t||^2 keeps in check.
// PFSM-RL (`linear`) has no streams: logits = W f + b over the condition features alone,
// exported to agent/'s LinearPolicy. One network serves any team size.
#pragma once

#include <torch/torch.h>

#include <array>
#include <vector>

#include "swarm/cc/config.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::cc {

inline constexpr int kStates = 5;
inline constexpr int kStepFeatures = 10;   // x, y, vx, vy (normalised), one-hot state, age (s)
inline constexpr int kWindow = 16;         // steps per track (agent/observation.hpp)
inline constexpr int kExtra = 8 + 1 + 25;  // condition features, missiles, P^t
// The direct path's inputs: the extra inputs, two context bits, an enemy in view or not (so
// that a change can be made to the decisions with no enemy in view alone), and the match
// clock with no enemy in view (min(t / 60 s, 1) when none is, else 0: the same choice may
// change as the match goes on).
inline constexpr int kDirect = kExtra + 3;
// The direct path of models saved before the clock input (session 5).
inline constexpr int kDirectWithoutClock = kExtra + 2;
inline constexpr double kClockScaleS = 60;
static_assert(NetworkConfig{}.direct_inputs == kDirect);

// The observations of one batch as tensors. Shapes: B agents, M teammates, E enemies
// (the largest counts in the batch; masks say which are real).
struct Batch {
  torch::Tensor own;         // [B, T, F]
  torch::Tensor mates;       // [B, M, F]   each teammate's last step, relative to the agent
  torch::Tensor mate_dist;   // [B, M]      metres
  torch::Tensor mate_mask;   // [B, M]      bool
  torch::Tensor enemies;     // [B, E, T, F] relative to the agent's position now
  torch::Tensor enemy_mask;  // [B, E]      bool
  torch::Tensor extra;       // [B, kExtra]
  torch::Tensor direct;      // [B, kDirect]  direct_inputs()
  torch::Tensor template_p;  // [B, 25]
  torch::Tensor state;       // [B]         int64, the state before the decision
  std::int64_t size() const { return own.size(0); }
  Batch index(const torch::Tensor& rows) const;  // a sub-batch
  static Batch cat(const std::vector<Batch>& parts);  // pads M and E to the largest
};

// Position and velocity scales: the mean and std over all agents' observed steps, kept in
// the model (set by the trainer from its first episode, fixed afterwards).
struct Normaliser {
  float mean_x = 11, mean_y = 7.5, std_p = 5, std_v = 1;
};

Batch make_batch(const std::vector<const msg::Observation*>& obs, const Normaliser& n);

// The head's extra inputs of one observation (the `extra` row of make_batch): the condition
// features, the missiles left, P^t.
std::array<float, kExtra> extra_features(const msg::Observation& o);
// The direct path's inputs of one observation: extra_features, then [enemy in view, none,
// none x clock] (the `direct` row of make_batch).
std::array<float, kDirect> direct_inputs(const msg::Observation& o);

struct Output {
  torch::Tensor p;       // [B, 25]  rows sum to 1 over the allowed successors
  torch::Tensor logits;  // [B, 25]  before the rows' softmax (masked entries -1e9)
  torch::Tensor value;   // [B]
  torch::Tensor logp_row;  // [B, 5]  log P(state, .) of each agent's current row (-inf where masked)
  torch::Tensor direct;  // [B, kDirect]  the batch's direct_inputs (for the strategy's perturbed rows)
};

class PolicyNetImpl : public torch::nn::Module {
 public:
  explicit PolicyNetImpl(NetworkConfig config = {}, bool linear = false);
  Output forward(const Batch& b);
  bool linear() const { return linear_; }
  const NetworkConfig& config() const { return config_; }
  Normaliser normaliser() const;
  void set_normaliser(const Normaliser& n);
  // The parameters each optimiser trains: the streams and the policy head (actor), the
  // critic head (which reads the streams' features without moving them).
  std::vector<torch::Tensor> actor_parameters();
  std::vector<torch::Tensor> critic_parameters();
  torch::nn::Sequential& policy_head() { return policy_; }
  // The direct path (null unless config().direct and not linear): logits += W [extra, in
  // view, none in view] + b.
  torch::nn::Linear& direct() { return direct_; }

 private:
  struct Stream {  // AgentNet / EnemyNet: conv over time, max-pool, FC, LSTM
    torch::nn::Conv1d conv{nullptr};
    torch::nn::Linear fc{nullptr};
    torch::nn::LSTM lstm{nullptr};
  };
  Stream make_stream(const std::string& name);
  torch::Tensor run_stream(Stream& s, const torch::Tensor& x);  // [N, T, F] -> [N, H]

  NetworkConfig config_;
  bool linear_;
  Stream agent_{}, enemy_{};
  torch::nn::Sequential mate_embed_{nullptr}, mate_fc_{nullptr};
  torch::nn::Sequential policy_{nullptr}, critic_{nullptr};
  torch::nn::Linear direct_{nullptr};
  torch::Tensor mask_;   // [25] allowed transitions
  torch::Tensor norm_;   // [4] normaliser (buffer)
};
TORCH_MODULE(PolicyNet);

// TeammateNet's relational attention: alpha_ij = softmax_j(-d_ij / tau) over the real
// teammates ([B, M] each; a row without teammates is all zero).
torch::Tensor attention_weights(const torch::Tensor& dist, const torch::Tensor& mask, double tau);

// The allowed-transition mask of agent/pfsm.hpp as a [25] bool tensor.
torch::Tensor allowed_mask();

}  // namespace swarm::cc
