#include "swarm/agent/agent.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::agent {

AgentCore::AgentCore(std::uint16_t id, msg::Team team, int rank, int team_size, AgentConfig config)
    : id_(id), team_(team), rank_(rank), team_size_(team_size), config_(std::move(config)),
      decider_(make_decider(config_.decider, config_.decider_config)) {}

AgentOutput AgentCore::tick(const sim::Scenario& s, const Perception& p, double time_s) {
  AgentOutput out;
  auto c = conditions(s, p);
  if (time_s + 1e-9 >= next_decision_s_) {
    state_ = decider_->decide(s, c, state_);
    next_decision_s_ = time_s + config_.decision_period_s;
    out.decided = true;
    metrics_.add(time_s, state_, sim::norm(p.v), c.visible_enemies > 0, stateless_rule(c));
  }
  out.state = state_;
  memory_.map.spread(s, p, time_s);
  for (const auto& t : p.teammates) memory_.map.see(s, t.p);  // this agent is among them
  for (const auto& o : p.seen)
    if (o.team != team_) memory_.map.sighted(s, o.p);
  for (const auto& o : p.known) memory_.map.sighted(s, o.p);
  auto a = act(s, state_, p, c, memory_);
  out.help = a.ask_for_help;
  // One missile per target per decision: a refused or missed shot is not repeated every tick.
  if (a.fire_at && (out.decided || last_fired_at_ != a.fire_at)) {
    out.fire_at = a.fire_at;
    last_fired_at_ = a.fire_at;
  }
  std::vector<Neighbour> near;
  for (const auto& o : p.seen) near.push_back({o.p, o.v});
  for (const auto& t : p.teammates)
    if (t.id != id_ && sim::norm(t.p - p.p) <= s.detection_radius_m) near.push_back({t.p, t.v});
  DwaInput in;
  in.p = p.p;
  in.v = p.v;
  in.goal = a.goal;
  in.neighbours = near;
  in.face = a.face;
  in.yaw_rad = p.yaw_rad;
  auto cmd = dwa(s, config_.dwa, in).command;
  // Rounded to float as a VelocityCommand carries it (through volatile: GCC 12 at -O2
  // folds a plain cast away), so the in-process runner moves exactly as over DDS.
  volatile float vx = static_cast<float>(cmd.vx_mps), vy = static_cast<float>(cmd.vy_mps);
  out.command = {vx, vy};
  return out;
}

std::vector<Contact> contacts(const msg::Detections& d) {
  std::vector<Contact> v;
  v.reserve(d.seen.size());
  for (const auto& x : d.seen)
    v.push_back({x.vehicle_id, x.team, {x.motion.x_m, x.motion.y_m}, {x.motion.vx_mps, x.motion.vy_mps}});
  return v;
}

Perception perceive(const msg::VehiclePose& own, int missiles, const msg::Detections* detections,
                    const std::vector<TeammateReport>& teammates) {
  Perception p;
  p.id = own.vehicle_id;
  p.team = own.team;
  p.p = {own.motion.x_m, own.motion.y_m};
  p.v = {own.motion.vx_mps, own.motion.vy_mps};
  p.yaw_rad = own.yaw_rad;
  p.missiles = missiles;
  if (detections) p.seen = contacts(*detections);
  p.teammates.push_back({p.id, p.team, p.p, p.v});
  for (const auto& t : teammates) {
    if (t.id == p.id) continue;
    sim::Vec2 where{t.motion.x_m, t.motion.y_m};
    p.teammates.push_back({t.id, p.team, where, {t.motion.vx_mps, t.motion.vy_mps}});
    if (t.state == State::cooperate) p.help.push_back({t.id, t.threat, where});
  }
  // Enemies seen by a teammate and not by me, once each (the first teammate by id tells).
  for (const auto& t : teammates) {
    if (t.id == p.id) continue;
    for (const auto& e : t.enemies) {
      auto same = [&](const Contact& c) { return c.id == e.vehicle_id; };
      if (std::any_of(p.seen.begin(), p.seen.end(), same) || std::any_of(p.known.begin(), p.known.end(), same)) continue;
      p.known.push_back({e.vehicle_id, p.team == msg::Team::red ? msg::Team::blue : msg::Team::red,
                         {e.motion.x_m, e.motion.y_m}, {e.motion.vx_mps, e.motion.vy_mps}});
    }
  }
  return p;
}

}  // namespace swarm::agent
