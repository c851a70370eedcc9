#include "swarm/cc/evaluate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "swarm/core/error.hpp"

namespace swarm::cc {

Sides parse_sides(std::string_view s) {
  if (s == "red") return Sides::red;
  if (s == "blue") return Sides::blue;
  if (s == "both") return Sides::both;
  throw Error(fmt::format("'{}': expected red, blue or both", s));
}

std::string_view to_string(Sides s) {
  switch (s) {
    case Sides::red: return "red";
    case Sides::blue: return "blue";
    case Sides::both: break;
  }
  return "both";
}

msg::Team side_of_game(Sides s, int g) {
  if (s == Sides::both) return g % 2 == 0 ? msg::Team::red : msg::Team::blue;
  return s == Sides::red ? msg::Team::red : msg::Team::blue;
}

std::string_view side_name(msg::Team t) { return t == msg::Team::red ? "red" : "blue"; }

std::string_view to_string(Result r) {
  switch (r) {
    case Result::win: return "win";
    case Result::loss: return "loss";
    case Result::draw: break;
  }
  return "draw";
}

Result result_for(msg::MatchOutcome outcome, msg::Team side) {
  if (outcome == msg::MatchOutcome::red_win) return side == msg::Team::red ? Result::win : Result::loss;
  if (outcome == msg::MatchOutcome::blue_win) return side == msg::Team::blue ? Result::win : Result::loss;
  return Result::draw;
}

namespace {
template <class Which>
int count(const std::vector<GameFigures>& games, Which which) {
  return static_cast<int>(std::count_if(games.begin(), games.end(), which));
}
}  // namespace

int EvalRow::wins() const { return count(games, [](const GameFigures& g) { return g.result == Result::win; }); }
int EvalRow::draws() const { return count(games, [](const GameFigures& g) { return g.result == Result::draw; }); }
int EvalRow::losses() const { return count(games, [](const GameFigures& g) { return g.result == Result::loss; }); }
int EvalRow::wins_as(msg::Team side) const {
  return count(games, [&](const GameFigures& g) { return g.side == side && g.result == Result::win; });
}
int EvalRow::games_as(msg::Team side) const {
  return count(games, [&](const GameFigures& g) { return g.side == side; });
}
double EvalRow::mean(double GameFigures::*field) const {
  if (games.empty()) return 0;
  double s = 0;
  for (const auto& g : games) s += g.*field;
  return s / static_cast<double>(games.size());
}

GameFigures figures_of(const agent::MatchResult& r, msg::Team side, std::uint64_t seed, double reward) {
  const auto& team = side == msg::Team::red ? r.red : r.blue;
  GameFigures f;
  f.seed = seed;
  f.side = side;
  f.outcome = r.outcome;
  f.result = result_for(r.outcome, side);
  f.ticks = r.ticks;
  f.reward = reward;
  f.shots = team.shots;
  f.shots_d = team.shots;
  f.red_alive = r.red.alive;
  f.blue_alive = r.blue.alive;
  f.switches_per_min = team.mean.switches_per_min;
  f.oscillations = team.oscillations_per_agent();
  f.deadlock = team.mean.deadlock_fraction;
  f.overridden = team.mean.overridden_fraction;
  f.cooperate = team.occupancy[static_cast<std::size_t>(agent::index(agent::State::cooperate))];
  f.support = team.occupancy[static_cast<std::size_t>(agent::index(agent::State::support))];
  return f;
}

EvalRow evaluate(const sim::Scenario& base, const Player& tested, const EvalSetup& setup, int team_size, int games,
                 std::uint64_t first_seed) {
  auto s = base;
  s.red.count = s.blue.count = team_size;
  EvalRow row;
  row.decider = tested.label;
  row.team_size = team_size;
  GameOptions o;
  o.decision_period_s = setup.decision_period_s;
  o.reward = setup.reward;
  for (int g = 0; g < games; ++g) {
    o.seed = first_seed + static_cast<std::uint64_t>(g);
    const auto side = side_of_game(setup.sides, g);
    const bool red = side == msg::Team::red;
    auto game = play_game(s, red ? tested : setup.enemy, red ? setup.enemy : tested, o);
    row.games.push_back(figures_of(game.result, side, o.seed, red ? game.red_reward : game.blue_reward));
  }
  return row;
}

agent::PairedCounts paired_counts(const EvalRow& a, const EvalRow& b) {
  if (a.games.size() != b.games.size())
    throw Error(fmt::format("paired comparison: {} has {} games, {} has {}", a.decider, a.games.size(), b.decider,
                            b.games.size()));
  agent::PairedCounts t;
  for (std::size_t i = 0; i < a.games.size(); ++i) {
    const auto &x = a.games[i], &y = b.games[i];
    if (x.seed != y.seed || x.side != y.side)
      throw Error(fmt::format("paired comparison: game {} is seed {} as {} for {} but seed {} as {} for {}", i + 1, x.seed,
                              side_name(x.side), a.decider, y.seed, side_name(y.side), b.decider));
    const bool wa = x.result == Result::win, wb = y.result == Result::win;
    (wa ? (wb ? t.both : t.only_a) : (wb ? t.only_b : t.neither))++;
  }
  return t;
}

}  // namespace swarm::cc
