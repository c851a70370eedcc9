#include "swarm/sim/script.hpp"

#include <cmath>
#include <numbers>

namespace swarm::sim {

Command wander_command(const Scenario& s, std::uint16_t id, std::uint32_t tick, std::uint64_t seed) {
  Rng r(seed * 1000003u + id);
  double heading = r.uniform(0, 2 * std::numbers::pi);
  double turn = r.uniform(-0.05, 0.05);
  double a = heading + turn * tick;
  double speed = 0.8 * s.max_speed_mps;
  // Rounded to float, as a VelocityCommand carries it: over DDS or in process, the same
  // input. Through volatile: GCC 12 at -O2 folds a plain float cast of this expression away.
  volatile float vx = static_cast<float>(speed * std::cos(a));
  volatile float vy = static_cast<float>(speed * std::sin(a));
  return {vx, vy};
}

std::optional<std::uint16_t> wander_fire(const Scenario& s, std::uint16_t id, std::uint32_t tick, std::uint64_t seed) {
  constexpr std::uint32_t kEvery = 20;
  if ((tick + id + seed) % kEvery != 0) return std::nullopt;
  bool red = id <= s.red.count;
  int enemies = red ? s.blue.count : s.red.count;
  int first = red ? s.red.count + 1 : 1;
  return static_cast<std::uint16_t>(first + (id * 7u + tick / kEvery) % static_cast<std::uint32_t>(enemies));
}

void chase(const Scenario& s, const WorldState& w, std::vector<Command>& commands, std::vector<FireRequest>& fires) {
  commands.assign(w.vehicles.size(), {});
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    const auto& me = w.vehicles[i];
    if (!me.alive) continue;
    const Vehicle* best = nullptr;
    for (const auto& o : w.vehicles)
      if (o.alive && o.team != me.team && (!best || norm2(o.p - me.p) < norm2(best->p - me.p))) best = &o;
    if (!best) continue;
    Vec2 d = best->p - me.p;
    double n = norm(d);
    if (n > 1e-9) commands[i] = {d.x / n * s.max_speed_mps, d.y / n * s.max_speed_mps};
    if (shot_rejection(s, w, me.id, best->id).empty()) fires.push_back({me.id, best->id});
  }
}

}  // namespace swarm::sim
