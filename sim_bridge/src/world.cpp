#include "swarm/sim/world.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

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

// Positions live on a grid of 2^-16 m (15 um): a float holds them exactly (arenas up to
// 256 m), and x -> W - x maps the grid onto itself, so a mirrored world stays the exact
// mirror of its original (tests/sim_bridge/mirror_test.cpp).
double on_grid(double x) { return std::nearbyint(x * 65536.0) / 65536.0; }
Vec2 on_grid(Vec2 p) { return {on_grid(p.x), on_grid(p.y)}; }

// A vehicle's place in its team (0-based): what the world may know of it besides its colour.
int rank_in_team(const WorldState& w, std::uint16_t id) {
  const auto* v = w.find(id);
  int r = 0;
  for (const auto& o : w.vehicles) {
    if (o.id == id) break;
    r += o.team == v->team;
  }
  return r;
}

// The hit roll of `shooter` on `target` at this step, uniform in [0, 1): a function of the
// shooter's team key, the step and the two vehicles' places in their teams, not of the order
// the shots are judged in.
double hit_roll(const WorldState& w, std::uint16_t shooter, std::uint16_t target) {
  const auto key = w.find(shooter)->team == msg::Team::red ? w.red_key : w.blue_key;
  std::uint64_t x = mix64(key ^ (static_cast<std::uint64_t>(w.tick) << 32));
  x = mix64(x ^ (static_cast<std::uint64_t>(rank_in_team(w, shooter)) << 16) ^ static_cast<std::uint64_t>(rank_in_team(w, target)));
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

// A uniform grid over the arena holding the live vehicles: neighbour queries cost
// O(neighbours) instead of O(N). Built from the positions before a step (motion reads them
// only).
class Grid {
 public:
  Grid(const Scenario& s, double cell_m)
      : cell_(cell_m), nx_(std::max(1, static_cast<int>(std::ceil(s.width_m / cell_m)))),
        ny_(std::max(1, static_cast<int>(std::ceil(s.height_m / cell_m)))),
        cells_(static_cast<std::size_t>(nx_ * ny_)) {}

  void build(const WorldState& w) {
    for (auto& c : cells_) c.clear();
    for (std::size_t i = 0; i < w.vehicles.size(); ++i)
      if (w.vehicles[i].alive) cells_[static_cast<std::size_t>(cell(w.vehicles[i].p))].push_back(static_cast<int>(i));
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
 private:
  int cell(Vec2 p) const {
    return clampy(static_cast<int>(p.y / cell_)) * nx_ + clampx(static_cast<int>(p.x / cell_));
  }
  int clampx(int x) const { return std::clamp(x, 0, nx_ - 1); }
  int clampy(int y) const { return std::clamp(y, 0, ny_ - 1); }
  double cell_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;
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

// Every vehicle moves against the positions at the start of the step (the grid is not
// updated while they move), so no vehicle moves first; two whose new places overlap both
// stay where they were. The result does not depend on the vehicles' order.
void move(const Scenario& s, WorldState& w, std::span<const Command> commands, const Grid& g) {
  const double dt = s.dt_s, vmax = s.max_speed_mps, dvmax = s.max_accel_mps2 * dt, r = s.vehicle_radius_m;
  std::vector<Vec2> to(w.vehicles.size()), vel(w.vehicles.size());
  std::vector<bool> blocked(w.vehicles.size(), false);
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    auto& veh = w.vehicles[i];
    to[i] = veh.p;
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
    int k = std::max(1, static_cast<int>(std::ceil(norm(disp) / (0.5 * r))));
    Vec2 d = disp * (1.0 / k), pos = veh.p;
    for (int n = 0; n < k; ++n) {
      Vec2 cand = on_grid(pos + d);
      if (free_at(s, w, g, i, cand)) {
        pos = cand;
      } else if (d.x != 0 && free_at(s, w, g, i, {on_grid(pos.x + d.x), pos.y})) {
        pos.x = on_grid(pos.x + d.x);
        d.y = 0;
        blocked[i] = true;
      } else if (d.y != 0 && free_at(s, w, g, i, {pos.x, on_grid(pos.y + d.y)})) {
        pos.y = on_grid(pos.y + d.y);
        d.x = 0;
        blocked[i] = true;
      } else {
        blocked[i] = true;
        break;
      }
    }
    to[i] = pos;
    vel[i] = v;
  }
  // New places are clear of every old one; where two new places overlap, both vehicles stay.
  std::vector<bool> stay(w.vehicles.size(), false);
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    if (!w.vehicles[i].alive) continue;
    g.near(to[i], 2 * r + vmax * dt, [&](int j) {  // j's old place is within its step of its new one
      auto jj = static_cast<std::size_t>(j);
      if (jj != i && w.vehicles[jj].alive && norm2(to[jj] - to[i]) < 4 * r * r) stay[i] = stay[jj] = true;
    });
  }
  for (std::size_t i = 0; i < w.vehicles.size(); ++i) {
    auto& veh = w.vehicles[i];
    if (!veh.alive) continue;
    // The velocity is the one commanded and limited unless something blocked the move (the
    // position is on the grid, the velocity not: it is exactly negated in a mirror image).
    Vec2 pos = stay[i] ? veh.p : to[i];
    veh.v = stay[i] || blocked[i] ? (pos - veh.p) * (1.0 / dt) : vel[i];
    veh.p = pos;
    if (norm2(veh.v) > 1e-12) veh.yaw_rad = std::atan2(veh.v.y, veh.v.x);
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

// Rolls the hit (hit_roll); on a hit the target is to be destroyed (the caller decides when).
bool roll_hit(const Scenario& s, const WorldState& w, std::uint16_t shooter, std::uint16_t target,
              std::vector<msg::CombatEvent>& events) {
  if (hit_roll(w, shooter, target) < s.hit_probability) {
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

// Missiles fly on the positions after the move; all are judged before any hit lands, as
// shots are, so the order of the list decides nothing but the order of the events.
void fly_missiles(const Scenario& s, WorldState& w, std::vector<msg::CombatEvent>& events) {
  std::vector<Missile> still;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> landed;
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
      if (roll_hit(s, w, m.shooter, m.target, events)) landed.emplace_back(m.shooter, m.target);
    } else if (m.flight_s >= s.missile_max_flight_s) {
      events.push_back(event(msg::CombatEventKind::miss, w, m.shooter, m.target, "missile out of fuel"));
    } else {
      still.push_back(m);
    }
  }
  for (auto [shooter, target] : landed) destroy(w, shooter, target, events);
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

MatchSeeds MatchSeeds::of(std::uint64_t match_seed) {
  Rng rng(match_seed);
  return {rng.next(), rng.next()};  // a braced list is evaluated in order: red, then blue
}

WorldState initial_world(const Scenario& s, Rng& rng) { return initial_world(s, MatchSeeds{rng.next(), rng.next()}); }

WorldState initial_world(const Scenario& s, const MatchSeeds& seeds) {
  WorldState w;
  w.red_key = mix64(seeds.red ^ 0x68697473ull);
  w.blue_key = mix64(seeds.blue ^ 0x68697473ull);
  std::uint16_t id = 1;
  for (auto [team, spec, other] : {std::tuple{msg::Team::red, &s.red, &s.blue}, std::tuple{msg::Team::blue, &s.blue, &s.red}}) {
    const Vec2 to = other->start_centre();
    for (int n = 0; n < spec->count; ++n) {
      Vehicle v;
      v.id = id++;
      v.team = team;
      v.missiles = s.missiles;
      v.alive = false;  // placed below
      const auto& b = spec->region_of(n);
      const Vec2 from = (b.box.min + b.box.max) * 0.5;
      v.yaw_rad = b.heading_deg ? *b.heading_deg * (std::numbers::pi / 180)
                                : std::atan2(to.y - from.y, to.x - from.x);  // facing the other team's start
      w.vehicles.push_back(v);
    }
  }
  Grid g(s, std::max(s.detection_radius_m, 4 * s.vehicle_radius_m));
  std::size_t i = 0;
  for (auto [spec, seed] : {std::pair{&s.red, seeds.red}, std::pair{&s.blue, seeds.blue}}) {
    Rng rng(seed);
    const auto frame = team_frame(s, *spec);
    for (int n = 0; n < spec->count; ++n, ++i) {
      // The region's corner nearest the team's side, and the way into the region from it.
      const Box& b = spec->region_of(n).box;
      const Vec2 corner = on_grid(frame.turned ? b.max : b.min), size = b.max - b.min;
      bool placed = false;
      g.build(w);  // the vehicles placed so far
      for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
        Vec2 off{on_grid(rng.uniform() * size.x), on_grid(rng.uniform() * size.y)};
        Vec2 p = corner + frame.direction(off);
        if (free_at(s, w, g, i, p)) {
          w.vehicles[i].p = p;
          w.vehicles[i].alive = true;
          placed = true;
        }
      }
      if (!placed)
        throw Error(fmt::format("scenario '{}': no free place for vehicle {} in its start region after 10000 tries "
                                "(the region is crowded or blocked)", s.name, w.vehicles[i].id));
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
          std::vector<msg::CombatEvent>& events) {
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
      if (roll_hit(s, w, f.shooter, f.target, events)) landed.push_back(f);
    } else {
      w.missiles.push_back({f.shooter, f.target, a->p, 0});
    }
  }
  for (const auto& f : landed) destroy(w, f.shooter, f.target, events);
  Grid g(s, std::max(s.detection_radius_m, 4 * s.vehicle_radius_m));
  g.build(w);
  move(s, w, commands, g);
  fly_missiles(s, w, events);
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
  mix(w.red_key);
  mix(w.blue_key);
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
