// A player: a decider and what it runs on, written the same way for either side of a match,
// "DECIDER[:FILE]": `pfsm-drl:m.pt` runs that network (served in process by the command
// center), `pfsm-rl:p.txt` that linear policy, a bare `pfsm-drl` or `pfsm-rl` the rule template
// P^t (or the file a flag such as --model gives it), `plugin:lib.so` a decider plugin's P
// (swarm/agent/plugin_abi.hpp; the file is required), `fsm` and `ifelse` take no file. Only the
// text: the files are read by whoever plays it. Throws swarm::Error on bad input.
#pragma once

#include <string>
#include <string_view>

#include "swarm/agent/decider.hpp"

namespace swarm::agent {

struct PlayerSpec {
  DeciderKind decider = DeciderKind::fsm;
  std::string model_file;   // pfsm-drl's network; empty: P^t
  std::string policy_file;  // pfsm-rl's linear policy; empty: P^t
  std::string plugin_file;  // plugin's shared library
  bool has_file() const { return !model_file.empty() || !policy_file.empty() || !plugin_file.empty(); }
  std::string label() const;  // "fsm", "pfsm-drl", "pfsm-drl:deploy/models/pfsm-drl.pt"
};

// "DECIDER[:FILE]". Refuses an unknown decider, a file for fsm or ifelse, an empty FILE.
PlayerSpec parse_player(std::string_view text);

// Gives `p` the network (`model`) or the linear policy (`policy`) a flag names; `flag` and
// `who` ("red", "the enemy") name them in the error when p's decider does not take that file
// or p has one already.
void attach_model(PlayerSpec& p, const std::string& file, std::string_view flag, std::string_view who);
void attach_policy(PlayerSpec& p, const std::string& file, std::string_view flag, std::string_view who);

}  // namespace swarm::agent
