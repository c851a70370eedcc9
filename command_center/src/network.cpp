#include "swarm/cc/network.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "swarm/agent/pfsm.hpp"
#include "swarm/core/error.hpp"

namespace swarm::cc {
namespace {

namespace nn = torch::nn;
constexpr float kMasked = -1e9f;  // a logit that softmax turns into exactly 0 (finite: no NaN)

void step_features(float* out, const msg::ObservationStep& st, float ref_x, float ref_y, float now_s, const Normaliser& n,
                   bool own) {
  out[0] = (st.motion.x_m - ref_x) / n.std_p;
  out[1] = (st.motion.y_m - ref_y) / n.std_p;
  out[2] = st.motion.vx_mps / n.std_v;
  out[3] = st.motion.vy_mps / n.std_v;
  for (int k = 0; k < kStates; ++k) out[4 + k] = 0;
  if (own || st.state != msg::PfsmState::search) out[4 + static_cast<int>(st.state)] = 1;
  out[9] = (now_s - st.time_s) / 2.0f;
}

// Fills [T, F] from a window, the newest step last, padded with zeros in front.
void window_features(float* out, const std::vector<msg::ObservationStep>& w, float ref_x, float ref_y, float now_s,
                     const Normaliser& n, bool own) {
  const auto steps = std::min<std::size_t>(w.size(), kWindow);
  const auto first = w.size() - steps;
  float* row = out + (kWindow - static_cast<std::int64_t>(steps)) * kStepFeatures;
  for (std::size_t i = 0; i < steps; ++i, row += kStepFeatures) step_features(row, w[first + i], ref_x, ref_y, now_s, n, own);
}

torch::Tensor pad_to(const torch::Tensor& t, std::int64_t dim1) {
  if (t.size(1) == dim1) return t;
  auto sizes = t.sizes().vec();
  sizes[1] = dim1 - t.size(1);
  return torch::cat({t, torch::zeros(sizes, t.options())}, 1);
}

}  // namespace

torch::Tensor attention_weights(const torch::Tensor& dist, const torch::Tensor& mask, double tau) {
  auto w = torch::softmax((-dist / tau).masked_fill(~mask, kMasked), 1);
  return w * mask.to(w.scalar_type());
}

torch::Tensor allowed_mask() {
  auto m = torch::zeros({kStates * kStates}, torch::kBool);
  auto a = m.accessor<bool, 1>();
  for (auto from : agent::kAllStates)
    for (auto to : agent::kAllStates) a[agent::index(from) * kStates + agent::index(to)] = agent::allowed(from, to);
  return m;
}

std::array<float, kExtra> extra_features(const msg::Observation& o) {
  std::array<float, kExtra> x{};
  for (std::size_t k = 0; k < o.conditions.size() && k < 8; ++k) x[k] = o.conditions[k];
  x[8] = std::min<float>(o.missiles_left, 4) / 2.0f;
  for (std::size_t k = 0; k < 25; ++k) x[9 + k] = o.template_p[k];
  return x;
}

std::array<float, kDirect> direct_inputs(const msg::Observation& o) {
  std::array<float, kDirect> d{};
  const auto x = extra_features(o);
  std::copy(x.begin(), x.end(), d.begin());
  d[kExtra] = x[0] > 0 ? 1.0f : 0.0f;  // x[0]: the enemies in view (a fifth each)
  d[kExtra + 1] = 1.0f - d[kExtra];
  const float t = o.own_window.empty() ? 0.0f : o.own_window.back().time_s;
  d[kExtra + 2] = d[kExtra + 1] * std::clamp(t / static_cast<float>(kClockScaleS), 0.0f, 1.0f);
  return d;
}

Batch make_batch(const std::vector<const msg::Observation*>& obs, const Normaliser& n) {
  const auto B = static_cast<std::int64_t>(obs.size());
  std::int64_t M = 0, E = 0;
  for (const auto* o : obs) {
    M = std::max<std::int64_t>(M, static_cast<std::int64_t>(o->teammates.size()));
    E = std::max<std::int64_t>(E, static_cast<std::int64_t>(o->enemies.size()));
  }
  Batch b;
  b.own = torch::zeros({B, kWindow, kStepFeatures});
  b.mates = torch::zeros({B, M, kStepFeatures});
  b.mate_dist = torch::zeros({B, M});
  b.mate_mask = torch::zeros({B, M}, torch::kBool);
  b.enemies = torch::zeros({B, E, kWindow, kStepFeatures});
  b.enemy_mask = torch::zeros({B, E}, torch::kBool);
  b.extra = torch::zeros({B, kExtra});
  b.direct = torch::zeros({B, kDirect});
  b.template_p = torch::zeros({B, kStates * kStates});
  b.state = torch::zeros({B}, torch::kInt64);
  auto* own = b.own.data_ptr<float>();
  auto* mates = b.mates.data_ptr<float>();
  auto* dist = b.mate_dist.data_ptr<float>();
  auto* mmask = b.mate_mask.data_ptr<bool>();
  auto* enemies = b.enemies.data_ptr<float>();
  auto* emask = b.enemy_mask.data_ptr<bool>();
  auto* extra = b.extra.data_ptr<float>();
  auto* direct = b.direct.data_ptr<float>();
  auto* tp = b.template_p.data_ptr<float>();
  auto* state = b.state.data_ptr<std::int64_t>();
  constexpr std::int64_t kTrack = kWindow * kStepFeatures;
  for (std::int64_t i = 0; i < B; ++i) {
    const auto& o = *obs[static_cast<std::size_t>(i)];
    float x0 = 0, y0 = 0, now = 0;
    if (!o.own_window.empty()) {
      x0 = o.own_window.back().motion.x_m;
      y0 = o.own_window.back().motion.y_m;
      now = o.own_window.back().time_s;
    }
    window_features(own + i * kTrack, o.own_window, n.mean_x, n.mean_y, now, n, true);
    for (std::size_t k = 0; k < o.teammates.size(); ++k) {
      const auto& w = o.teammates[k].window;
      if (w.empty()) continue;
      auto idx = i * M + static_cast<std::int64_t>(k);
      step_features(mates + idx * kStepFeatures, w.back(), x0, y0, now, n, true);
      dist[idx] = std::hypot(w.back().motion.x_m - x0, w.back().motion.y_m - y0);
      mmask[idx] = true;
    }
    for (std::size_t k = 0; k < o.enemies.size(); ++k) {
      const auto& w = o.enemies[k].window;
      if (w.empty()) continue;
      auto idx = i * E + static_cast<std::int64_t>(k);
      window_features(enemies + idx * kTrack, w, x0, y0, now, n, false);
      emask[idx] = true;
    }
    const auto x = extra_features(o);
    std::copy(x.begin(), x.end(), extra + i * kExtra);
    const auto d = direct_inputs(o);
    std::copy(d.begin(), d.end(), direct + i * kDirect);
    std::copy(o.template_p.begin(), o.template_p.end(), tp + i * 25);
    state[i] = static_cast<std::int64_t>(o.state);
  }
  return b;
}

Batch Batch::index(const torch::Tensor& rows) const {
  Batch b;
  b.own = own.index_select(0, rows);
  b.mates = mates.index_select(0, rows);
  b.mate_dist = mate_dist.index_select(0, rows);
  b.mate_mask = mate_mask.index_select(0, rows);
  b.enemies = enemies.index_select(0, rows);
  b.enemy_mask = enemy_mask.index_select(0, rows);
  b.extra = extra.index_select(0, rows);
  b.direct = direct.index_select(0, rows);
  b.template_p = template_p.index_select(0, rows);
  b.state = state.index_select(0, rows);
  return b;
}

Batch Batch::cat(const std::vector<Batch>& parts) {
  std::int64_t M = 0, E = 0;
  for (const auto& p : parts) {
    M = std::max(M, p.mates.size(1));
    E = std::max(E, p.enemies.size(1));
  }
  auto join = [&](auto member, std::int64_t width) {
    std::vector<torch::Tensor> v;
    for (const auto& p : parts) v.push_back(width < 0 ? p.*member : pad_to(p.*member, width));
    return torch::cat(v, 0);
  };
  Batch b;
  b.own = join(&Batch::own, -1);
  b.mates = join(&Batch::mates, M);
  b.mate_dist = join(&Batch::mate_dist, M);
  b.mate_mask = join(&Batch::mate_mask, M);
  b.enemies = join(&Batch::enemies, E);
  b.enemy_mask = join(&Batch::enemy_mask, E);
  b.extra = join(&Batch::extra, -1);
  b.direct = join(&Batch::direct, -1);
  b.template_p = join(&Batch::template_p, -1);
  b.state = join(&Batch::state, -1);
  return b;
}

PolicyNetImpl::PolicyNetImpl(NetworkConfig config, bool linear) : config_(config), linear_(linear) {
  const int H = config_.stream_hidden;
  if (linear_) {
    policy_ = register_module("policy", nn::Sequential(nn::Linear(8, kStates * kStates)));
    critic_ = register_module("critic", nn::Sequential(nn::Linear(8 + 25, 64), nn::ReLU(), nn::Linear(64, 1)));
  } else {
    agent_ = make_stream("agent");
    enemy_ = make_stream("enemy");
    mate_embed_ = register_module("mate_embed", nn::Sequential(nn::Linear(kStepFeatures, H), nn::ReLU(), nn::Linear(H, H), nn::ReLU()));
    mate_fc_ = register_module("mate_fc", nn::Sequential(nn::Linear(H, H), nn::ReLU()));
    const int z = 3 * H + kExtra;
    policy_ = register_module("policy", nn::Sequential(nn::Linear(z, config_.hidden), nn::ReLU(),
                                                       nn::Linear(config_.hidden, kStates * kStates)));
    critic_ = register_module("critic", nn::Sequential(nn::Linear(z + 25, config_.hidden), nn::ReLU(), nn::Linear(config_.hidden, 1)));
    if (config_.direct) {
      if (config_.direct_inputs != kDirect && config_.direct_inputs != kDirectWithoutClock)
        throw Error(fmt::format("the network's direct path has {} inputs; this build reads {} or {}", config_.direct_inputs,
                                kDirect, kDirectWithoutClock));
      direct_ = register_module("direct", nn::Linear(config_.direct_inputs, kStates * kStates));
    }
  }
  // The last policy layer starts at zero: P starts as P^t (linear: uniform over the allowed).
  torch::NoGradGuard no_grad;
  auto* last = policy_->ptr(policy_->size() - 1)->as<nn::Linear>();
  if (config_.zero_head) {
    last->weight.zero_();
    last->bias.zero_();
  }
  if (direct_) {
    direct_->weight.zero_();
    direct_->bias.zero_();
  }
  mask_ = allowed_mask();  // from the code, not the file (and never converted by to())
  norm_ = register_buffer("normaliser", torch::tensor({11.0f, 7.5f, 5.0f, 1.0f}));
}

PolicyNetImpl::Stream PolicyNetImpl::make_stream(const std::string& name) {
  const int H = config_.stream_hidden;
  Stream s;
  s.conv = register_module(name + "_conv", nn::Conv1d(nn::Conv1dOptions(kStepFeatures, H, 3).padding(1)));
  s.fc = register_module(name + "_fc", nn::Linear(H, H));
  s.lstm = register_module(name + "_lstm", nn::LSTM(nn::LSTMOptions(H, H).batch_first(true)));
  return s;
}

torch::Tensor PolicyNetImpl::run_stream(Stream& s, const torch::Tensor& x) {
  if (x.size(0) == 0) return torch::zeros({0, config_.stream_hidden}, x.options());
  auto h = torch::relu(s.conv->forward(x.transpose(1, 2)));    // [N, H, T]
  h = torch::max_pool1d(h, 2).transpose(1, 2);                 // [N, T/2, H]
  h = torch::relu(s.fc->forward(h));
  auto out = std::get<0>(s.lstm->forward(h));                  // [N, T/2, H]
  return out.select(1, out.size(1) - 1);
}

Output PolicyNetImpl::forward(const Batch& b) {
  const auto B = b.size();
  torch::Tensor logits, z;
  if (linear_) {
    z = b.extra.narrow(1, 0, 8);
    logits = policy_->forward(z);
  } else {
    auto r_a = run_stream(agent_, b.own);
    const auto E = b.enemies.size(1);
    torch::Tensor r_e = torch::zeros({B, config_.stream_hidden}, b.own.options());
    if (E > 0) {
      // Only the enemies seen go through the stream (most agents see none most of the time,
      // and a batch is padded to its widest row); the others stay zero.
      auto seen = b.enemy_mask.reshape({B * E}).nonzero().squeeze(1);
      auto e = torch::zeros({B * E, config_.stream_hidden}, b.own.options());
      if (seen.numel() > 0)
        e = e.index_copy(0, seen, run_stream(enemy_, b.enemies.reshape({B * E, kWindow, kStepFeatures}).index_select(0, seen)));
      e = e.reshape({B, E, -1});
      auto m = b.enemy_mask.to(e.scalar_type()).unsqueeze(2);
      r_e = e.sum(1) / m.sum(1).clamp_min(1.0);  // mean over the enemies seen
    }
    torch::Tensor r_t = torch::zeros({B, config_.stream_hidden}, b.own.options());
    if (b.mates.size(1) > 0) {
      auto e = mate_embed_->forward(b.mates);                                           // [B, M, H]
      auto w = attention_weights(b.mate_dist, b.mate_mask, config_.attention_tau_m);
      r_t = torch::bmm(w.unsqueeze(1), e).squeeze(1);
    }
    r_t = mate_fc_->forward(r_t);
    z = torch::cat({r_a, r_t, r_e, b.extra}, 1);
    logits = policy_->forward(z) + config_.template_weight * torch::log(b.template_p.clamp_min(1e-6f));
    if (direct_) {
      logits = logits + direct_->forward(b.direct.narrow(1, 0, config_.direct_inputs));
    }
  }
  Output o;
  o.direct = b.direct;
  o.logits = logits.masked_fill(~mask_, kMasked);
  logits = o.logits.view({B, kStates, kStates});
  auto logp = torch::log_softmax(logits, 2);
  o.p = logp.exp().view({B, kStates * kStates});
  o.logp_row = logp.gather(1, b.state.view({B, 1, 1}).expand({B, 1, kStates})).squeeze(1);
  auto critic_in = linear_ ? torch::cat({z, b.template_p}, 1) : torch::cat({z.detach(), o.p.detach()}, 1);
  o.value = critic_->forward(critic_in).squeeze(1);
  return o;
}

Normaliser PolicyNetImpl::normaliser() const {
  auto f = norm_.to(torch::kFloat);
  auto a = f.accessor<float, 1>();
  return {a[0], a[1], a[2], a[3]};
}

void PolicyNetImpl::set_normaliser(const Normaliser& n) {
  torch::NoGradGuard no_grad;
  norm_.copy_(torch::tensor({n.mean_x, n.mean_y, n.std_p, n.std_v}));
}

std::vector<torch::Tensor> PolicyNetImpl::actor_parameters() {
  std::vector<torch::Tensor> v;
  for (auto& kv : named_parameters())
    if (kv.key().rfind("critic", 0) != 0) v.push_back(kv.value());
  return v;
}

std::vector<torch::Tensor> PolicyNetImpl::critic_parameters() { return critic_->parameters(); }

}  // namespace swarm::cc
