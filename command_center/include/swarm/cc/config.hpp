// Everything the trainer, the evaluator and the network take from a file (deploy/train/*.yaml):
// network sizes, PPO hyperparameters (the paper's as defaults), the loss regularisers and the
// reward weights. Plain structs with defaults; one reader with file:line errors.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace swarm::cc {

struct NetworkConfig {
  int stream_hidden = 64;   // conv channels and LSTM width of AgentNet / EnemyNet, TeammateNet's width
  int hidden = 512;         // the policy and critic heads' hidden layer (the paper's 512)
  double attention_tau_m = 2.0;  // TeammateNet: alpha_ij = softmax_j(-d_ij / tau)
  // P = masked softmax(template_weight * log P^t + head): below 1 the prior is softened (same
  // argmax as P^t, so the same decisions at the start) and training explores.
  double template_weight = 0.3;
  // A linear path from the head's extra inputs (condition features, missiles, P^t) straight
  // to the logits, beside the hidden layer; zero at the start. It is the low-dimensional part
  // that the evolution strategy moves (es: below); PPO trains it with the rest.
  bool direct = true;
  // The head's last layer starts at zero (P starts as P^t softened) or at libtorch's random
  // init (`head_init: random`; with template_weight 0, a network that does not start at the rules).
  bool zero_head = true;
  // The direct path's input count: kDirect; a model saved before the clock input has
  // kDirectWithoutClock (read from the model file, not from a config).
  int direct_inputs = 37;
};

// The evolution strategy (OpenAI-ES with antithetic pairs, rank-shaped fitness, Adam) on the
// network's direct path: each member of a population plays the episode's matches greedily
// (argmax, as evaluated) with the path perturbed by +-sigma * noise, for the match outcomes.
// population 0: PPO updates instead.
struct EsConfig {
  int population = 0;    // antithetic pairs per episode
  double sigma = 0.5;    // noise scale on the path's weights
  double lr = 0.1;       // Adam's step on the path's weights
  double win = 1.0, loss = 1.0, draw = 0.5;  // fitness: +win, -loss, -draw per match
  double kills = 0.1;    // plus kills minus deaths per vehicle, times this
  // What the noise moves: "conditions" (the biases and the condition and missile inputs'
  // weights), "biases", or "no_enemy" (the weights of the no-enemy-in-view input and of the
  // clock input, which is non-zero only with no enemy in view), or "context" (those and the
  // enemy-in-view input's: the decisions with an enemy in view move too), or "all".
  std::string perturb = "conditions";
  double switches = 0;   // minus switches per minute / 100, times this
};

struct PpoConfig {
  double clip = 0.2;          // epsilon
  double gamma = 0.98;
  double gae_lambda = 0.95;
  double actor_lr = 1e-4;
  double critic_lr = 1e-3;
  int epochs = 4;             // passes over each episode's samples
  int minibatch = 256;
  double entropy = 0.01;      // bonus on the entropy of the row used
  double max_grad_norm = 0.5;  // per network: the actor's and the critic's gradients apart
  // Early stop: the update's remaining minibatches are skipped once the mean KL between the
  // rollout's policy and the updated one passes this (0: never); it bounds each update's step.
  double target_kl = 0.03;
  // Loss regularisers. lambda1 acts on the off-diagonal mass of the rows (the paper's
  // ||P||_1 is the constant 5 over softmax rows): it pulls towards staying (less jitter).
  double lambda1 = 0.01;
  double lambda2 = 0.05;      // lambda2 * ||P - P^t||_F^2
};

// Reward per agent and decision: R = R_t - lambda_d R_d - lambda_j R_j + combat terms.
struct RewardConfig {
  double r_s = 0.01;      // R_t = r_s P(s_t, s_g) - r_c [switched]; s_g: P^t's preferred successor
  double r_c = 0.01;
  double lambda_d = 0.1;  // R_d = 1 when P^t would leave but the row has < deadlock_mass off the diagonal
  double deadlock_mass = 0.02;
  double lambda_j = 0.1;  // R_j = 1 when the decision returns within 1 s to the state it left
  double eta = 0.0;       // the critic's target adds eta * var(row used) (the paper's eta Delta P)
  double hit = 1.0;       // a missile of mine destroys an enemy
  double team_kill = 0.3; // any teammate's kill (shared credit)
  double death = 1.0;     // I am destroyed (subtracted)
  double win = 3.0;
  double loss = 3.0;      // subtracted
  double draw = 2.0;      // subtracted: a draw is nearly a loss (the FSM must be beaten)
  double step = 0.002;    // subtracted per decision: time pressure
};

struct TrainConfig {
  std::uint64_t seed = 1;
  int episodes = 100;             // the paper's 100
  int matches_per_episode = 16;   // one PPO update per episode over these matches
  std::vector<int> team_sizes{5}; // curriculum: episode e plays team_sizes[e % n]
  std::string scenario;           // default: deploy/scenarios/paper-3v3.yaml
  std::string enemy = "fsm";
  double decision_period_s = 0.2;
  int threads = 1;                // torch's intra-op threads (1: see docs/training.md)
  int rollout_threads = 1;        // threads stepping the episode's matches (the forwards stay on one)
  bool linear = false;            // PFSM-RL: a linear policy over the condition features
  NetworkConfig network;
  PpoConfig ppo;
  EsConfig es;
  RewardConfig reward;
};

// Reads `path` over `defaults`; unknown keys and bad values throw swarm::Error naming file:line.
TrainConfig load_train_config(const std::string& path, TrainConfig defaults = {});

}  // namespace swarm::cc
