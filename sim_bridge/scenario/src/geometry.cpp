#include "swarm/sim/geometry.hpp"

#include <algorithm>
#include <numbers>

namespace swarm::sim {

Polygon::Polygon(std::vector<Vec2> vertices) : v_(std::move(vertices)) {
  bounds_ = {v_.front(), v_.front()};
  for (auto p : v_) {
    bounds_.min = {std::min(bounds_.min.x, p.x), std::min(bounds_.min.y, p.y)};
    bounds_.max = {std::max(bounds_.max.x, p.x), std::max(bounds_.max.y, p.y)};
  }
}

Polygon Polygon::box(const Box& b) {
  return Polygon({b.min, {b.max.x, b.min.y}, b.max, {b.min.x, b.max.y}});
}

bool Polygon::contains(Vec2 p) const {
  if (!bounds_.contains(p)) return false;
  bool inside = false;
  for (std::size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++) {
    if ((v_[i].y > p.y) != (v_[j].y > p.y) &&
        p.x < (v_[j].x - v_[i].x) * (p.y - v_[i].y) / (v_[j].y - v_[i].y) + v_[i].x)
      inside = !inside;
  }
  return inside;
}

double Polygon::boundary_distance(Vec2 p) const {
  double d = INFINITY;
  for (std::size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++)
    d = std::min(d, point_segment_distance(p, v_[j], v_[i]));
  return d;
}

bool Polygon::blocks_segment(Vec2 a, Vec2 b) const {
  Box sb{{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}};
  if (sb.max.x < bounds_.min.x || sb.min.x > bounds_.max.x || sb.max.y < bounds_.min.y || sb.min.y > bounds_.max.y)
    return false;
  if (contains(a) || contains(b)) return true;
  for (std::size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++)
    if (segments_intersect(a, b, v_[j], v_[i])) return true;
  return false;
}

bool Polygon::touches(const Box& b) const {
  const Vec2 c[4] = {b.min, {b.max.x, b.min.y}, b.max, {b.min.x, b.max.y}};
  for (int i = 0; i < 4; ++i)
    if (blocks_segment(c[i], c[(i + 1) % 4])) return true;  // an edge, or a corner inside
  return std::any_of(v_.begin(), v_.end(), [&](Vec2 p) { return b.contains(p); });
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  Vec2 ab = b - a;
  double len2 = norm2(ab);
  double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + ab * t));
}

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto orient = [](Vec2 p, Vec2 q, Vec2 r) {
    double v = cross(q - p, r - p);
    return (v > 0) - (v < 0);
  };
  auto on_segment = [](Vec2 p, Vec2 q, Vec2 r) {  // r on p-q, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

double angle_diff(double a, double b) {
  double d = std::remainder(a - b, 2 * std::numbers::pi);
  return d <= -std::numbers::pi ? d + 2 * std::numbers::pi : d;
}

}  // namespace swarm::sim
