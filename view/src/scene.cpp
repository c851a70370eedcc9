#include "swarm/view/scene.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

namespace swarm::view {
namespace {

using Json = nlohmann::json;

struct Rgba {
  double r, g, b, a;
};
constexpr Rgba kRed{0.86, 0.2, 0.2, 1}, kBlue{0.2, 0.4, 0.9, 1}, kDead{0.5, 0.5, 0.5, 0.5};
constexpr Rgba kWall{0.15, 0.15, 0.15, 1}, kObstacle{0.35, 0.35, 0.35, 1}, kText{0.05, 0.05, 0.05, 1};

Json colour(Rgba c, double alpha_scale = 1) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a * alpha_scale}}; }
Json point(double x, double y, double z = 0) { return {{"x", x}, {"y", y}, {"z", z}}; }
Json pose(double x = 0, double y = 0, double z = 0, double yaw = 0) {
  return {{"position", point(x, y, z)},
          {"orientation", {{"x", 0}, {"y", 0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}}};
}
Json stamp(std::uint64_t ns) { return {{"sec", ns / 1'000'000'000ull}, {"nsec", ns % 1'000'000'000ull}}; }

// LinePrimitive type: 0 strip, 1 loop, 2 list.
Json line(int type, Json points, Rgba c, double thickness = 0.04, double alpha_scale = 1) {
  return {{"type", type},
          {"pose", pose()},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", std::move(points)},
          {"color", colour(c, alpha_scale)},
          {"colors", Json::array()},
          {"indices", Json::array()}};
}

Json text(double x, double y, double z, const std::string& s, double size = 0.35) {
  return {{"pose", pose(x, y, z)},    {"billboard", true},      {"font_size", size},
          {"scale_invariant", false}, {"color", colour(kText)}, {"text", s}};
}

Json entity(const std::string& id, std::uint64_t time_ns) {
  return {{"timestamp", stamp(time_ns)},
          {"frame_id", "arena"},
          {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false},
          {"metadata", Json::array()},
          {"arrows", Json::array()},
          {"cubes", Json::array()},
          {"spheres", Json::array()},
          {"cylinders", Json::array()},
          {"lines", Json::array()},
          {"triangles", Json::array()},
          {"texts", Json::array()},
          {"models", Json::array()}};
}

Json circle(double x, double y, double r) {
  Json pts = Json::array();
  constexpr int kN = 32;
  for (int i = 0; i < kN; ++i) {
    const double a = 2 * std::numbers::pi * i / kN;
    pts.push_back(point(x + r * std::cos(a), y + r * std::sin(a), 0.01));
  }
  return pts;
}

Json sector(double x, double y, double yaw, double r, double full_deg) {
  Json pts = Json::array({point(x, y, 0.01)});
  constexpr int kN = 12;
  const double half = full_deg * std::numbers::pi / 360;
  for (int i = 0; i <= kN; ++i) {
    const double a = yaw - half + 2 * half * i / kN;
    pts.push_back(point(x + r * std::cos(a), y + r * std::sin(a), 0.01));
  }
  return pts;
}

Json schema_object(Json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }

}  // namespace

std::string scene_update_json(const sim::Scenario& s, const render::Snapshot& snap, std::uint64_t time_ns) {
  Json entities = Json::array();
  auto arena = entity("arena", time_ns);
  arena["lines"].push_back(
      line(1, Json::array({point(0, 0), point(s.width_m, 0), point(s.width_m, s.height_m), point(0, s.height_m)}),
           kWall, 0.06));
  for (const auto& o : s.obstacles) {
    Json pts = Json::array();
    for (const auto& v : o.vertices()) pts.push_back(point(v.x, v.y));
    arena["lines"].push_back(line(1, std::move(pts), kObstacle, 0.08));
  }
  entities.push_back(std::move(arena));

  for (const auto& v : snap.vehicles) {
    const bool red = v.team == msg::Team::red;
    const Rgba c = v.alive ? (red ? kRed : kBlue) : kDead;
    auto e = entity("vehicle/" + std::to_string(v.id), time_ns);
    e["metadata"].push_back({{"key", "team"}, {"value", red ? "red" : "blue"}});
    e["metadata"].push_back({{"key", "alive"}, {"value", v.alive ? "true" : "false"}});
    if (v.state) e["metadata"].push_back({{"key", "state"}, {"value", std::string(render::state_name(*v.state))}});
    const double r = s.vehicle_radius_m;
    e["cylinders"].push_back({{"pose", pose(v.x_m, v.y_m, 0.05, v.yaw_rad)},
                              {"size", point(2 * r, 2 * r, 0.1)},
                              {"bottom_scale", 1},
                              {"top_scale", 1},
                              {"color", colour(c)}});
    if (v.alive) {
      e["arrows"].push_back({{"pose", pose(v.x_m, v.y_m, 0.12, v.yaw_rad)},
                             {"shaft_length", 1.5 * r},
                             {"shaft_diameter", 0.06},
                             {"head_length", 0.15},
                             {"head_diameter", 0.15},
                             {"color", colour(c)}});
      e["lines"].push_back(line(1, circle(v.x_m, v.y_m, s.detection_radius_m), c, 0.02, 0.35));
      e["lines"].push_back(
          line(1, sector(v.x_m, v.y_m, v.yaw_rad, s.attack_radius_m, s.attack_sector_deg), c, 0.03, 0.7));
    }
    std::string label = (red ? "R" : "B") + std::to_string(v.id);
    if (!v.alive)
      label += " destroyed";
    else if (v.state)
      label += " " + std::string(render::state_short_name(*v.state));
    e["texts"].push_back(text(v.x_m, v.y_m + 0.45, 0.3, label));
    entities.push_back(std::move(e));
  }

  auto shots = entity("shots", time_ns);
  for (const auto& sh : snap.shots) {
    const Rgba c = sh.team == msg::Team::red ? kRed : kBlue;
    shots["lines"].push_back(
        line(0, Json::array({point(sh.from_x_m, sh.from_y_m, 0.1), point(sh.to_x_m, sh.to_y_m, 0.1)}), c, 0.05));
  }
  entities.push_back(std::move(shots));

  auto status = entity("status", time_ns);
  std::string line1 = s.name;
  if (snap.tick) line1 += " tick " + std::to_string(*snap.tick);
  if (snap.sim_time_s) line1 += " t " + std::to_string(static_cast<int>(std::floor(*snap.sim_time_s))) + " s";
  if (snap.status)
    line1 += " red " + std::to_string(snap.status->red_alive) + " blue " + std::to_string(snap.status->blue_alive);
  status["texts"].push_back(text(s.width_m / 2, s.height_m + 0.6, 0.1, line1, 0.5));
  entities.push_back(std::move(status));

  Json update{{"deletions", Json::array({{{"timestamp", stamp(time_ns)}, {"type", 1}, {"id", ""}}})},
              {"entities", std::move(entities)}};
  return update.dump();
}

std::string metrics_json(const render::Snapshot& snap, const MatchCounts& counts) {
  int red = 0, blue = 0;
  for (const auto& v : snap.vehicles)
    if (v.alive) ++(v.team == msg::Team::red ? red : blue);
  Json j{{"tick", snap.tick ? *snap.tick : 0},
         {"sim_time_s", snap.sim_time_s ? *snap.sim_time_s : 0.0},
         {"red_alive", red},
         {"blue_alive", blue},
         {"shots", counts.shots},
         {"kills", counts.kills},
         {"switches_per_min",
          counts.agent_minutes > 0 ? static_cast<double>(counts.switches) / counts.agent_minutes : 0.0}};
  return j.dump();
}

std::string scene_update_schema() {
  const Json num{{"type", "number"}}, str{{"type", "string"}}, boolean{{"type", "boolean"}};
  const Json vec3 = schema_object({{"x", num}, {"y", num}, {"z", num}});
  const Json quat = schema_object({{"x", num}, {"y", num}, {"z", num}, {"w", num}});
  const Json pose_s = schema_object({{"position", vec3}, {"orientation", quat}});
  const Json color = schema_object({{"r", num}, {"g", num}, {"b", num}, {"a", num}});
  const Json time = schema_object({{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}});
  auto array_of = [](Json item) { return Json{{"type", "array"}, {"items", std::move(item)}}; };
  const Json line_s = schema_object({{"type", {{"type", "integer"}}},
                                     {"pose", pose_s},
                                     {"thickness", num},
                                     {"scale_invariant", boolean},
                                     {"points", array_of(vec3)},
                                     {"color", color},
                                     {"colors", array_of(color)},
                                     {"indices", array_of({{"type", "integer"}})}});
  const Json arrow_s = schema_object({{"pose", pose_s},
                                      {"shaft_length", num},
                                      {"shaft_diameter", num},
                                      {"head_length", num},
                                      {"head_diameter", num},
                                      {"color", color}});
  const Json cyl_s =
      schema_object({{"pose", pose_s}, {"size", vec3}, {"bottom_scale", num}, {"top_scale", num}, {"color", color}});
  const Json text_s = schema_object({{"pose", pose_s},
                                     {"billboard", boolean},
                                     {"font_size", num},
                                     {"scale_invariant", boolean},
                                     {"color", color},
                                     {"text", str}});
  const Json kv = schema_object({{"key", str}, {"value", str}});
  const Json entity_s = schema_object({{"timestamp", time},
                                       {"frame_id", str},
                                       {"id", str},
                                       {"lifetime", time},
                                       {"frame_locked", boolean},
                                       {"metadata", array_of(kv)},
                                       {"arrows", array_of(arrow_s)},
                                       {"cylinders", array_of(cyl_s)},
                                       {"lines", array_of(line_s)},
                                       {"texts", array_of(text_s)}});
  const Json deletion = schema_object({{"timestamp", time}, {"type", {{"type", "integer"}}}, {"id", str}});
  Json s = schema_object({{"deletions", array_of(deletion)}, {"entities", array_of(entity_s)}});
  s["title"] = "foxglove.SceneUpdate";
  s["description"] = "An update to the entities of a 3D scene (the fields swarm view sends)";
  return s.dump();
}

std::string metrics_schema() {
  const Json num{{"type", "number"}};
  Json s = schema_object({{"tick", num},
                          {"sim_time_s", num},
                          {"red_alive", num},
                          {"blue_alive", num},
                          {"shots", num},
                          {"kills", num},
                          {"switches_per_min", num}});
  s["title"] = "swarm.ViewMetrics";
  return s.dump();
}

}  // namespace swarm::view
