#include "swarm/launch/manifest.hpp"

#include <algorithm>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "swarm/core/data.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::launch {
namespace {

TeamEntry team(yaml::Fields& root, const std::string& key, TeamEntry fallback, const std::string& source) {
  if (!root.has(key)) return fallback;
  auto n = root.sub(key, "{decider: fsm}");
  TeamEntry t;
  t.decider = n.text_or("decider", fallback.decider);
  static const std::set<std::string> deciders{"pfsm-drl", "pfsm-rl", "fsm", "ifelse", "plugin"};
  if (!deciders.count(t.decider))  // the words of `swarm play`'s own refusal
    n.get("decider").fail(fmt::format("unknown decider '{}' (pfsm-drl, pfsm-rl, fsm, ifelse, plugin)", t.decider));
  t.policy = data::find(n.text_or("policy", ""), source);
  t.model = data::find(n.text_or("model", ""), source);
  if (!t.model.empty() && t.decider != "pfsm-drl") n.get("model").fail("only pfsm-drl takes P from a command center");
  t.plugin = data::find(n.text_or("plugin", ""), source);
  if (!t.plugin.empty() && t.decider != "plugin") n.get("plugin").fail("only the plugin decider runs a plugin");
  if (t.plugin.empty() && t.decider == "plugin")
    n.get("decider").fail("the plugin decider needs 'plugin: LIB.so' (a decider plugin's shared library)");
  n.finish();
  return t;
}

}  // namespace

Manifest load_manifest(const std::string& path) {
  yaml::Fields f(yaml::load_file(path, "manifest"), path);
  Manifest m;
  m.name = f.text_or("name", "match");
  m.scenario = data::find(f.text_or("scenario", m.scenario), path);
  m.team_size = f.integer_or("team_size", m.team_size, limits::kTeamSize);
  m.matches = f.integer_or("matches", m.matches, limits::kMatches);
  m.seed = static_cast<std::uint64_t>(f.integer64_or("seed", static_cast<std::int64_t>(m.seed), limits::kSeed));
  m.lockstep = f.boolean_or("lockstep", m.lockstep);
  m.speed = f.number_or("speed", m.speed, limits::kSpeed);
  m.backend = f.choice_or("backend", m.backend, {"fast", "cyclone"});
  m.decision_period_s = f.number_or("decision_period_s", m.decision_period_s, limits::kDecisionPeriodS);
  m.record = f.boolean_or("record", m.record);
  m.view_port = f.integer_or("view_port", m.view_port, limits::kPort);
  m.network = f.choice_or("network", m.network, {"loopback", "shm"});
  m.perception = f.boolean_or("perception", m.perception);
  m.team_relay = f.boolean_or("team_relay", m.team_relay);
  if (auto list = f.find("onboard_perception"))
    for (const auto& v : list->items("a list of vehicle ids")) {
      const int id = static_cast<int>(v.integer(1, 2 * limits::kTeamSize.hi));
      if (std::find(m.onboard_perception.begin(), m.onboard_perception.end(), id) != m.onboard_perception.end())
        v.fail(fmt::format("vehicle {} is listed twice", id));
      m.onboard_perception.push_back(id);
    }
  m.red = team(f, "red", m.red, path);
  m.blue = team(f, "blue", m.blue, path);
  f.finish();
  return m;
}

}  // namespace swarm::launch
