#include "swarm/cc/ppo.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/error.hpp"
#include "torch_errors.hpp"

namespace swarm::cc {
namespace {

torch::Tensor scalar(double v) { return torch::tensor({v}, torch::kFloat64); }

void write_network(torch::serialize::OutputArchive& ar, const NetworkConfig& n, bool linear) {
  ar.write("stream_hidden", scalar(n.stream_hidden));
  ar.write("hidden", scalar(n.hidden));
  ar.write("attention_tau_m", scalar(n.attention_tau_m));
  ar.write("template_weight", scalar(n.template_weight));
  ar.write("linear", scalar(linear ? 1 : 0));
  ar.write("direct", scalar(n.direct ? 1 : 0));
  ar.write("direct_inputs", scalar(n.direct_inputs));
}

double read_scalar(torch::serialize::InputArchive& ar, const char* key) {
  torch::Tensor t;
  ar.read(key, t);
  return t.item<double>();
}

std::pair<NetworkConfig, bool> read_network(torch::serialize::InputArchive& ar) {
  NetworkConfig n;
  n.stream_hidden = static_cast<int>(read_scalar(ar, "stream_hidden"));
  n.hidden = static_cast<int>(read_scalar(ar, "hidden"));
  n.attention_tau_m = read_scalar(ar, "attention_tau_m");
  n.template_weight = read_scalar(ar, "template_weight");
  torch::Tensor direct;
  n.direct = ar.try_read("direct", direct) && direct.item<double>() != 0;  // models before it have none
  torch::Tensor inputs;  // models before the clock input have none
  n.direct_inputs = ar.try_read("direct_inputs", inputs) ? static_cast<int>(inputs.item<double>()) : kDirectWithoutClock;
  return {n, read_scalar(ar, "linear") != 0};
}

}  // namespace

Ppo::Ppo(const TrainConfig& config) : config_(config) {
  torch::manual_seed(config_.seed);
  net_ = PolicyNet(config_.network, config_.linear);
  actor_ = std::make_unique<torch::optim::Adam>(net_->actor_parameters(), torch::optim::AdamOptions(config_.ppo.actor_lr));
  critic_ = std::make_unique<torch::optim::Adam>(net_->critic_parameters(), torch::optim::AdamOptions(config_.ppo.critic_lr));
  if (net_->direct())
    es_ = std::make_unique<torch::optim::Adam>(net_->direct()->parameters(), torch::optim::AdamOptions(config_.es.lr));
}

Ppo::Loss Ppo::loss(const Batch& b, const torch::Tensor& actions, const torch::Tensor& old_logp, const torch::Tensor& advantages,
                    const torch::Tensor& returns) {
  const auto& c = config_.ppo;
  auto out = net_->forward(b);
  auto logp = out.logp_row.gather(1, actions.view({-1, 1})).squeeze(1);
  auto ratio = torch::exp(logp - old_logp);
  auto surrogate = torch::min(ratio * advantages, torch::clamp(ratio, 1 - c.clip, 1 + c.clip) * advantages);
  Loss l;
  l.policy = -surrogate.mean();
  l.entropy = -(out.logp_row.exp() * out.logp_row).sum(1).mean();
  l.value = torch::mse_loss(out.value, returns);
  l.template_distance = (out.p - b.template_p).pow(2).sum(1).mean();
  auto diag = out.p.view({-1, kStates, kStates}).diagonal(0, 1, 2);  // [B, 5]
  l.offdiagonal = (1 - diag).mean();
  l.total = l.policy - c.entropy * l.entropy + c.lambda1 * l.offdiagonal + c.lambda2 * l.template_distance + l.value;
  return l;
}

UpdateStats Ppo::update(const std::vector<Trajectory>& data, std::mt19937_64& rng) {
  const auto& c = config_.ppo;
  std::vector<const msg::Observation*> obs;
  std::vector<std::int64_t> actions;
  std::vector<float> old_logp, adv, ret;
  for (const auto& traj : data) {
    std::vector<float> a(traj.size());
    float gae = 0;
    for (std::size_t k = traj.size(); k-- > 0;) {
      const auto& s = traj[k];
      const bool terminal = s.last || k + 1 == traj.size();
      const float next = terminal ? 0.0f : traj[k + 1].value;
      const float delta = s.reward + static_cast<float>(c.gamma) * next - s.value;
      gae = delta + (terminal ? 0.0f : static_cast<float>(c.gamma * c.gae_lambda) * gae);
      a[k] = gae;
    }
    for (std::size_t k = 0; k < traj.size(); ++k) {
      obs.push_back(&traj[k].obs);
      actions.push_back(traj[k].action);
      old_logp.push_back(traj[k].logp);
      adv.push_back(a[k]);
      ret.push_back(a[k] + traj[k].value);
    }
  }
  UpdateStats st;
  st.samples = static_cast<std::int64_t>(obs.size());
  if (obs.empty()) return st;
  auto all = make_batch(obs, net_->normaliser());
  auto t_actions = torch::tensor(actions, torch::kInt64);
  auto t_old = torch::tensor(old_logp);
  auto t_adv = torch::tensor(adv);
  t_adv = (t_adv - t_adv.mean()) / (t_adv.std() + 1e-8);
  auto t_ret = torch::tensor(ret);
  std::vector<std::int64_t> order(obs.size());
  int batches = 0;
  bool stop = false;
  for (int epoch = 0; epoch < c.epochs && !stop; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t at = 0; at < order.size(); at += static_cast<std::size_t>(c.minibatch)) {
      const auto n = std::min<std::size_t>(static_cast<std::size_t>(c.minibatch), order.size() - at);
      // With data-parallel learners each takes its share of the minibatch, scaled by the share's
      // size: the summed gradients are the whole minibatch's mean gradient.
      const auto ranks = static_cast<std::size_t>(sync_ ? sync_->size() : 1), rank = static_cast<std::size_t>(sync_ ? sync_->rank() : 0);
      const auto from = at + n * rank / ranks, to = at + n * (rank + 1) / ranks;
      const double share = static_cast<double>(to - from) / static_cast<double>(n);
      actor_->zero_grad();
      critic_->zero_grad();
      torch::Tensor idx;
      Loss l;
      if (to > from) {
        idx = torch::tensor(std::vector<std::int64_t>(order.begin() + static_cast<std::ptrdiff_t>(from),
                                                      order.begin() + static_cast<std::ptrdiff_t>(to)), torch::kInt64);
        l = loss(all.index(idx), t_actions.index_select(0, idx), t_old.index_select(0, idx), t_adv.index_select(0, idx),
                 t_ret.index_select(0, idx));
        (sync_ ? l.total * share : l.total).backward();
      }
      double terms[5] = {0, 0, 0, 0, 0};  // policy, value, entropy, template distance, KL (this share's part)
      if (to > from) {
        terms[0] = l.policy.item<double>() * share;
        terms[1] = l.value.item<double>() * share;
        terms[2] = l.entropy.item<double>() * share;
        terms[3] = l.template_distance.item<double>() * share;
      }
      if (sync_) {
        std::vector<torch::Tensor> grads;
        for (auto& p : net_->parameters()) {
          if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
          grads.push_back(p.grad());
        }
        sync_->allreduce(grads);
      }
      // Apart: a large critic gradient must not scale the actor's step down.
      torch::nn::utils::clip_grad_norm_(net_->actor_parameters(), c.max_grad_norm);
      torch::nn::utils::clip_grad_norm_(net_->critic_parameters(), c.max_grad_norm);
      actor_->step();
      critic_->step();
      if (to > from) {
        torch::NoGradGuard g;
        auto out = net_->forward(all.index(idx));
        auto logp = out.logp_row.gather(1, t_actions.index_select(0, idx).view({-1, 1})).squeeze(1);
        terms[4] = (t_old.index_select(0, idx) - logp).mean().item<double>() * share;
      }
      if (sync_) {
        auto t = torch::from_blob(terms, {5}, torch::kFloat64).clone();
        std::vector<torch::Tensor> v{t};
        sync_->allreduce(v);
        for (int k = 0; k < 5; ++k) terms[k] = t[k].item<double>();
      }
      st.policy_loss += terms[0];
      st.value_loss += terms[1];
      st.entropy += terms[2];
      st.template_distance += terms[3];
      st.approx_kl += terms[4];
      stop = c.target_kl > 0 && terms[4] > c.target_kl;
      ++batches;
      if (stop) break;
    }
  }
  st.minibatches = batches;
  for (double* v : {&st.policy_loss, &st.value_loss, &st.entropy, &st.template_distance, &st.approx_kl}) *v /= batches;
  return st;
}

namespace {
// An archive as a file, written atomically (a reader never sees half a file), and as bytes.
void write_archive(torch::serialize::OutputArchive& ar, const std::string& path, const char* what) {
  auto tmp = path + ".tmp";
  guarded(path, what, [&] {
    ar.save_to(tmp);
    return 0;
  });
  std::filesystem::rename(tmp, path);
}

std::string archive_bytes(torch::serialize::OutputArchive& ar) {
  std::string out;
  ar.save_to([&](const void* data, std::size_t n) {
    out.append(static_cast<const char*>(data), n);
    return n;
  });
  return out;
}
}  // namespace

torch::serialize::OutputArchive Ppo::checkpoint_archive(int episode, const std::mt19937_64& rng) const {
  torch::serialize::OutputArchive ar, net, actor, critic;
  net_->save(net);
  actor_->save(actor);
  critic_->save(critic);
  ar.write("net", net);
  ar.write("actor", actor);
  ar.write("critic", critic);
  if (es_) {
    torch::serialize::OutputArchive es;
    es_->save(es);
    ar.write("es", es);
  }
  write_network(ar, config_.network, config_.linear);
  ar.write("episode", scalar(episode));
  std::ostringstream r;
  r << rng;
  auto text = r.str();
  ar.write("rng", torch::from_blob(text.data(), {static_cast<std::int64_t>(text.size())}, torch::kUInt8).clone());
  return ar;
}

void Ppo::save(const std::string& path, int episode, const std::mt19937_64& rng) const {
  auto ar = checkpoint_archive(episode, rng);
  write_archive(ar, path, "write the checkpoint");
}

std::string Ppo::checkpoint_bytes(int episode, const std::mt19937_64& rng) const {
  auto ar = checkpoint_archive(episode, rng);
  return archive_bytes(ar);
}

namespace {
torch::serialize::OutputArchive model_archive(const PolicyNet& net, const NetworkConfig& n, bool linear, int episode) {
  torch::serialize::OutputArchive ar, archive;
  net->save(archive);
  ar.write("net", archive);
  write_network(ar, n, linear);
  ar.write("episode", scalar(episode));
  return ar;
}
}  // namespace

void Ppo::save_model(const std::string& path, int episode) const {
  auto ar = model_archive(net_, config_.network, config_.linear, episode);
  write_archive(ar, path, "write the model");
}

std::string Ppo::model_bytes(int episode) const {
  auto ar = model_archive(net_, config_.network, config_.linear, episode);
  return archive_bytes(ar);
}

int Ppo::load(const std::string& path, std::mt19937_64& rng) {
  return load_archive(path, rng, [&](torch::serialize::InputArchive& ar) { ar.load_from(path); });
}

int Ppo::load_bytes(const std::string& bytes, const std::string& source, std::mt19937_64& rng) {
  return load_archive(source, rng, [&](torch::serialize::InputArchive& ar) { ar.load_from(bytes.data(), bytes.size()); });
}

int Ppo::load_archive(const std::string& path, std::mt19937_64& rng,
                      const std::function<void(torch::serialize::InputArchive&)>& fill) {
  return guarded(path, "read the checkpoint", [&] {
    torch::serialize::InputArchive ar, net, actor, critic;
    fill(ar);
    auto [n, linear] = read_network(ar);
    if (n.stream_hidden != config_.network.stream_hidden || n.hidden != config_.network.hidden || linear != config_.linear ||
        (!linear && n.direct != config_.network.direct) || (!linear && n.direct && n.direct_inputs != config_.network.direct_inputs))
      throw Error(fmt::format("{}: the checkpoint's network (stream_hidden {}, hidden {}, {}{}) is not the config's", path,
                              n.stream_hidden, n.hidden, linear ? "linear" : "compound",
                              !linear && n.direct ? fmt::format(", direct path of {} inputs", n.direct_inputs) : ""));
    ar.read("net", net);
    ar.read("actor", actor);
    ar.read("critic", critic);
    net_->load(net);
    actor_->load(actor);
    critic_->load(critic);
    torch::serialize::InputArchive es;
    if (es_ && ar.try_read("es", es)) es_->load(es);
    torch::Tensor t;
    ar.read("rng", t);
    std::string text(reinterpret_cast<const char*>(t.data_ptr<std::uint8_t>()), static_cast<std::size_t>(t.numel()));
    std::istringstream in(text);
    in >> rng;
    return static_cast<int>(read_scalar(ar, "episode"));
  });
}

namespace {
// The model in `ar` once `load` filled it; `source` names it in errors.
template <class Load>
LoadedModel read_model(const std::string& source, Load&& load) {
  return guarded(source, "read the model", [&] {
    torch::serialize::InputArchive ar, net;
    load(ar);
    auto [n, linear] = read_network(ar);
    LoadedModel m;
    try {
      m.net = PolicyNet(n, linear);
    } catch (const Error& e) {  // a network this build cannot make (a direct path of another width)
      throw Error(fmt::format("{}: {}", source, e.what()));
    }
    ar.read("net", net);
    m.net->load(net);
    m.net->eval();
    // A diverged or damaged model would serve P that every agent rejects: refused here.
    for (const auto& p : m.net->named_parameters())
      if (!torch::isfinite(p.value()).all().item<bool>())
        throw Error(fmt::format("{}: parameter '{}' holds NaN or Inf (a diverged or damaged model)", source, p.key()));
    m.version = static_cast<std::uint32_t>(read_scalar(ar, "episode"));
    return m;
  });
}
}  // namespace

LoadedModel load_model(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("{}: no such model file", path));
  return read_model(path, [&](torch::serialize::InputArchive& ar) { ar.load_from(path); });
}

LoadedModel load_model_bytes(const std::string& bytes, const std::string& source) {
  return read_model(source, [&](torch::serialize::InputArchive& ar) { ar.load_from(bytes.data(), bytes.size()); });
}

agent::LinearPolicy export_linear(PolicyNet& net) {
  if (!net->linear()) throw Error("export_linear: the network is not the linear policy (train with linear: true)");
  auto* layer = net->policy_head()->ptr(0)->as<torch::nn::Linear>();
  auto w = layer->weight.detach().contiguous();
  auto b = layer->bias.detach().contiguous();
  agent::LinearPolicy p;
  for (int k = 0; k < kStates * kStates; ++k) {
    for (int i = 0; i < agent::kFeatures; ++i) p.w[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = w[k][i].item<float>();
    p.w[static_cast<std::size_t>(k)][agent::kFeatures] = b[k].item<float>();
  }
  return p;
}

}  // namespace swarm::cc
