// The world of one match and its step function. Pure: the scenario, the commands and the
// random generator are arguments; no clock, no files, no threads, no DDS. The same core
// is stepped by the sim bridge node, by `swarm sim` and by the in-process trainer.
// Vehicle ids are 1..N (red first, then blue) and vehicles[i] has id i + 1.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "swarm/msg/sensing.hpp"
#include "swarm/msg/world.hpp"
#include "swarm/sim/command.hpp"
#include "swarm/sim/rng.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::sim {

struct Vehicle {
  std::uint16_t id = 0;
  msg::Team team = msg::Team::red;
  Vec2 p;            // position, m
  Vec2 v;            // velocity, m/s
  double yaw_rad = 0;  // heading: the direction of the velocity (kept when stopped)
  bool alive = true;
  int missiles = 0;
};

struct Missile {
  std::uint16_t shooter = 0, target = 0;
  Vec2 p;
  double flight_s = 0;
};

struct WorldState {
  std::uint32_t tick = 0;
  double time_s = 0;
  std::vector<Vehicle> vehicles;
  std::vector<Missile> missiles;
  msg::MatchOutcome outcome = msg::MatchOutcome::none;
  std::uint64_t red_key = 0, blue_key = 0;  // each team's hit rolls derive from its key

  bool finished() const { return outcome != msg::MatchOutcome::none; }
  int alive(msg::Team t) const;
  Vehicle* find(std::uint16_t id);
  const Vehicle* find(std::uint16_t id) const;
};

// A match's randomness: each team's start positions and the hit rolls of its shots come from
// its own stream, so nothing random is shared by the two teams or ordered by their colours.
// A mirror image of a match (Scenario::mirrored, the colours swapped) gives each team its
// own stream back: `swapped()`.
struct MatchSeeds {
  std::uint64_t red = 0, blue = 0;
  static MatchSeeds of(std::uint64_t match_seed);
  MatchSeeds swapped() const { return {blue, red}; }
};

// Places the teams at random, without overlap, in their start regions (a team's k-th vehicle
// in region k mod the number of regions), each vehicle with its region's heading or else
// facing the centre of the other team's regions. A vehicle is placed at an offset drawn from its
// stream, from the corner of its region nearest its own side of the arena (in its
// sim::TeamFrame), so the same stream in the mirrored region gives the mirror image. The
// step itself draws nothing: hit rolls hash the shooter's team key, the step and the
// vehicles' places in their teams. Throws swarm::Error when a vehicle finds no room (which
// validate()'s checks leave out).
WorldState initial_world(const Scenario& s, const MatchSeeds& seeds);
// The same from a generator (two draws: the teams' seeds).
WorldState initial_world(const Scenario& s, Rng& rng);

// Advances the world by one time step: shots (judged on the state before the step),
// motion with collisions (every vehicle against the positions before the step), missile
// flight, then the referee. Nothing depends on the vehicles' order or colour. `commands` has one entry per
// vehicle (by index; dead vehicles' entries are ignored). Appends what happened to
// `events` (match_id left 0). Does nothing once the match is finished.
void step(const Scenario& s, WorldState& w, std::span<const Command> commands,
          std::span<const FireRequest> fires, std::vector<msg::CombatEvent>& events);

// Why `shooter` may not fire at `target` now ("" if it may): the referee's rule.
std::string shot_rejection(const Scenario& s, const WorldState& w, std::uint16_t shooter,
                           std::uint16_t target);

// What vehicle `observer` sees: every live vehicle within r_d with a clear line of sight.
msg::Detections detect(const Scenario& s, const WorldState& w, std::uint16_t observer);

// What every vehicle sees (index i: vehicle i + 1; empty for the destroyed). Uses a spatial
// grid, so the cost grows with the number of neighbours, not with N squared.
std::vector<msg::Detections> detect_all(const Scenario& s, const WorldState& w);

// The mocap pose of a vehicle as the bridge publishes it (floats, stamp = sim time).
msg::VehiclePose pose_of(const Vehicle& v, double time_s);

// True if nothing blocks the segment a-b.
bool line_of_sight(const Scenario& s, Vec2 a, Vec2 b);

// A 64-bit hash of the whole world state: equal hashes, equal worlds (bit for bit).
std::uint64_t world_hash(const WorldState& w);

}  // namespace swarm::sim
