#include "swarm/sim/world.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

#include <fmt/format.h>

namespace swarm::sim {

int WorldState::alive(msg::Team t) const {
  int n = 0;
  for (const auto& v : vehicles) n += v.alive && v.team == t;
  return n;
}
Vehicle* WorldState::find(std::uint16_t id) {
  return id >= 1 && id <= vehicles.size() ? &vehicles[id - 1u] : nullptr;
}
const Vehicle* WorldState::find(std::uint16_t id) const {
  return id >= 1 && id <= vehicles.size() ? &vehicles[id - 1u] : nullptr;
}

namespace {

// A uniform grid over the arena holding the live vehicles: neighbour queries cost
// O(neighbours) instead of O(N), and a move updates one cell, not the whole grid.
class Grid {
 public:
  Grid(const Scenario& s, double cell_m)
      : cell_(cell_m), nx_(std::max(1, static_cast<int>(std::ceil(s.width_m / cell_m)))),
        ny_(std::max(1, static_cast<int>(std::ceil(s.height_m / cell_m)))),
        cells_(static_cast<std::size_t>(nx_ * ny_)) {}

  void build(const WorldState& w) {
    for (auto& c : cells_) c.clear();
    cell_of_.assign(w.vehicles.size(), -1);
    for (std::size_t i = 0; i < w.vehicles.size(); ++i)
      if (w.vehicles[i].alive) insert(i, cell(w.vehicles[i].p));
  }
  // Calls f(index) for every vehicle in the cells within `radius` of p (a superset).
  template <class F>
  void near(Vec2 p, double radius, F&& f) const {
    int x0 = clampx(static_cast<int>(std::floor((p.x - radius) / cell_)));
    int x1 = clampx(static_cast<int>(std::floor((p.x + radius) / cell_)));
    int y0 = clampy(static_cast<int>(std::floor((p.y - radius) / cell_)));
    int y1 = clampy(static_cast<int>(std::floor((p.y + radius) / cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int i : cells_[static_cast<std::size_t>(y * nx_ + x)]) f(i);
  }
  void moved(const WorldState& w, std::size_t i) {
    int c = cell(w.vehicles[i].p);
    if (c == cell_of_[i]) return;
    if (cell_of_[i] >= 0) std::erase(cells_[static_cast<std::size_t>(cell_of_[i])], static_cast<int>(i));
    insert(i, c);
  }

 private:
  void insert(std::size_t i, int c) {
    cell_of_[i] = c;
    cells_[static_cast<std::size_t>(c)].push_back(static_cast<int>(i));
  }
  int cell(Vec2 p) const {
    return clampy(static_cast<int>(p.y / cell_)) * nx_ + clampx(static_cast<int>(p.x / cell_));
  }
  int clampx(int x) const { return std::clamp(x, 0, nx_ - 1); }
  int clampy(int y) const { return std::clamp(y, 0, ny_ - 1); }
  double cell_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;
  std::vector<int> cell_of_;
};

bool obstacle_at(const Scenario& s, Vec2 c, double r) {
  for (const auto& o : s.obstacles)
    if (o.overlaps_disc(c, r)) return true;
  return false;
}

// Is position c free for vehicle i: in the arena, off every obstacle, apart from others.
bool free_at(const Scenario& s, const WorldState& w, const Grid& g, std::size_t i, Vec2 c) {
  double r = s.vehicle_radius_m;
  if (c.x < r || c.y < r || c.x > s.width_m - r || c.y > s.height_m - r) return false;
  if (obstacle_at(s, c, r)) return false;
  bool clear = true;
  g.near(c, 2 * r, [&](int j) {
    if (static_cast<std::size_t>(j) != i && w.vehicles[static_cast<std::size_t>(j)].alive &&
        norm2(w.vehicles[static_cast<std::size_t>(j)].p - c) < 4 * r * r)
      clear = false;
  });
  return clear;
}

void move(const Scenario& s, WorldState& w, std::span<const Command> commands, Grid& g) {
  const double dt = s.dt_s, vmax = s.max_speed_mps, dvmax = s.max_accel_mps2 * dt;
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    auto& veh = w.vehicles[i];
    if (!veh.alive) continue;
    Command c = i < commands.size() ? commands[i] : Command{};
    Vec2 want{std::isfinite(c.vx_mps) ? c.vx_mps : 0.0, std::isfinite(c.vy_mps) ? c.vy_mps : 0.0};
    double ws = norm(want);
    if (ws > vmax) want = want * (vmax / ws);
    Vec2 dv = want - veh.v;
    double dvn = norm(dv);
    if (dvn > dvmax) dv = dv * (dvmax / dvn);
    Vec2 v = veh.v + dv;
    double vs = norm(v);
    if (vs > vmax) v = v * (vmax / vs);
    // Move in substeps no longer than half a radius, so nothing is ever jumped over;
    // a blocked substep slides along the blocking axis or stops.
    Vec2 disp = v * dt;
    int k = std::max(1, static_cast<int>(std::ceil(norm(disp) / (0.5 * s.vehicle_radius_m))));
    Vec2 d = disp * (1.0 / k), pos = veh.p;
    for (int n = 0; n < k; ++n) {
      Vec2 cand = pos + d;
      if (free_at(s, w, g, i, cand)) {
        pos = cand;
      } else if (d.x != 0 && free_at(s, w, g, i, {pos.x + d.x, pos.y})) {
        pos.x += d.x;
        d.y = 0;
      } else if (d.y != 0 && free_at(s, w, g, i, {pos.x, pos.y + d.y})) {
        pos.y += d.y;
        d.x = 0;
      } else {
        break;
      }
    }
    veh.v = (pos - veh.p) * (1.0 / dt);
    veh.p = pos;
    if (norm2(veh.v) > 1e-12) veh.yaw_rad = std::atan2(veh.v.y, veh.v.x);
    g.moved(w, i);
  }
}

msg::CombatEvent event(msg::CombatEventKind kind, const WorldState& w, std::uint16_t shooter,
                       std::uint16_t target, std::string reason) {
  msg::CombatEvent e;
  e.tick = w.tick;
  e.kind = kind;
  e.shooter_id = shooter;
  e.target_id = target;
  e.reason = std::move(reason);
  if (e.reason.size() > 64) e.reason.resize(64);
  return e;
}

// Rolls the hit; on a hit the target is marked destroyed (the caller decides when it dies).
bool roll_hit(const Scenario& s, const WorldState& w, Rng& rng, std::uint16_t shooter, std::uint16_t target,
              std::vector<msg::CombatEvent>& events) {
  if (rng.uniform() < s.hit_probability) {
    events.push_back(event(msg::CombatEventKind::hit, w, shooter, target, "hit"));
    return true;
  }
  events.push_back(event(msg::CombatEventKind::miss, w, shooter, target, "missed (hit probability)"));
  return false;
}

void destroy(WorldState& w, std::uint16_t shooter, std::uint16_t target, std::vector<msg::CombatEvent>& events) {
  auto* t = w.find(target);
  if (!t->alive) return;  // two hits in one step: one kill
  t->alive = false;
  t->v = {};
  events.push_back(event(msg::CombatEventKind::kill, w, shooter, target, "destroyed by a missile"));
}

void hit_or_miss(const Scenario& s, WorldState& w, Rng& rng, std::uint16_t shooter, std::uint16_t target,
                 std::vector<msg::CombatEvent>& events) {
  if (roll_hit(s, w, rng, shooter, target, events)) destroy(w, shooter, target, events);
}

void fly_missiles(const Scenario& s, WorldState& w, Rng& rng, std::vector<msg::CombatEvent>& events) {
  std::vector<Missile> still;
  for (auto m : w.missiles) {
    auto* t = w.find(m.target);
    if (!t->alive) {
      events.push_back(event(msg::CombatEventKind::miss, w, m.shooter, m.target, "target already destroyed"));
      continue;
    }
    Vec2 to = t->p - m.p;
    double dist = norm(to), stepd = s.missile_speed_mps * s.dt_s;
    Vec2 next = dist <= stepd ? t->p : m.p + to * (stepd / dist);
    if (!line_of_sight(s, m.p, next)) {
      events.push_back(event(msg::CombatEventKind::miss, w, m.shooter, m.target, "missile hit an obstacle"));
      continue;
    }
    m.p = next;
    m.flight_s += s.dt_s;
    if (norm(t->p - m.p) <= s.vehicle_radius_m) {
      hit_or_miss(s, w, rng, m.shooter, m.target, events);
    } else if (m.flight_s >= s.missile_max_flight_s) {
      events.push_back(event(msg::CombatEventKind::miss, w, m.shooter, m.target, "missile out of fuel"));
    } else {
      still.push_back(m);
    }
  }
  w.missiles = std::move(still);
}

void referee(const Scenario& s, WorldState& w) {
  int red = w.alive(msg::Team::red), blue = w.alive(msg::Team::blue);
  if (red == 0 && blue == 0) w.outcome = msg::MatchOutcome::draw;
  else if (blue == 0) w.outcome = msg::MatchOutcome::red_win;
  else if (red == 0) w.outcome = msg::MatchOutcome::blue_win;
  else if (w.tick >= static_cast<std::uint32_t>(s.max_steps)) w.outcome = msg::MatchOutcome::draw;
}

}  // namespace

WorldState initial_world(const Scenario& s, Rng& rng) {
  WorldState w;
  Grid g(s, std::max(s.detection_radius_m, 4 * s.vehicle_radius_m));
  std::uint16_t id = 1;
  for (auto [team, spec] : {std::pair{msg::Team::red, &s.red}, std::pair{msg::Team::blue, &s.blue}}) {
    for (int n = 0; n < spec->count; ++n) {
      Vehicle v;
      v.id = id++;
      v.team = team;
      v.missiles = s.missiles;
      v.yaw_rad = team == msg::Team::red ? 0 : std::numbers::pi;  // facing the other side
      w.vehicles.push_back(v);
      g.build(w);
      auto i = w.vehicles.size() - 1;
      bool placed = false;
      for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
        Vec2 p{rng.uniform(spec->start.min.x, spec->start.max.x), rng.uniform(spec->start.min.y, spec->start.max.y)};
        w.vehicles[i].alive = false;  // not yet in the way of itself
        g.build(w);
        if (free_at(s, w, g, i, p)) {
          w.vehicles[i].p = p;
          placed = true;
        }
        w.vehicles[i].alive = true;
      }
      if (!placed) std::abort();  // validate() guarantees room; a broken invariant
    }
  }
  return w;
}

bool line_of_sight(const Scenario& s, Vec2 a, Vec2 b) {
  for (const auto& o : s.obstacles)
    if (o.blocks_segment(a, b)) return false;
  return true;
}

std::string shot_rejection(const Scenario& s, const WorldState& w, std::uint16_t shooter, std::uint16_t target) {
  const auto* a = w.find(shooter);
  const auto* b = w.find(target);
  if (!a) return fmt::format("unknown shooter {}", shooter);
  if (!a->alive) return "shooter is destroyed";
  if (!b) return fmt::format("unknown target {}", target);
  if (!b->alive) return "target is already destroyed";
  if (a->team == b->team) return "target is a teammate";
  if (a->missiles <= 0) return "no missiles left";
  double d = norm(b->p - a->p);
  if (d > s.attack_radius_m) return fmt::format("out of range ({:.2f} m > {:.2f} m)", d, s.attack_radius_m);
  double off = std::abs(angle_diff(std::atan2(b->p.y - a->p.y, b->p.x - a->p.x), a->yaw_rad));
  // The sector is open: a target exactly on its edge is outside.
  if (off >= s.attack_sector_deg * std::numbers::pi / 360 - 1e-9)
    return fmt::format("out of sector ({:.1f} deg off heading)", off * 180 / std::numbers::pi);
  if (!line_of_sight(s, a->p, b->p)) return "no line of sight";
  return {};
}

void step(const Scenario& s, WorldState& w, std::span<const Command> commands, std::span<const FireRequest> fires,
          Rng& rng, std::vector<msg::CombatEvent>& events) {
  if (w.finished()) return;
  // Shots are judged on the state the shooters saw; in shooter order, whatever the
  // order they arrived in, so runs repeat exactly.
  std::vector<FireRequest> order(fires.begin(), fires.end());
  std::stable_sort(order.begin(), order.end(), [](auto& x, auto& y) { return x.shooter < y.shooter; });
  // Shots in one step are simultaneous: all are judged before any hit lands, so two
  // vehicles that fire at each other in the same step both go down, whatever their ids.
  std::vector<FireRequest> landed;
  for (const auto& f : order) {
    auto why = shot_rejection(s, w, f.shooter, f.target);
    if (!why.empty()) {
      events.push_back(event(msg::CombatEventKind::shot_rejected, w, f.shooter, f.target, why));
      continue;
    }
    auto* a = w.find(f.shooter);
    --a->missiles;
    events.push_back(event(msg::CombatEventKind::shot, w, f.shooter, f.target, "launched"));
    if (s.missile_speed_mps <= 0) {
      if (roll_hit(s, w, rng, f.shooter, f.target, events)) landed.push_back(f);
    } else {
      w.missiles.push_back({f.shooter, f.target, a->p, 0});
    }
  }
  for (const auto& f : landed) destroy(w, f.shooter, f.target, events);
  Grid g(s, std::max(s.detection_radius_m, 4 * s.vehicle_radius_m));
  g.build(w);
  move(s, w, commands, g);
  fly_missiles(s, w, rng, events);
  ++w.tick;
  w.time_s = w.tick * s.dt_s;
  referee(s, w);
}

namespace {
// One observation of `v` by `o`, or nothing if out of range or out of sight.
bool observe(const Scenario& s, const Vehicle& o, const Vehicle& v, msg::Detections& out) {
  if (v.id == o.id || !v.alive) return false;
  Vec2 d = v.p - o.p;
  if (norm2(d) > s.detection_radius_m * s.detection_radius_m || !line_of_sight(s, o.p, v.p)) return false;
  if (out.seen.size() >= 128) return false;
  msg::Detection det;
  det.vehicle_id = v.id;
  det.team = v.team;
  det.motion = {static_cast<float>(v.p.x), static_cast<float>(v.p.y), static_cast<float>(v.v.x),
                static_cast<float>(v.v.y)};
  det.range_m = static_cast<float>(norm(d));
  det.bearing_rad = static_cast<float>(angle_diff(std::atan2(d.y, d.x), o.yaw_rad));
  out.seen.push_back(det);
  return true;
}
}  // namespace

msg::Detections detect(const Scenario& s, const WorldState& w, std::uint16_t observer) {
  msg::Detections out;
  out.observer_id = observer;
  out.tick = w.tick;
  const auto* o = w.find(observer);
  if (!o || !o->alive) return out;
  for (const auto& v : w.vehicles) observe(s, *o, v, out);
  return out;
}

std::vector<msg::Detections> detect_all(const Scenario& s, const WorldState& w) {
  std::vector<msg::Detections> all(w.vehicles.size());
  Grid g(s, std::max(s.detection_radius_m, 4 * s.vehicle_radius_m));
  g.build(w);
  std::vector<int> near;
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    const auto& o = w.vehicles[i];
    all[i].observer_id = o.id;
    all[i].tick = w.tick;
    if (!o.alive) continue;
    near.clear();
    g.near(o.p, s.detection_radius_m, [&](int j) { near.push_back(j); });
    std::sort(near.begin(), near.end());  // by id, as detect() lists them
    for (int j : near) observe(s, o, w.vehicles[static_cast<std::size_t>(j)], all[i]);
  }
  return all;
}

msg::VehiclePose pose_of(const Vehicle& v, double time_s) {
  msg::VehiclePose p;
  p.vehicle_id = v.id;
  p.team = v.team;
  p.source = msg::PoseSource::mocap;
  p.motion = {static_cast<float>(v.p.x), static_cast<float>(v.p.y), static_cast<float>(v.v.x), static_cast<float>(v.v.y)};
  p.yaw_rad = static_cast<float>(v.yaw_rad);
  p.quality = 1;
  p.stamp_ns = static_cast<std::int64_t>(time_s * 1e9);
  return p;
}

std::uint64_t world_hash(const WorldState& w) {
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&](auto value) {
    unsigned char b[sizeof value];
    std::memcpy(b, &value, sizeof value);
    for (auto c : b) h = (h ^ c) * 1099511628211ull;
  };
  mix(w.tick);
  mix(static_cast<std::uint32_t>(w.outcome));
  for (const auto& v : w.vehicles) {
    mix(v.id);
    mix(v.alive);
    mix(v.missiles);
    mix(v.p.x), mix(v.p.y), mix(v.v.x), mix(v.v.y), mix(v.yaw_rad);
  }
  for (const auto& m : w.missiles) {
    mix(m.shooter), mix(m.target), mix(m.p.x), mix(m.p.y), mix(m.flight_s);
  }
  return h;
}

}  // namespace swarm::sim
