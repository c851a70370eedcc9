#include "swarm/agent/match.hpp"

#include "swarm/agent/agent_step.hpp"

#include <chrono>
#include <cmath>

namespace swarm::agent {
namespace {

void add(BehaviourFigures& sum, const BehaviourFigures& f) {
  sum.alive_s += f.alive_s;
  sum.switches += f.switches;
  sum.switches_per_min += f.switches_per_min;
  sum.oscillations += f.oscillations;
  sum.deadlock_fraction += f.deadlock_fraction;
  sum.overridden_fraction += f.overridden_fraction;
  sum.stalled_fraction += f.stalled_fraction;
  for (int i = 0; i < kStates; ++i) sum.time_in_state_s[static_cast<std::size_t>(i)] += f.time_in_state_s[static_cast<std::size_t>(i)];
}

}  // namespace

Match::Match(const sim::Scenario& s, const MatchOptions& o)
    : s_(s), o_(o), w_(sim::initial_world(s, o.seeds ? *o.seeds : sim::MatchSeeds::of(o.seed))) {
  const std::size_t count = w_.vehicles.size();
  heard_.resize(count);
  cmds_.resize(count);
  for (const auto& v : w_.vehicles) {
    bool red = v.team == msg::Team::red;
    int rank = red ? v.id - 1 : v.id - 1 - s.red.count;
    agents_.emplace_back(v.id, v.team, rank, red ? s.red.count : s.blue.count, red ? o.red : o.blue);
  }
}

void Match::sense() {
  seen_ = sim::detect_all(s_, w_);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const auto& v = w_.vehicles[i];
    if (v.alive) agents_[i].sense(sim::pose_of(v, w_.time_s), v.missiles, &seen_[i], heard_[i], w_.tick, w_.time_s);
  }
  for (auto& a : asks_) a.clear();
  for (auto& a : asking_) a.clear();
}

const std::vector<msg::Observation>& Match::asks(msg::Team team) {
  const auto t = static_cast<std::size_t>(team == msg::Team::blue);
  if (asking_[t].empty())
    for (std::size_t i = 0; i < agents_.size(); ++i)
      if (agents_[i].takes_matrix() && w_.vehicles[i].alive && w_.vehicles[i].team == team && agents_[i].decision_due()) {
        asks_[t].push_back(agents_[i].observation(s_));
        asking_[t].push_back(i);
      }
  return asks_[t];
}

void Match::serve(msg::Team team, const std::vector<std::optional<Matrix>>& p) {
  const auto t = static_cast<std::size_t>(team == msg::Team::blue);
  for (std::size_t k = 0; k < asking_[t].size() && k < p.size(); ++k)
    if (p[k]) agents_[asking_[t][k]].serve(*p[k]);  // else P^t
}

void Match::finish() {
  const std::size_t count = agents_.size();
  fires_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    const auto& v = w_.vehicles[i];
    cmds_[i] = {};
    if (!v.alive) continue;
    auto t0 = std::chrono::steady_clock::now();
    auto out = agents_[i].act(s_);
    if (o_.tick_us)
      o_.tick_us->push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    cmds_[i] = out.command;
    if (o_.states) o_.states->push_back({w_.time_s, v.id, out.state});
    if (out.fire_at) fires_.push_back({v.id, *out.fire_at});
    if (!out.decided) continue;
    // Heard from the next tick on (every teammate has picked this tick's reports already).
    auto report = report_of(agents_[i].report(out));
    for (std::size_t j = 0; j < count; ++j)
      if (j != i && w_.vehicles[j].team == v.team) heard_[j].add(report);
  }
  events_.clear();
  sim::step(s_, w_, cmds_, fires_, events_);
  if (o_.world_hashes) o_.world_hashes->push_back(sim::world_hash(w_));
  if (o_.on_step) o_.on_step(w_);
  for (auto* server : {o_.red_server, o_.blue_server})
    if (server) server->step_done(w_, events_);
  for (const auto& e : events_) {
    if (e.kind == msg::CombatEventKind::kill)
      for (std::size_t j = 0; j < count; ++j) {
        heard_[j].kill(e.target_id);
        agents_[j].forget(e.target_id);
      }
    auto* shooter = w_.find(e.shooter_id);
    if (!shooter) continue;
    auto& team = shooter->team == msg::Team::red ? r_.red : r_.blue;
    team.shots += e.kind == msg::CombatEventKind::shot;
    team.kills += e.kind == msg::CombatEventKind::kill;
  }
}

MatchResult Match::result() const {
  MatchResult r = r_;
  r.outcome = w_.outcome;
  r.ticks = w_.tick;
  r.world_hash = sim::world_hash(w_);
  for (auto [team, out] : {std::pair{msg::Team::red, &r.red}, std::pair{msg::Team::blue, &r.blue}}) {
    out->alive = w_.alive(team);
    for (const auto& v : w_.vehicles)
      if (v.alive && v.team == team) out->missiles += v.missiles;
    int n = 0;
    for (const auto& a : agents_) {
      if (a.core().team() != team) continue;
      add(out->mean, a.core().figures());
      ++n;
    }
    out->agents = n;
    if (n == 0) continue;
    double alive = out->mean.alive_s;
    for (int i = 0; i < kStates; ++i)
      out->occupancy[static_cast<std::size_t>(i)] = alive > 0 ? out->mean.time_in_state_s[static_cast<std::size_t>(i)] / alive : 0;
    out->mean.alive_s /= n;
    out->mean.switches_per_min /= n;
    out->mean.deadlock_fraction /= n;
    out->mean.overridden_fraction /= n;
    out->mean.stalled_fraction /= n;
  }
  return r;
}

MatchResult play_match(const sim::Scenario& s, const MatchOptions& o) {
  Match m(s, o);
  std::vector<std::optional<Matrix>> served;
  while (!m.finished()) {
    m.sense();
    // The network's turn: each team's deciding agents, batched, before they decide.
    for (auto [team, server] : {std::pair{msg::Team::red, o.red_server}, std::pair{msg::Team::blue, o.blue_server}}) {
      if (!server) continue;
      const auto& asks = m.asks(team);
      if (asks.empty()) continue;
      served.assign(asks.size(), std::nullopt);
      server->serve(asks, served);
      m.serve(team, served);
    }
    m.finish();
  }
  return m.result();
}

}  // namespace swarm::agent
