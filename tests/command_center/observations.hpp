// Made-up observations for the command center's tests: random windows for an agent with
// `mates` teammates and `enemies` enemies, a valid P^t, a random current state.
#pragma once

#include <random>

#include "swarm/agent/decider.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::test {

inline msg::ObservationStep random_step(std::mt19937_64& rng, float t) {
  std::uniform_real_distribution<float> x(0, 22), y(0, 15), v(-1.5f, 1.5f);
  std::uniform_int_distribution<int> s(0, 4);
  return {{x(rng), y(rng), v(rng), v(rng)}, static_cast<msg::PfsmState>(s(rng)), t};
}

inline msg::Observation random_observation(std::mt19937_64& rng, int mates, int enemies, std::uint16_t id = 1) {
  msg::Observation o;
  o.vehicle_id = id;
  std::uniform_int_distribution<int> len(1, 16), state(0, 4);
  std::uniform_real_distribution<float> u(0, 1);
  auto window = [&](int n) {
    std::vector<msg::ObservationStep> w;
    for (int k = 0; k < n; ++k) w.push_back(random_step(rng, 0.1f * static_cast<float>(k)));
    return w;
  };
  o.own_window = window(16);
  for (int i = 0; i < mates; ++i) o.teammates.push_back({static_cast<std::uint16_t>(10 + i), window(len(rng))});
  for (int i = 0; i < enemies; ++i) o.enemies.push_back({static_cast<std::uint16_t>(40 + i), window(len(rng))});
  o.state = static_cast<msg::PfsmState>(state(rng));
  o.missiles_left = 2;
  agent::Conditions c;
  c.visible_enemies = enemies;
  c.threats = static_cast<int>(u(rng) * 2);
  c.missiles = 2;
  c.help_requested = u(rng) < 0.3f;
  auto p = agent::rule_template(c);
  std::copy(p.begin(), p.end(), o.template_p.begin());
  for (auto& f : o.conditions) f = u(rng);
  return o;
}

}  // namespace swarm::test
