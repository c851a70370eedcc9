#include "swarm/cc/evaluate.hpp"

#include <cmath>

namespace swarm::cc {

int EvalRow::wins() const {
  int n = 0;
  for (const auto& g : games) n += g.outcome == msg::MatchOutcome::red_win;
  return n;
}
int EvalRow::draws() const {
  int n = 0;
  for (const auto& g : games) n += g.outcome == msg::MatchOutcome::draw;
  return n;
}
int EvalRow::losses() const {
  int n = 0;
  for (const auto& g : games) n += g.outcome == msg::MatchOutcome::blue_win;
  return n;
}
double EvalRow::mean(double GameFigures::*field) const {
  if (games.empty()) return 0;
  double s = 0;
  for (const auto& g : games) s += g.*field;
  return s / static_cast<double>(games.size());
}

EvalRow evaluate(const sim::Scenario& base, agent::DeciderKind red, const EvalSetup& setup, int team_size, int games,
                 std::uint64_t first_seed) {
  auto s = base;
  s.red.count = s.blue.count = team_size;
  EvalRow row;
  row.decider = std::string(agent::to_string(red));
  row.team_size = team_size;
  agent::MatchOptions o;
  o.red.decider = red;
  o.red.decision_period_s = setup.decision_period_s;
  if (red == agent::DeciderKind::pfsm_rl) o.red.decider_config.policy = setup.linear;
  o.blue.decider = setup.enemy;
  o.blue.decision_period_s = setup.decision_period_s;
  const bool served = red == agent::DeciderKind::pfsm_drl && setup.network;
  for (int g = 0; g < games; ++g) {
    o.seed = first_seed + static_cast<std::uint64_t>(g);
    RolloutServer server(msg::Team::red, setup.reward, served ? setup.network : nullptr, false, o.seed);
    o.red_server = &server;
    auto r = agent::play_match(s, o);
    GameFigures f;
    f.seed = o.seed;
    f.outcome = r.outcome;
    f.ticks = r.ticks;
    f.reward = server.mean_reward();
    f.shots = r.red.shots;
    f.shots_d = r.red.shots;
    f.red_alive = r.red.alive;
    f.blue_alive = r.blue.alive;
    f.switches_per_min = r.red.mean.switches_per_min;
    f.oscillations = static_cast<double>(r.red.mean.oscillations) / team_size;
    f.deadlock = r.red.mean.deadlock_fraction;
    f.cooperate = r.red.occupancy[static_cast<std::size_t>(agent::index(agent::State::cooperate))];
    f.support = r.red.occupancy[static_cast<std::size_t>(agent::index(agent::State::support))];
    row.games.push_back(f);
  }
  return row;
}

}  // namespace swarm::cc
