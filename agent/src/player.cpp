#include "swarm/agent/player.hpp"

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::agent {

std::string PlayerSpec::label() const {
  std::string s(to_string(decider));
  if (!model_file.empty()) s += ":" + model_file;
  if (!policy_file.empty()) s += ":" + policy_file;
  if (!plugin_file.empty()) s += ":" + plugin_file;
  return s;
}

PlayerSpec parse_player(std::string_view text) {
  const auto colon = text.find(':');
  PlayerSpec p;
  p.decider = parse_decider(text.substr(0, colon));
  if (colon == std::string_view::npos) {
    if (p.decider == DeciderKind::plugin)
      throw Error(fmt::format("'{}': the plugin decider needs its shared library: plugin:PATH", text));
    return p;
  }
  const std::string file(text.substr(colon + 1));
  if (file.empty()) throw Error(fmt::format("'{}': no file after ':' (DECIDER[:FILE])", text));
  if (p.decider == DeciderKind::pfsm_drl) p.model_file = file;
  else if (p.decider == DeciderKind::pfsm_rl) p.policy_file = file;
  else if (p.decider == DeciderKind::plugin) p.plugin_file = file;
  else
    throw Error(fmt::format("'{}': {} takes no file (pfsm-drl:MODEL runs a network, pfsm-rl:POLICY a linear policy, plugin:LIB.so a plugin)",
                            text, to_string(p.decider)));
  return p;
}

namespace {

void attach(PlayerSpec& p, const std::string& file, std::string_view flag, std::string_view who, DeciderKind takes,
            std::string PlayerSpec::*field, std::string_view what) {
  if (file.empty()) return;
  if (p.decider != takes)
    throw Error(fmt::format("{} {}: {}'s decider is {}; only {} runs {}", flag, file, who, to_string(p.decider),
                            to_string(takes), what));
  if (!(p.*field).empty()) throw Error(fmt::format("{} {}: {} has {} already ({})", flag, file, who, p.*field, p.label()));
  p.*field = file;
}

}  // namespace

void attach_model(PlayerSpec& p, const std::string& file, std::string_view flag, std::string_view who) {
  attach(p, file, flag, who, DeciderKind::pfsm_drl, &PlayerSpec::model_file, "a network");
}

void attach_policy(PlayerSpec& p, const std::string& file, std::string_view flag, std::string_view who) {
  attach(p, file, flag, who, DeciderKind::pfsm_rl, &PlayerSpec::policy_file, "a linear policy");
}

}  // namespace swarm::agent
