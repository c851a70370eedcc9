#include "swarm/agent/dwa.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace swarm::agent {
namespace {

using sim::Polygon;
using sim::Scenario;
using sim::Vec2;

constexpr double kEps = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

double point_polygon_distance(Vec2 p, const Polygon& o) {
  return o.contains(p) ? 0.0 : o.boundary_distance(p);
}

// Distance between segment a-b and polygon o (0 if they touch); returns `far` without
// looking closer when the bounding boxes are at least `far` apart.
double segment_polygon_distance(Vec2 a, Vec2 b, const Polygon& o, double far) {
  const auto& bb = o.bounds();
  if (std::min(a.x, b.x) - far > bb.max.x || std::max(a.x, b.x) + far < bb.min.x ||
      std::min(a.y, b.y) - far > bb.max.y || std::max(a.y, b.y) + far < bb.min.y)
    return far;
  if (o.blocks_segment(a, b)) return 0;
  // Disjoint segments: the closest pair involves an endpoint of one of them.
  const auto& v = o.vertices();
  double d = kInf;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    d = std::min({d, sim::point_segment_distance(a, v[j], v[i]),
                  sim::point_segment_distance(b, v[j], v[i]), sim::point_segment_distance(v[i], a, b)});
  }
  return d;
}

// The rule for every collision test: a path may not come closer than `need`, except that a
// clearance already below `need` at the start (`now`) may be kept but not reduced.
bool admissible(double along, double need, double now) { return along >= std::min(need, now) - kEps; }

// True if a disc of clearance `need` can travel straight from a to b past every obstacle
// (the arena is convex, so walls never cut a segment between two points inside it).
bool segment_clear(const Scenario& s, Vec2 a, Vec2 b, double need) {
  for (const auto& o : s.obstacles) {
    double d = segment_polygon_distance(a, b, o, need);
    if (d < need && !admissible(d, need, std::min(point_polygon_distance(a, o), point_polygon_distance(b, o))))
      return false;
  }
  return true;
}

// Convex corners of every obstacle, pushed out along the corner's bisector so that they lie
// `offset` from both adjacent edges; only those with room for the vehicle are kept.
int guide_corners(const Scenario& s, double need, double offset, std::span<Vec2> out) {
  int n = 0;
  for (const auto& o : s.obstacles) {
    const auto& v = o.vertices();
    const std::size_t m = v.size();
    if (m < 3) continue;
    double area2 = 0;
    for (std::size_t i = 0, j = m - 1; i < m; j = i++) area2 += sim::cross(v[j], v[i]);
    const double orient = area2 > 0 ? 1.0 : -1.0;  // +1: counter-clockwise
    auto outward = [orient](Vec2 e) {
      double l = sim::norm(e);
      return Vec2{orient * e.y / l, -orient * e.x / l};
    };
    for (std::size_t i = 0; i < m; ++i) {
      Vec2 prev = v[(i + m - 1) % m], cur = v[i], next = v[(i + 1) % m];
      Vec2 e1 = cur - prev, e2 = next - cur;
      if (sim::norm2(e1) == 0 || sim::norm2(e2) == 0 || orient * sim::cross(e1, e2) <= 0) continue;
      Vec2 n1 = outward(e1), n2 = outward(e2);
      Vec2 c = cur + (n1 + n2) * (offset / std::max(1 + sim::dot(n1, n2), 0.25));
      if (c.x < need || c.y < need || c.x > s.width_m - need || c.y > s.height_m - need) continue;
      bool room = true;
      for (const auto& q : s.obstacles) room = room && point_polygon_distance(c, q) >= need;
      if (!room) continue;
      if (n == static_cast<int>(out.size())) return n;
      out[static_cast<std::size_t>(n++)] = c;
    }
  }
  return n;
}

struct Aim {
  Vec2 point;
  bool is_goal = true;
};

// The goal if the straight line to it is clear, else the first corner of the shortest path
// through the guidance corners (A* with lazily tested edges); the goal when there is none.
Aim guide(const Scenario& s, const DwaParams& params, Vec2 p, Vec2 goal) {
  const double need = s.vehicle_radius_m + params.safety_margin_m;
  if (s.obstacles.empty() || segment_clear(s, p, goal, need)) return {goal, true};

  constexpr std::size_t kNodes = kMaxGuideCorners + 2;
  std::array<Vec2, kNodes> node{};
  node[0] = p;
  node[1] = goal;
  const std::size_t n =
      2 + static_cast<std::size_t>(guide_corners(s, need, need + params.corner_offset_m,
                                                 std::span<Vec2>(node).subspan(2)));
  std::array<double, kNodes> g{};
  std::array<std::size_t, kNodes> parent{};
  std::array<bool, kNodes> closed{};
  g.fill(kInf);
  g[0] = 0;
  for (;;) {
    std::size_t u = kNodes;
    double best = kInf;
    for (std::size_t i = 0; i < n; ++i) {
      if (closed[i] || g[i] == kInf) continue;
      double f = g[i] + sim::norm(goal - node[i]);
      if (f < best) {
        best = f;
        u = i;
      }
    }
    if (u == kNodes) return {goal, true};  // no path: steer straight, DWA keeps it safe
    if (u == 1) break;
    closed[u] = true;
    for (std::size_t i = 1; i < n; ++i) {
      if (closed[i]) continue;
      double c = g[u] + sim::norm(node[i] - node[u]);
      if (c < g[i] && segment_clear(s, node[u], node[i], need)) {
        g[i] = c;
        parent[i] = u;
      }
    }
  }
  std::size_t first = 1;
  while (parent[first] != 0) first = parent[first];
  return {node[first], first == 1};
}

// Distance covered while braking from `speed` at dv_max per step of dt (the sim's update).
double braking_distance_m(double speed, double dv_max, double dt) {
  double k = std::floor(speed / dv_max);
  return dt * (k * speed - dv_max * k * (k + 1) / 2);
}

Vec2 brake_command(Vec2 v, double dv_max) {
  double sp = sim::norm(v);
  return sp <= dv_max ? Vec2{} : v * (1 - dv_max / sp);
}

sim::Command to_command(Vec2 v) { return {v.x, v.y}; }

}  // namespace

DwaResult dwa(const Scenario& s, const DwaParams& params, const DwaInput& in) {
  const double dt = s.dt_s, vmax = s.max_speed_mps, amax = s.max_accel_mps2, dv_max = amax * dt;
  const double r = s.vehicle_radius_m, need = r + params.safety_margin_m;
  const double horizon = std::max(params.horizon_s, dt);
  const Vec2 p = in.p;

  DwaResult out;
  out.aim = in.goal;
  // Facing (see the header): the heading a candidate leaves, and the creep that turns round.
  const double face_dist = in.face ? sim::norm(*in.face - p) : 0;
  const bool face = face_dist > kEps;
  const Vec2 face_dir = face ? (*in.face - p) * (1 / face_dist) : Vec2{};
  const double face_cos = std::cos(s.attack_sector_deg * std::numbers::pi / 720);
  const Vec2 yaw_dir{std::cos(in.yaw_rad), std::sin(in.yaw_rad)};
  auto faces = [&](Vec2 vc) {
    const double sp = sim::norm(vc);
    return sim::dot(sp > 1e-6 ? vc * (1 / sp) : yaw_dir, face_dir) >= face_cos;
  };
  auto creep = [&]() -> std::optional<Vec2> {
    const Vec2 vc = face_dir * kCreepMps, q = p + vc * dt;
    if (sim::norm(vc - in.v) > dv_max + kEps || q.x < r || q.y < r || q.x > s.width_m - r || q.y > s.height_m - r ||
        !segment_clear(s, p, p + vc * horizon, need))
      return std::nullopt;
    return vc;
  };
  if (sim::norm(in.goal - p) <= in.stop_radius_m) {
    Vec2 stop = brake_command(in.v, dv_max);
    if (face && !faces(stop))
      if (auto c = creep()) stop = *c;
    out.command = to_command(stop);
    return out;
  }
  const Aim aim = guide(s, params, p, in.goal);
  out.aim = aim.point;
  Vec2 to_aim = aim.point - p;
  double aim_dist = sim::norm(to_aim);
  if (aim_dist < kEps) to_aim = in.goal - p, aim_dist = sim::norm(to_aim);
  const Vec2 aim_dir = to_aim * (1 / aim_dist);
  const double goal_dist = sim::norm(in.goal - p);
  const double cap = params.clearance_cap_m;

  // Wall distances now (left, right, bottom, top), for the keep-but-not-reduce rule.
  const double wall_now[4] = {p.x, s.width_m - p.x, p.y, s.height_m - p.y};

  double best_score = -kInf, best_facing_score = -kInf;
  Vec2 best_v, best_facing_v;
  auto consider = [&](Vec2 vc) {
    double sp = sim::norm(vc);
    if (sp > vmax) vc = vc * (vmax / sp), sp = vmax;
    // The swept path: the rollout, extended if braking after one step would go further.
    const double reach = std::max(sp * horizon, sp * dt + braking_distance_m(sp, dv_max, dt));
    const Vec2 end = p + vc * horizon;
    const Vec2 far_end = sp > 0 ? p + vc * (reach / sp) : p;
    double clearance = cap;
    const double wall_end[4] = {far_end.x, s.width_m - far_end.x, far_end.y, s.height_m - far_end.y};
    for (int k = 0; k < 4; ++k) {
      double along = std::min(wall_now[k], wall_end[k]);
      if (!admissible(along, need, wall_now[k])) return;
      clearance = std::min(clearance, along - r);
    }
    for (const auto& o : s.obstacles) {
      double d = segment_polygon_distance(p, far_end, o, need + cap);
      if (d < need && !admissible(d, need, point_polygon_distance(p, o))) return;
      clearance = std::min(clearance, d - r);
    }
    for (const auto& nb : in.neighbours) {
      Vec2 rel0 = p - nb.p;
      Vec2 rel1 = rel0 + (vc - nb.v) * horizon;
      double d = sim::point_segment_distance({}, rel0, rel1);
      if (!admissible(d, need + r, sim::norm(rel0))) return;
      clearance = std::min(clearance, d - 2 * r);
    }
    double progress = aim.is_goal ? goal_dist - sim::norm(in.goal - end) : sim::dot(vc * horizon, aim_dir);
    double heading = sp > kEps ? sim::dot(vc, aim_dir) / sp : 0.0;
    double score = params.w_goal * progress + params.w_clearance * std::max(clearance, 0.0) +
                   params.w_speed * sp + params.w_heading * heading;
    if (score > best_score) {
      best_score = score;
      best_v = vc;
    }
    if (face && score > best_facing_score && faces(vc)) {
      best_facing_score = score;
      best_facing_v = vc;
    }
  };

  const int n = std::max(1, params.samples_per_axis);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      // (2i - (n - 1)) / (n - 1): samples i and n - 1 - i are exact negatives, so a mirrored
      // situation samples the mirrored accelerations (tests/agent/mirror_test.cpp).
      const double m = n - 1;
      Vec2 a = n == 1 ? Vec2{} : Vec2{(2.0 * i - m) / m, (2.0 * j - m) / m} * amax;
      double an = sim::norm(a);
      if (an > amax) a = a * (amax / an);  // the sim limits |dv|, a disc
      consider(in.v + a * dt);
    }
  }
  if (n % 2 == 0) consider(in.v);
  consider(brake_command(in.v, dv_max));

  if (face && best_facing_score > -kInf) {
    out.command = to_command(best_facing_v);
    out.score = best_facing_score;
    return out;
  }
  if (face)
    if (auto c = creep()) {
      out.command = to_command(*c);
      return out;
    }
  if (best_score == -kInf) {
    out.command = to_command(brake_command(in.v, dv_max));
    out.blocked = true;
    return out;
  }
  out.command = to_command(best_v);
  out.score = best_score;
  return out;
}

}  // namespace swarm::agent
