#include "swarm/cc/reward.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "swarm/agent/decider.hpp"

namespace swarm::cc {

RolloutServer::RolloutServer(msg::Team team, const RewardConfig& reward, PolicyNet* net, bool sample, std::uint64_t seed)
    : team_(team), reward_(reward), net_(net), sample_(sample), rng_(seed) {}

void RolloutServer::add(std::uint16_t id, double r) {
  auto& a = agents_[id];
  a.total += r;
  if (!a.steps.empty() && !a.done) a.steps.back().reward += static_cast<float>(r);
  else if (a.steps.empty()) a.pending += static_cast<float>(r);
}

double decision_reward(const RewardConfig& c, const float* row, const float* rule, int s, int action) {
  const int goal = static_cast<int>(std::max_element(rule, rule + kStates) - rule);
  double r = c.r_s * row[goal] - c.r_c * (action != s) - c.step;
  // Deadlock: the rules would leave this state, and P keeps (almost) all the row on staying.
  // (A row that stays where the rules also stay is a confident decision, not a deadlock.)
  if (goal != s && 1.0 - row[s] < c.deadlock_mass) r -= c.lambda_d;
  if (c.eta != 0) {
    double mean = 0.2, var = 0;
    for (int k = 0; k < kStates; ++k) var += (row[k] - mean) * (row[k] - mean) / kStates;
    r += c.eta * var;
  }
  return r;
}

namespace {

// P as the masked softmax of logits + delta [x, 1] (delta: 25 rows of kDirect + 1).
agent::Matrix perturbed(const float* logits, const float* x, const std::vector<float>& delta) {
  std::array<std::array<double, kStates>, kStates> z{};
  for (int k = 0; k < kStates * kStates; ++k) {
    const float* d = delta.data() + static_cast<std::size_t>(k) * (kDirect + 1);
    double v = logits[k] + d[kDirect];
    for (int j = 0; j < kDirect; ++j) v += d[j] * x[j];
    z[static_cast<std::size_t>(k / kStates)][static_cast<std::size_t>(k % kStates)] = v;
  }
  return agent::masked_softmax(z);
}

}  // namespace

Output infer(PolicyNet& net, const std::vector<const msg::Observation*>& obs) {
  torch::NoGradGuard no_grad;
  auto out = net->forward(make_batch(obs, net->normaliser()));
  out.p = out.p.contiguous();
  out.value = out.value.contiguous();
  out.logits = out.logits.contiguous();
  return out;
}

void RolloutServer::serve(const std::vector<msg::Observation>& obs, std::vector<std::optional<agent::Matrix>>& p) {
  if (!net_) return;
  std::vector<const msg::Observation*> ptrs;
  for (const auto& o : obs) ptrs.push_back(&o);
  auto t0 = std::chrono::steady_clock::now();
  auto out = infer(*net_, ptrs);
  inference_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  decide(obs, out, 0, p);
}

void RolloutServer::decide(const std::vector<msg::Observation>& obs, const Output& out, std::size_t first,
                           std::vector<std::optional<agent::Matrix>>& p) {
  const float* pp = out.p.data_ptr<float>() + first * 25;
  const float* logits = out.logits.data_ptr<float>() + first * 25;
  const float* values = out.value.data_ptr<float>() + first;
  const float* direct = delta_.empty() ? nullptr : out.direct.data_ptr<float>() + first * kDirect;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const auto& o = obs[i];
    const int s = static_cast<int>(o.state);
    agent::Matrix m;
    if (delta_.empty()) std::copy(pp + i * 25, pp + i * 25 + 25, m.begin());
    else m = perturbed(logits + i * 25, direct + i * kDirect, delta_);
    const float* row = m.data() + s * kStates;
    int action = 0;
    if (sample_) {
      std::uniform_real_distribution<float> u(0, 1);
      float x = u(rng_), acc = 0;
      action = s;
      for (int k = 0; k < kStates; ++k) {
        acc += row[k];
        if (row[k] > 0 && x <= acc) {
          action = k;
          break;
        }
      }
    } else {
      action = static_cast<int>(agent::pfsm_step(m, o.state));
    }
    // The decision's own reward terms: R_t, the deadlock and jitter penalties, time.
    double r = decision_reward(reward_, row, o.template_p.data() + s * kStates, s, action);
    auto& a = agents_[o.vehicle_id];
    const float now = o.own_window.empty() ? 0.0f : o.own_window.back().time_s;
    if (action != s) {
      if (a.left && *a.left == action && now - a.left_at <= 1.0f) r -= reward_.lambda_j;
      a.left = s;
      a.left_at = now;
    }
    if (sample_) {
      Sample smp;
      smp.obs = o;
      smp.action = action;
      smp.logp = std::log(std::max(row[action], 1e-12f));  // before `row` (inside m) is overwritten
      // Served: P with the current row's mass on the drawn successor (pfsm_step obeys it).
      for (int k = 0; k < kStates; ++k) m[static_cast<std::size_t>(s * kStates + k)] = k == action ? 1.0f : 0.0f;
      smp.value = values[i];
      smp.reward = a.pending;
      a.pending = 0;
      a.steps.push_back(std::move(smp));
    }
    a.total += r;
    if (sample_) a.steps.back().reward += static_cast<float>(r);
    p[i] = m;
  }
}

void RolloutServer::step_done(const sim::WorldState& w, const std::vector<msg::CombatEvent>& events) {
  if (ended_) return;
  for (const auto& v : w.vehicles)
    if (v.team == team_) agents_[v.id];  // every agent of the team is scored
  for (const auto& e : events) {
    if (e.kind != msg::CombatEventKind::kill) continue;
    const auto* shooter = w.find(e.shooter_id);
    const auto* target = w.find(e.target_id);
    if (!shooter || !target) continue;
    if (shooter->team == team_ && target->team != team_) {
      add(e.shooter_id, reward_.hit);
      for (auto& [id, a] : agents_) add(id, reward_.team_kill);
    }
    if (target->team == team_) {
      add(e.target_id, -reward_.death);
      auto& a = agents_[e.target_id];
      if (!a.steps.empty()) a.steps.back().last = true;
      a.done = true;
    }
  }
  if (!w.finished()) return;
  ended_ = true;
  const bool won = (w.outcome == msg::MatchOutcome::red_win) == (team_ == msg::Team::red) && w.outcome != msg::MatchOutcome::draw;
  const double r = w.outcome == msg::MatchOutcome::draw ? -reward_.draw : won ? reward_.win : -reward_.loss;
  for (auto& [id, a] : agents_) {
    a.total += r;
    if (!a.steps.empty()) {
      a.steps.back().reward += static_cast<float>(r);  // a destroyed agent shares the outcome too
      a.steps.back().last = true;
    }
  }
}

std::vector<Trajectory> RolloutServer::take_trajectories() {
  std::vector<Trajectory> v;
  for (auto& [id, a] : agents_)
    if (!a.steps.empty()) {
      a.steps.back().last = true;
      v.push_back(std::move(a.steps));
    }
  return v;
}

double RolloutServer::mean_reward() const {
  if (agents_.empty()) return 0;
  double sum = 0;
  for (const auto& [id, a] : agents_) sum += a.total;
  return sum / static_cast<double>(agents_.size());
}

}  // namespace swarm::cc
