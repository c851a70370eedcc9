#include "swarm/agent/match.hpp"

#include "swarm/agent/observation.hpp"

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
  std::vector<ObservationWindow> windows(w.vehicles.size());
  std::vector<std::shared_ptr<ExternalMatrix>> external(w.vehicles.size());
  auto server_of = [&](msg::Team t) { return t == msg::Team::red ? o.red_server : o.blue_server; };
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    const auto& v = w.vehicles[i];
    bool red = v.team == msg::Team::red;
    int rank = red ? v.id - 1 : v.id - 1 - s.red.count;
    auto config = red ? o.red : o.blue;
    if (config.decider == DeciderKind::pfsm_drl && server_of(v.team)) {
      // Its own source of P, valid for the decision it was served for only.
      external[i] = std::make_shared<ExternalMatrix>(0.5 * config.decision_period_s);
      config.decider_config.external = external[i];
    }
    agents.emplace_back(v.id, v.team, rank, red ? s.red.count : s.blue.count, std::move(config));
  }
  std::vector<Perception> percepts(w.vehicles.size());
  std::vector<msg::Observation> asks;
  std::vector<std::size_t> asking;
  std::vector<std::optional<Matrix>> served;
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
    std::vector<std::vector<TeammateReport>> mates_of(w.vehicles.size());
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
      percepts[i] = perceive(own, v.missiles, &seen[i], mates);
      windows[i].push(w.time_s, own.motion, agents[i].state(), mates, &seen[i], v.team);
      mates_of[i] = std::move(mates);
    }
    // The network's turn: each team's deciding agents, batched, before they decide.
    for (auto team : {msg::Team::red, msg::Team::blue}) {
      auto* server = server_of(team);
      if (!server) continue;
      asks.clear();
      asking.clear();
      for (std::size_t i = 0; i < w.vehicles.size(); ++i)
        if (external[i] && w.vehicles[i].alive && w.vehicles[i].team == team && agents[i].decision_due(w.time_s)) {
          asks.push_back(observe(s, agents[i], percepts[i], windows[i], w.tick));
          asking.push_back(i);
        }
      if (asks.empty()) continue;
      served.assign(asks.size(), std::nullopt);
      server->serve(asks, served);
      for (std::size_t k = 0; k < asking.size(); ++k) {
        auto& ext = *external[asking[k]];
        ext.now(w.time_s);
        if (served[k]) ext.set(*served[k], w.time_s);
        else ext.clear();  // nothing served: P^t
      }
    }
    for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
      const auto& v = w.vehicles[i];
      if (!v.alive) continue;
      const auto& p = percepts[i];
      auto own = sim::pose_of(v, w.time_s);
      auto t0 = std::chrono::steady_clock::now();
      auto out = agents[i].tick(s, p, w.time_s);
      if (o.tick_us)
        o.tick_us->push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      cmds[i] = out.command;
      if (o.states) o.states->push_back({w.time_s, v.id, out.state});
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
    for (auto team : {msg::Team::red, msg::Team::blue})
      if (auto* server = server_of(team)) server->step_done(w, events);
    for (const auto& e : events) {
      if (e.kind == msg::CombatEventKind::kill)
        for (auto& win : windows) win.forget(e.target_id);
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
    for (const auto& v : w.vehicles)
      if (v.alive && v.team == team) out->missiles += v.missiles;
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

std::pair<double, double> wilson(int k, int n) {
  if (n == 0) return {0, 1};
  const double z = 1.96, p = static_cast<double>(k) / n, nn = n;
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / (1 + z * z / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace swarm::agent
