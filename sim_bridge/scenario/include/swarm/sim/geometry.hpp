// Plane geometry for the arena: vectors, axis-aligned boxes and simple polygons, with the
// queries the simulation needs (circle overlap, segment crossing). Pure, no allocation
// except in Polygon construction. Units: metres, radians.
#pragma once

#include <cmath>
#include <vector>

namespace swarm::sim {

struct Vec2 {
  double x = 0, y = 0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double k) const { return {x * k, y * k}; }
  bool operator==(const Vec2&) const = default;
};
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline double norm2(Vec2 a) { return dot(a, a); }

struct Box {
  Vec2 min, max;
  bool contains(Vec2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
  bool overlaps(const Box& o) const {
    return min.x < o.max.x && o.min.x < max.x && min.y < o.max.y && o.min.y < max.y;
  }
};

// A simple polygon (convex or not), vertices in order; an obstacle blocks motion and sight.
class Polygon {
 public:
  explicit Polygon(std::vector<Vec2> vertices);
  static Polygon box(const Box& b);
  const std::vector<Vec2>& vertices() const { return v_; }
  const Box& bounds() const { return bounds_; }
  bool contains(Vec2 p) const;
  // Distance from p to the polygon's boundary.
  double boundary_distance(Vec2 p) const;
  // True if a disc of radius r centred at c touches or enters the polygon.
  bool overlaps_disc(Vec2 c, double r) const { return contains(c) || boundary_distance(c) < r; }
  // True if the segment a-b crosses or touches the polygon.
  bool blocks_segment(Vec2 a, Vec2 b) const;
  // True if the box and the polygon touch or overlap (one inside the other included).
  bool touches(const Box& b) const;

 private:
  std::vector<Vec2> v_;
  Box bounds_;
};

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
// Smallest signed difference a - b, in (-pi, pi].
double angle_diff(double a, double b);

}  // namespace swarm::sim
