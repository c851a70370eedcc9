#include "swarm/agent/match.hpp"

#include <map>

namespace swarm::agent {
namespace {

void add(BehaviourFigures& sum, const BehaviourFigures& f) {
  sum.alive_s += f.alive_s;
  sum.switches += f.switches;
  sum.switches_per_min += f.switches_per_min;
  sum.oscillations += f.oscillations;
  sum.deadlock_fraction += f.deadlock_fraction;
  sum.stalled_fraction += f.stalled_fraction;
  for (int i = 0; i < kStates; ++i) sum.time_in_state_s[static_cast<std::size_t>(i)] += f.time_in_state_s[static_cast<std::size_t>(i)];
}

}  // namespace

MatchResult play_match(const sim::Scenario& s, const MatchOptions& o) {
  sim::Rng rng(o.seed);
  auto w = sim::initial_world(s, rng);
  std::vector<AgentCore> agents;
  for (const auto& v : w.vehicles) {
    bool red = v.team == msg::Team::red;
    int rank = red ? v.id - 1 : v.id - 1 - s.red.count;
    agents.emplace_back(v.id, v.team, rank, red ? s.red.count : s.blue.count, red ? o.red : o.blue);
  }
  struct Open {
    HelpRequest request;
    double until_s;
  };
  std::map<std::uint16_t, Open> help;  // by sender
  MatchResult r;
  std::vector<msg::CombatEvent> events;
  std::vector<sim::Command> cmds(w.vehicles.size());
  std::vector<sim::FireRequest> fires;
  while (!w.finished()) {
    auto seen = sim::detect_all(s, w);
    fires.clear();
    for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
      const auto& v = w.vehicles[i];
      cmds[i] = {};
      if (!v.alive) continue;
      Perception p;
      p.id = v.id;
      p.team = v.team;
      p.p = v.p;
      p.v = v.v;
      p.yaw_rad = v.yaw_rad;
      p.missiles = v.missiles;
      p.seen = contacts(seen[i]);
      for (const auto& t : w.vehicles)
        if (t.alive && t.team == v.team) p.teammates.push_back({t.id, t.team, t.p, t.v});
      for (const auto& [sender, h] : help)
        if (h.until_s >= w.time_s && w.find(sender)->alive && w.find(sender)->team == v.team) p.help.push_back(h.request);
      auto out = agents[i].tick(s, p, w.time_s);
      cmds[i] = out.command;
      if (out.fire_at) fires.push_back({v.id, *out.fire_at});
      if (out.help) help[v.id] = {*out.help, w.time_s + 1.0};
    }
    events.clear();
    sim::step(s, w, cmds, fires, rng, events);
    for (const auto& e : events) {
      auto* shooter = w.find(e.shooter_id);
      if (!shooter) continue;
      auto& team = shooter->team == msg::Team::red ? r.red : r.blue;
      team.shots += e.kind == msg::CombatEventKind::shot;
      team.kills += e.kind == msg::CombatEventKind::kill;
    }
  }
  r.outcome = w.outcome;
  r.ticks = w.tick;
  r.world_hash = sim::world_hash(w);
  for (auto [team, out] : {std::pair{msg::Team::red, &r.red}, std::pair{msg::Team::blue, &r.blue}}) {
    out->alive = w.alive(team);
    int n = 0;
    for (const auto& a : agents) {
      if (w.find(a.id())->team != team) continue;
      add(out->mean, a.figures());
      ++n;
    }
    if (n == 0) continue;
    double alive = out->mean.alive_s;
    for (int i = 0; i < kStates; ++i)
      out->occupancy[static_cast<std::size_t>(i)] = alive > 0 ? out->mean.time_in_state_s[static_cast<std::size_t>(i)] / alive : 0;
    out->mean.alive_s /= n;
    out->mean.switches_per_min /= n;
    out->mean.deadlock_fraction /= n;
    out->mean.stalled_fraction /= n;
  }
  return r;
}

}  // namespace swarm::agent
