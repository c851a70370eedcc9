#include "swarm/agent/match.hpp"

#include <chrono>
#include <cmath>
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
  // What the DDS agents have from each other: the state each reported at its last decision,
  // used from the tick after it was sent.
  std::map<std::uint16_t, std::vector<TeammateReport>> reports;  // by vehicle: the last two
  MatchResult r;
  std::vector<msg::CombatEvent> events;
  std::vector<sim::Command> cmds(w.vehicles.size());
  std::vector<sim::FireRequest> fires;
  while (!w.finished()) {
    auto seen = sim::detect_all(s, w);
    fires.clear();
    std::vector<std::pair<std::uint16_t, TeammateReport>> new_reports;
    for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
      const auto& v = w.vehicles[i];
      cmds[i] = {};
      if (!v.alive) continue;
      std::vector<TeammateReport> mates;
      for (const auto& [mid, list] : reports) {
        const auto* mate = w.find(mid);
        if (mid == v.id || mate->team != v.team || !mate->alive) continue;
        for (auto it = list.rbegin(); it != list.rend(); ++it)
          if (it->tick < w.tick) {
            mates.push_back(*it);
            break;
          }
      }
      auto own = sim::pose_of(v, w.time_s);
      auto p = perceive(own, v.missiles, &seen[i], mates);
      auto t0 = std::chrono::steady_clock::now();
      auto out = agents[i].tick(s, p, w.time_s);
      if (o.tick_us)
        o.tick_us->push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      cmds[i] = out.command;
      if (out.fire_at) fires.push_back({v.id, *out.fire_at});
      if (out.decided)
        new_reports.push_back({v.id, {v.id, own.motion, out.state, out.help ? out.help->threat : std::uint16_t{0}, w.tick}});
    }
    for (auto& [id, rep] : new_reports) {
      auto& list = reports[id];
      list.push_back(rep);
      if (list.size() > 2) list.erase(list.begin());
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
