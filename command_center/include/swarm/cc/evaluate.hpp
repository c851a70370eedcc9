// `swarm eval`'s core: games of the player under test against the enemy in process, on the
// seeds first_seed, first_seed + 1, ...; with Sides::both (the default) the tested player is
// red in even games and blue in odd ones. Every figure of a game is taken from the side the
// tested player played; its outcome is kept as the referee gave it and as the tested
// player's win, draw or loss.
#pragma once

#include <string_view>

#include "swarm/agent/stats.hpp"
#include "swarm/cc/player.hpp"

namespace swarm::cc {

enum class Sides { red, blue, both };
Sides parse_sides(std::string_view s);  // "red", "blue", "both"; throws swarm::Error
std::string_view to_string(Sides s);
// The side the tested player takes in game `g` (0-based) of a cell.
msg::Team side_of_game(Sides s, int g);
std::string_view side_name(msg::Team t);  // "red", "blue"

struct EvalSetup {
  Player enemy;  // the other side's player (the FSM by default)
  Sides sides = Sides::both;
  double decision_period_s = 0.2;
  RewardConfig reward;
};

enum class Result { win, draw, loss };  // for the tested player
std::string_view to_string(Result r);
Result result_for(msg::MatchOutcome outcome, msg::Team side);

struct GameFigures {
  std::uint64_t seed = 0;
  msg::Team side = msg::Team::red;                     // the tested player's
  msg::MatchOutcome outcome = msg::MatchOutcome::none;  // as the referee gave it
  Result result = Result::draw;                         // the tested player's
  std::uint32_t ticks = 0;
  double reward = 0;  // the tested side's mean per agent
  int shots = 0, red_alive = 0, blue_alive = 0;
  double shots_d = 0;  // shots, as a number to average
  double switches_per_min = 0, oscillations = 0, deadlock = 0;  // per agent of the tested side
  double overridden = 0;  // the share of alive time holding a state the rules would leave (agent/metrics.hpp)
  double cooperate = 0, support = 0;  // the tested side's occupancy of the states
};

// The figures of one game from the tested side's team result.
GameFigures figures_of(const agent::MatchResult& r, msg::Team side, std::uint64_t seed, double reward);

struct EvalRow {
  std::string decider;  // the tested player's label
  int team_size = 0;
  std::vector<GameFigures> games;
  int wins() const;
  int draws() const;
  int losses() const;
  int wins_as(msg::Team side) const;
  int games_as(msg::Team side) const;
  double mean(double GameFigures::*field) const;
};

EvalRow evaluate(const sim::Scenario& base, const Player& tested, const EvalSetup& setup, int team_size, int games,
                 std::uint64_t first_seed);

// Two players' rows of the same games (same seeds and sides, in order) as a paired table;
// throws swarm::Error when the games do not pair.
agent::PairedCounts paired_counts(const EvalRow& a, const EvalRow& b);

}  // namespace swarm::cc
