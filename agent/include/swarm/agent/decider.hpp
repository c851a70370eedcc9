// The four deciders behind one interface (the paper's ablation):
//   pfsm-drl  P from the command center's network (set from outside; the rule template
//             P^t while it is late or missing),
//   pfsm-rl   P from a linear policy over the condition features (loaded from a file),
//   fsm       hard if-then transitions with priorities (the paper's enemy),
//   ifelse    stateless rules: each decision picks a state from the conditions alone,
//   plugin    P from a user's shared library (swarm/agent/plugin_abi.hpp), as pfsm-rl's.
// Every decider respects the allowed-transition mask. A P that fails check_matrix() is
// rejected, counted and replaced by P^t, never obeyed. Not thread-safe.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "swarm/agent/conditions.hpp"
#include "swarm/agent/pfsm.hpp"
#include "swarm/agent/plugin.hpp"

namespace swarm::agent {

enum class DeciderKind { pfsm_drl, pfsm_rl, fsm, ifelse, plugin };
std::string_view to_string(DeciderKind k);
DeciderKind parse_decider(std::string_view s);  // throws swarm::Error on an unknown name

// The rule template P^t: the conditions made probabilistic. Each state gets a desirability
// from the conditions (the same priorities as the FSM's rules), the current state a bonus
// (hysteresis: what keeps a PFSM from jittering), and each row is a softmax over the
// allowed successors at temperature `temperature`.
struct RuleTemplateParams {
  double hysteresis = 1.0;
  double temperature = 0.5;
};
Matrix rule_template(const Conditions& c, const RuleTemplateParams& params = {});

// Each row the softmax of its logits over the allowed successors (0 elsewhere): how P^t,
// the linear policy and a perturbed network row turn logits into P.
Matrix masked_softmax(const std::array<std::array<double, kStates>, kStates>& logits);

// A linear policy: logits(s, s') = W[s][s'] . features + b[s][s']; masked row softmax.
struct LinearPolicy {
  std::array<std::array<float, kFeatures + 1>, kStates * kStates> w{};  // last column: bias
  Matrix matrix(const std::array<float, kFeatures>& features) const;
};
// Text format (one header line "swarm-linear-policy 1 <features>", then 25 lines of
// features+1 numbers, row-major over (from, to)); errors name the file and line.
LinearPolicy load_linear_policy(const std::string& path);
void save_linear_policy(const LinearPolicy& p, const std::string& path);

// The stateless rules (what ifelse decides, and what the deadlock metric compares with):
// escape a threat, else track a visible enemy while armed, else support a call, else search.
State stateless_rule(const Conditions& c);

class Decider {
 public:
  virtual ~Decider() = default;
  virtual DeciderKind kind() const = 0;
  // The next state, from the conditions and the current state.
  virtual State decide(const sim::Scenario& s, const Conditions& c, State current) = 0;
  // The P the last decision used (PFSM deciders; empty for fsm and ifelse).
  const std::optional<Matrix>& last_matrix() const { return last_; }
  std::uint64_t rejected_matrices() const { return rejected_; }
  const std::string& last_rejection() const { return last_rejection_; }

 protected:
  std::optional<Matrix> last_;
  std::uint64_t rejected_ = 0;
  std::string last_rejection_;
};

// PFSM-DRL's source of P: the node sets the command center's matrix as it arrives; a
// matrix older than `max_age_s` (decision time) is treated as missing.
class ExternalMatrix {
 public:
  explicit ExternalMatrix(double max_age_s = 1.0) : max_age_s_(max_age_s) {}
  void set(const Matrix& p, double time_s) {
    p_ = p;
    at_s_ = time_s;
  }
  void clear() { p_.reset(); }
  void now(double time_s) { now_s_ = time_s; }
  std::optional<Matrix> get() const {
    if (!p_ || now_s_ - at_s_ > max_age_s_) return std::nullopt;
    return p_;
  }

 private:
  double max_age_s_;
  std::optional<Matrix> p_;
  double at_s_ = 0, now_s_ = 0;
};

struct DeciderConfig {
  RuleTemplateParams rule;
  std::shared_ptr<ExternalMatrix> external;    // pfsm-drl (made if absent)
  std::optional<LinearPolicy> policy;          // pfsm-rl (P^t if absent)
  std::shared_ptr<const DeciderPlugin> plugin;  // plugin (required): each decider makes its own policy
};

// Throws swarm::Error for a plugin decider without its plugin, or a plugin that makes no policy.
std::unique_ptr<Decider> make_decider(DeciderKind kind, DeciderConfig config = {});

}  // namespace swarm::agent
