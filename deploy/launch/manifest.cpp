#include "swarm/launch/manifest.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::launch {
namespace {

[[noreturn]] void fail(const std::string& path, const YAML::Node& n, const std::string& what) {
  auto m = n.Mark();
  throw Error(m.line >= 0 ? fmt::format("{}:{}:{}: {}", path, m.line + 1, m.column + 1, what) : fmt::format("{}: {}", path, what));
}

template <class T>
T get(const std::string& path, const YAML::Node& map, const std::string& key, T fallback) {
  auto n = map[key];
  if (!n) return fallback;
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(path, n, fmt::format("field '{}' has the wrong type", key));
  }
}

TeamEntry team(const std::string& path, const YAML::Node& root, const std::string& key, TeamEntry fallback) {
  auto n = root[key];
  if (!n) return fallback;
  if (!n.IsMap()) fail(path, n, fmt::format("field '{}' must be a mapping like {{decider: fsm}}", key));
  for (const auto& kv : n) {
    auto k = kv.first.as<std::string>();
    if (k != "decider" && k != "policy" && k != "model") fail(path, kv.first, fmt::format("unknown field '{}.{}'", key, k));
  }
  TeamEntry t;
  t.decider = get<std::string>(path, n, "decider", fallback.decider);
  t.policy = get<std::string>(path, n, "policy", "");
  t.model = get<std::string>(path, n, "model", "");
  if (!t.model.empty() && t.decider != "pfsm-drl")
    fail(path, n["model"], fmt::format("field '{}.model': only pfsm-drl takes P from a command center", key));
  static const std::set<std::string> deciders{"pfsm-drl", "pfsm-rl", "fsm", "ifelse"};
  if (!deciders.count(t.decider))
    fail(path, n["decider"], fmt::format("field '{}.decider': unknown decider '{}' (pfsm-drl, pfsm-rl, fsm, ifelse)", key, t.decider));
  return t;
}

}  // namespace

Manifest load_manifest(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(fmt::format("manifest {}: cannot open the file", path));
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}:{}:{}: malformed YAML: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw Error(fmt::format("manifest {}: must be a YAML mapping", path));
  static const std::set<std::string> known{"name", "scenario", "team_size", "matches", "seed", "lockstep",
                                           "backend", "decision_period_s", "red", "blue", "record", "speed", "perception"};
  for (const auto& kv : root)
    if (!known.count(kv.first.as<std::string>())) fail(path, kv.first, fmt::format("unknown field '{}'", kv.first.as<std::string>()));
  Manifest m;
  m.name = get<std::string>(path, root, "name", "match");
  m.scenario = get<std::string>(path, root, "scenario", m.scenario);
  m.team_size = get<int>(path, root, "team_size", m.team_size);
  m.matches = get<int>(path, root, "matches", m.matches);
  m.seed = get<std::uint64_t>(path, root, "seed", m.seed);
  m.lockstep = get<bool>(path, root, "lockstep", m.lockstep);
  m.speed = get<double>(path, root, "speed", m.speed);
  m.backend = get<std::string>(path, root, "backend", m.backend);
  m.decision_period_s = get<double>(path, root, "decision_period_s", m.decision_period_s);
  m.record = get<bool>(path, root, "record", m.record);
  m.perception = get<bool>(path, root, "perception", m.perception);
  m.red = team(path, root, "red", m.red);
  m.blue = team(path, root, "blue", m.blue);
  if (m.team_size < 1 || m.team_size > 100) fail(path, root["team_size"], "field 'team_size' must be in 1..100");
  if (m.matches < 1) fail(path, root["matches"], "field 'matches' must be at least 1");
  if (m.backend != "fast" && m.backend != "cyclone") fail(path, root["backend"], "field 'backend': fast or cyclone");
  return m;
}

}  // namespace swarm::launch
