#include "swarm/agent/decider.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::agent {

// The plugin interface restates the decision core's sizes (it stands alone).
static_assert(plugin::kStates == kStates && plugin::kFeatures == kFeatures);

std::string_view to_string(DeciderKind k) {
  switch (k) {
    case DeciderKind::pfsm_drl: return "pfsm-drl";
    case DeciderKind::pfsm_rl: return "pfsm-rl";
    case DeciderKind::fsm: return "fsm";
    case DeciderKind::ifelse: return "ifelse";
    case DeciderKind::plugin: return "plugin";
  }
  return "?";
}

DeciderKind parse_decider(std::string_view s) {
  for (auto k : {DeciderKind::pfsm_drl, DeciderKind::pfsm_rl, DeciderKind::fsm, DeciderKind::ifelse, DeciderKind::plugin})
    if (s == to_string(k)) return k;
  throw Error(fmt::format("unknown decider '{}' (choose pfsm-drl, pfsm-rl, fsm, ifelse or plugin)", s));
}

namespace {

// Desirability of each state under the conditions: the rules, as numbers.
std::array<double, kStates> desirability(const Conditions& c) {
  std::array<double, kStates> d{};
  const bool armed = c.missiles > 0;
  d[index(State::search)] = c.visible_enemies == 0 && !c.help_requested ? 2.0 : 0.0;
  d[index(State::track)] = c.visible_enemies > 0 && armed ? 2.0 + (c.shot_ready ? 1.0 : 0.0) - 0.5 * c.threats : -1.0;
  d[index(State::escape)] = c.threats > 0 ? (armed && !c.outnumbered ? 1.5 : 3.0) : (!armed && c.visible_enemies ? 2.0 : -1.0);
  d[index(State::cooperate)] = c.outnumbered ? 2.5 : -1.0;
  d[index(State::support)] = c.help_requested && c.visible_enemies == 0 ? 2.5 : -1.0;
  return d;
}


class PfsmDecider final : public Decider {
 public:
  PfsmDecider(DeciderKind kind, DeciderConfig c) : kind_(kind), config_(std::move(c)) {
    if (kind_ == DeciderKind::pfsm_drl && !config_.external) config_.external = std::make_shared<ExternalMatrix>();
    if (kind_ == DeciderKind::plugin) {
      if (!config_.plugin) throw Error("the plugin decider needs its plugin (plugin:PATH)");
      policy_ = config_.plugin->create();
    }
  }
  DeciderKind kind() const override { return kind_; }
  State decide(const sim::Scenario& s, const Conditions& c, State current) override {
    std::optional<Matrix> p;
    if (kind_ == DeciderKind::pfsm_drl) p = config_.external->get();
    if (kind_ == DeciderKind::pfsm_rl && config_.policy) p = config_.policy->matrix(features(s, c));
    if (kind_ == DeciderKind::plugin) p = plugin_matrix(s, c, current);
    if (p) {
      auto why = check_matrix(*p);
      if (!why.empty()) {
        ++rejected_;
        last_rejection_ = why;
        p.reset();
      }
    }
    if (!p) p = rule_template(c, config_.rule);
    last_ = p;
    return pfsm_step(*p, current);
  }

 private:
  std::optional<Matrix> plugin_matrix(const sim::Scenario& s, const Conditions& c, State current) {
    plugin::DecisionInput in{};
    const auto f = features(s, c);
    for (int i = 0; i < kFeatures; ++i) in.features[i] = f[static_cast<std::size_t>(i)];
    in.current_state = index(current);
    for (State from : kAllStates)
      for (State to : kAllStates) in.allowed[index(from)][index(to)] = allowed(from, to);
    double out[kStates][kStates] = {};
    if (!policy_->matrix(in, out)) return std::nullopt;
    Matrix p{};
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j < kStates; ++j) p[static_cast<std::size_t>(i * kStates + j)] = static_cast<float>(out[i][j]);
    return p;
  }

  DeciderKind kind_;
  DeciderConfig config_;  // (holds the plugin: it outlives policy_)
  DeciderPlugin::Policy policy_{nullptr, nullptr};
};

// The paper's enemy: per-state if-then rules with priorities, no hysteresis. An enemy that
// drifts in and out of threat range flips it between Track and Escape every decision.
class FsmDecider final : public Decider {
 public:
  DeciderKind kind() const override { return DeciderKind::fsm; }
  State decide(const sim::Scenario&, const Conditions& c, State current) override {
    const bool armed = c.missiles > 0;
    auto go = [&](State to) { return allowed(current, to) ? to : current; };
    switch (current) {
      case State::search:
        if (c.threats > 0) return go(State::escape);
        if (c.visible_enemies > 0 && armed) return go(State::track);
        if (c.help_requested) return go(State::support);
        return current;
      case State::track:
        if (c.threats > 0) return go(State::escape);
        if (c.outnumbered) return go(State::cooperate);
        if (c.visible_enemies == 0 || !armed) return go(State::search);
        return current;
      case State::escape:
        if (c.threats == 0 && c.visible_enemies > 0 && armed) return go(State::track);
        if (c.threats == 0 && c.visible_enemies == 0) return go(State::search);
        return current;
      case State::cooperate:
        if (c.threats > 0) return go(State::escape);
        if (!c.outnumbered && c.visible_enemies > 0 && armed) return go(State::track);
        if (c.visible_enemies == 0) return go(State::search);
        return current;
      case State::support:
        if (c.threats > 0) return go(State::escape);
        if (c.visible_enemies > 0 && armed) return go(State::track);
        if (!c.help_requested) return go(State::search);
        return current;
    }
    return current;
  }
};

// Stateless rules: the same conditions always give the same state, whatever came before
// (the mask still holds: a forbidden jump stays put until it is allowed).
class IfElseDecider final : public Decider {
 public:
  DeciderKind kind() const override { return DeciderKind::ifelse; }
  State decide(const sim::Scenario&, const Conditions& c, State current) override {
    State want = stateless_rule(c);
    return allowed(current, want) ? want : current;
  }
};

}  // namespace

State stateless_rule(const Conditions& c) {
  if (c.threats > 0) return State::escape;
  if (c.visible_enemies > 0 && c.missiles > 0) return State::track;
  if (c.help_requested) return State::support;
  return State::search;
}

Matrix masked_softmax(const std::array<std::array<double, kStates>, kStates>& logits) {
  Matrix p{};
  for (State from : kAllStates) {
    double mx = -INFINITY;
    for (State to : kAllStates)
      if (allowed(from, to)) mx = std::max(mx, logits[index(from)][index(to)]);
    double sum = 0;
    for (State to : kAllStates)
      if (allowed(from, to)) sum += std::exp(logits[index(from)][index(to)] - mx);
    for (State to : kAllStates)
      at(p, from, to) = allowed(from, to) ? static_cast<float>(std::exp(logits[index(from)][index(to)] - mx) / sum) : 0.f;
  }
  return p;
}

Matrix rule_template(const Conditions& c, const RuleTemplateParams& params) {
  auto d = desirability(c);
  std::array<std::array<double, kStates>, kStates> logits{};
  for (State from : kAllStates)
    for (State to : kAllStates)
      logits[index(from)][index(to)] = (d[index(to)] + (from == to ? params.hysteresis : 0.0)) / params.temperature;
  return masked_softmax(logits);
}

Matrix LinearPolicy::matrix(const std::array<float, kFeatures>& f) const {
  std::array<std::array<double, kStates>, kStates> logits{};
  for (int k = 0; k < kStates * kStates; ++k) {
    double z = w[static_cast<std::size_t>(k)][kFeatures];
    for (int i = 0; i < kFeatures; ++i) z += w[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] * f[static_cast<std::size_t>(i)];
    logits[static_cast<std::size_t>(k / kStates)][static_cast<std::size_t>(k % kStates)] = z;
  }
  return masked_softmax(logits);
}

LinearPolicy load_linear_policy(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("policy {}: cannot open the file", path));
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line)) throw Error(fmt::format("policy {}: empty file", path));
  std::istringstream header(line);
  std::string magic;
  int version = 0, features = 0;
  header >> magic >> version >> features;
  if (magic != "swarm-linear-policy" || version != 1)
    throw Error(fmt::format("policy {}:1: not a swarm-linear-policy 1 file", path));
  if (std::string extra; header >> extra) throw Error(fmt::format("policy {}:1: unexpected '{}' after the header", path, extra));
  if (features != kFeatures)
    throw Error(fmt::format("policy {}:1: {} features, this build has {}", path, features, kFeatures));
  LinearPolicy p;
  for (int k = 0; k < kStates * kStates; ++k) {
    ++line_no;
    if (!std::getline(in, line))
      throw Error(fmt::format("policy {}:{}: file ends after {} of {} rows", path, line_no, k, kStates * kStates));
    std::istringstream row(line);
    for (int i = 0; i <= kFeatures; ++i) {
      float v = 0;
      if (!(row >> v) || !std::isfinite(v))
        throw Error(fmt::format("policy {}:{}: value {} is missing or not a finite number", path, line_no, i + 1));
      p.w[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = v;
    }
    if (std::string extra; row >> extra)
      throw Error(fmt::format("policy {}:{}: more than {} values (the {} weights and the bias)", path, line_no,
                              kFeatures + 1, kFeatures));
  }
  while (std::getline(in, line)) {  // only blank lines may follow the last row
    ++line_no;
    if (line.find_first_not_of(" \t\r") != std::string::npos)
      throw Error(fmt::format("policy {}:{}: more than {} rows", path, line_no, kStates * kStates));
  }
  return p;
}

void save_linear_policy(const LinearPolicy& p, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error(fmt::format("policy {}: cannot write the file", path));
  out << "swarm-linear-policy 1 " << kFeatures << "\n";
  for (const auto& row : p.w) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? " " : "") << fmt::format("{:.9g}", row[i]);
    out << "\n";
  }
}

std::unique_ptr<Decider> make_decider(DeciderKind kind, DeciderConfig config) {
  switch (kind) {
    case DeciderKind::pfsm_drl:
    case DeciderKind::pfsm_rl:
    case DeciderKind::plugin: return std::make_unique<PfsmDecider>(kind, std::move(config));
    case DeciderKind::fsm: return std::make_unique<FsmDecider>();
    case DeciderKind::ifelse: return std::make_unique<IfElseDecider>();
  }
  return nullptr;
}

}  // namespace swarm::agent
