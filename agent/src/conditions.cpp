#include "swarm/agent/conditions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarm/sim/geometry.hpp"

namespace swarm::agent {

bool in_sector(const sim::Scenario& s, sim::Vec2 from, double yaw_rad, sim::Vec2 to, double margin_rad) {
  sim::Vec2 d = to - from;
  if (sim::norm(d) > s.attack_radius_m) return false;
  double off = std::abs(sim::angle_diff(std::atan2(d.y, d.x), yaw_rad));
  return off < s.attack_sector_deg * std::numbers::pi / 360 - margin_rad;
}

Conditions conditions(const sim::Scenario& s, const Perception& p) {
  Conditions c;
  c.missiles = p.missiles;
  double best_shot = INFINITY, best_threat = INFINITY;
  for (const auto& o : p.seen) {
    double d = sim::norm(o.p - p.p);
    if (o.team == p.team) {
      ++c.allies_near;
      continue;
    }
    ++c.visible_enemies;
    if (d < c.nearest_enemy_m) {
      c.nearest_enemy_m = d;
      c.nearest_enemy = o.id;
    }
    if (p.missiles > 0 && in_sector(s, p.p, p.yaw_rad, o.p) && d < best_shot) {
      best_shot = d;
      c.shot_ready = true;
      c.shot_target = o.id;
    }
    // An enemy threatens me if I am inside its sector; a stopped one may turn: within range.
    bool threat = sim::norm(o.v) > 0.05 ? in_sector(s, o.p, std::atan2(o.v.y, o.v.x), p.p, 0.0)
                                        : d <= s.attack_radius_m;
    if (threat) {
      ++c.threats;
      if (d < best_threat) {
        best_threat = d;
        c.main_threat = o.id;
      }
    }
  }
  c.outnumbered = c.visible_enemies > c.allies_near + 1;
  // Answer the nearest open request, unless a teammate is closer to it than I am.
  double best_help = INFINITY;
  for (const auto& h : p.help) {
    if (h.sender == p.id) continue;
    double mine = sim::norm(h.where - p.p);
    bool someone_closer = false;
    for (const auto& t : p.teammates)
      if (t.id != p.id && t.id != h.sender && sim::norm(h.where - t.p) < mine - 1e-9) someone_closer = true;
    if (!someone_closer && mine < best_help) {
      best_help = mine;
      c.help_requested = true;
      c.help_from = h.sender;
      c.help_threat = h.threat;
      c.help_at = h.where;
    }
  }
  return c;
}

std::array<float, kFeatures> features(const sim::Scenario& s, const Conditions& c) {
  auto f = [](double x) { return static_cast<float>(x); };
  double near = std::isfinite(c.nearest_enemy_m) ? c.nearest_enemy_m / s.detection_radius_m : 1.5;
  return {f(std::min(c.visible_enemies, 5) / 5.0),
          f(std::min(near, 1.5)),
          f(c.shot_ready),
          f(std::min(c.threats, 3) / 3.0),
          f(s.missiles > 0 ? static_cast<double>(c.missiles) / s.missiles : 0.0),
          f(std::min(c.allies_near, 5) / 5.0),
          f(c.outnumbered),
          f(c.help_requested)};
}

}  // namespace swarm::agent
