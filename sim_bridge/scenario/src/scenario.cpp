#include "swarm/sim/scenario.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::sim {
namespace {

using yaml::Fields;

Box read_box(Fields& f) {
  Box b{{f.number("x_min_m", -1e6, 1e6), f.number("y_min_m", -1e6, 1e6)},
        {f.number("x_max_m", -1e6, 1e6), f.number("y_max_m", -1e6, 1e6)}};
  return b;
}

StartBox read_start_box(Fields& f) {
  StartBox b{read_box(f), std::nullopt};
  if (auto h = f.find("heading_deg")) b.heading_deg = h->number(-360, 360);
  return b;
}

// `start:` is one region ({x_min_m: .., heading_deg: ..}) or a list of them.
std::vector<StartBox> read_starts(const yaml::Value& v) {
  std::vector<StartBox> out;
  if (v.node().IsSequence()) {
    for (const auto& item : v.items("a list of start regions {x_min_m, y_min_m, x_max_m, y_max_m, heading_deg}", 1)) {
      auto f = item.fields();
      out.push_back(read_start_box(f));
    }
  } else {
    auto f = v.fields("{x_min_m: 1, y_min_m: 1, x_max_m: 5, y_max_m: 14}");
    out.push_back(read_start_box(f));
  }
  return out;
}

// A `camera` or `onboard_camera` section's common fields.
void read_camera(Fields& c, const std::string& source, SyntheticCameraSpec& out) {
  out.enabled = true;
  out.config = data::find(c.text("config"), source);
  out.rate_hz = c.number_or("rate_hz", out.rate_hz, 0.01, 1e3);
  out.camera_id = c.integer_or("camera_id", out.camera_id, 0, 65535);
  out.exposure = c.number_or("exposure", out.exposure, 0.01, 100);
  out.blur_sigma_px = c.number_or("blur_sigma_px", out.blur_sigma_px, 0, 100);
  out.noise_sigma = c.number_or("noise_sigma", out.noise_sigma, 0, 255);
}

// `wall_tags: {size_m, z_m, tags: [{id, x_m, y_m, facing_deg}, ...]}`: ids of tag36h11, each
// once, inside the arena.
std::vector<WallTag> read_wall_tags(Fields& w, const Scenario& s) {
  std::vector<WallTag> out;
  WallTag common;
  common.size_m = w.number_or("size_m", common.size_m, 0.01, 10);
  common.z_m = w.number_or("z_m", common.z_m, 0, 100);
  for (const auto& item : w.get("tags").items("a list of tags {id, x_m, y_m, facing_deg}", 1)) {
    auto f = item.fields("{id: 100, x_m: 0.0, y_m: 2.5, facing_deg: 0}");
    WallTag t = common;
    t.id = f.integer("id", 0, 586);
    t.x_m = f.number("x_m", 0, s.width_m);
    t.y_m = f.number("y_m", 0, s.height_m);
    t.facing_deg = f.number("facing_deg", -360, 360);
    t.z_m = f.number_or("z_m", t.z_m, 0, 100);
    for (const auto& other : out)
      if (other.id == t.id) item.fail(fmt::format("tag id {} is used twice", t.id));
    out.push_back(t);
  }
  return out;
}

Scenario read_scenario(const YAML::Node& root, const std::string& source) {
  Scenario s;
  {
    Fields f(root, source);
    s.name = f.text("name");
    {
      auto a = f.sub("arena");
      s.width_m = a.number("width_m", 1, 1e4);
      s.height_m = a.number("height_m", 1, 1e4);
    }
    s.obstacles.clear();
    for (const auto& item : f.get("obstacles").items("a list of boxes or polygons")) {
      auto o = item.fields();
      if (auto pts = o.find("polygon")) {
        std::vector<Vec2> v;
        for (const auto& p : pts->items("a list of vertices [x_m, y_m]")) {
          auto xy = p.numbers(2, -1e6, 1e6);
          v.push_back({xy[0], xy[1]});
        }
        if (v.size() < 3) pts->fail("a polygon needs at least 3 vertices");
        s.obstacles.emplace_back(std::move(v));
      } else {
        auto b = read_box(o);
        if (!(b.min.x < b.max.x && b.min.y < b.max.y)) o.fail("the box is empty (min must be below max)");
        s.obstacles.push_back(Polygon::box(b));
      }
    }
    {
      auto t = f.sub("teams");
      for (auto [name, team] : {std::pair{"red", &s.red}, std::pair{"blue", &s.blue}}) {
        auto tf = t.sub(name);
        team->count = tf.integer("count", limits::kTeamSize);
        team->start = read_starts(tf.get("start"));
      }
    }
    {
      auto v = f.sub("vehicle");
      s.vehicle_radius_m = v.number("radius_m", 1e-3, 10);
      s.max_speed_mps = v.number("max_speed_mps", 1e-3, 100);
      s.max_accel_mps2 = v.number("max_accel_mps2", 1e-3, 1000);
    }
    {
      auto w = f.sub("sensor");
      s.detection_radius_m = w.number("detection_radius_m", 1e-3, 1e4);
    }
    {
      auto w = f.sub("weapon");
      s.attack_radius_m = w.number("attack_radius_m", 1e-3, 1e4);
      s.attack_sector_deg = w.number("attack_sector_deg", 1e-3, 360);
      s.missiles = w.integer("missiles", 0, 1000);
      s.hit_probability = w.number("hit_probability", 0, 1);
      s.missile_speed_mps = w.number("missile_speed_mps", 0, 1e4);
      s.missile_max_flight_s = w.number("missile_max_flight_s", 0, 1e4);
    }
    {
      auto t = f.sub("time");
      s.dt_s = t.number("dt_s", 1e-4, 10);
      s.max_steps = t.integer("max_steps", limits::kMaxSteps);
    }
    {
      auto b = f.sub("bridge");
      s.pose_rate_hz = b.number("pose_rate_hz", 0.01, 1e4);
      s.detection_rate_hz = b.number("detection_rate_hz", 0.01, 1e4);
      s.mocap_noise_m = b.number("mocap_noise_m", 0, 10);
      s.mocap_latency_s = b.number("mocap_latency_s", 0, 10);
      s.mocap_dropout_start_s = b.number("mocap_dropout_start_s", -1, 1e6);
      s.mocap_dropout_duration_s = b.number("mocap_dropout_duration_s", 0, 1e6);
      s.command_timeout_s = b.number("command_timeout_s", 1e-3, 1e3);
      s.lockstep_timeout_s = b.number("lockstep_timeout_s", 1e-3, 1e3);
    }
    if (f.has("camera")) {
      auto c = f.sub("camera");
      read_camera(c, source, s.camera);
    }
    if (f.has("wall_tags")) {
      auto w = f.sub("wall_tags");
      s.wall_tags = read_wall_tags(w, s);
    }
    if (f.has("onboard_camera")) {
      auto c = f.sub("onboard_camera");
      auto& oc = s.onboard_camera;
      oc.camera_id = 100;
      read_camera(c, source, oc);
      auto list = c.get("vehicles");
      for (const auto& v : list.items("a list of vehicle ids", 1)) {
        const int id = static_cast<int>(v.integer(1, s.vehicle_count()));
        if (std::find(oc.vehicles.begin(), oc.vehicles.end(), id) != oc.vehicles.end())
          v.fail(fmt::format("vehicle {} is listed twice", id));
        oc.vehicles.push_back(id);
      }
      if (s.wall_tags.empty()) list.fail("onboard cameras need wall_tags to see");
      for (int v : oc.vehicles) {
        if (oc.camera_of(v) > 65535)
          list.fail(fmt::format("vehicle {}'s camera id (camera_id {} + {}) is over 65535", v, oc.camera_id, v));
        if (s.camera.enabled && oc.camera_of(v) == s.camera.camera_id)
          list.fail(fmt::format("vehicle {}'s camera id {} is the overhead camera's", v, oc.camera_of(v)));
      }
    }
  }
  validate(s, source);
  return s;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source) {
  return read_scenario(yaml::parse(text, source), source);
}

void validate(const Scenario& s, const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& why) {
    throw Error(fmt::format("{}: field '{}': {}", source, field, why));
  };
  Box arena{{0, 0}, {s.width_m, s.height_m}};
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& b = s.obstacles[i].bounds();
    if (!arena.contains(b.min) || !arena.contains(b.max))
      fail(fmt::format("obstacles[{}]", i), fmt::format("lies outside the {} x {} m arena", s.width_m, s.height_m));
  }
  // Every start region in order (red's, then blue's), each checked against those before it.
  struct Region {
    std::string name;
    const char* team;
    const TeamSpec* spec;
    std::size_t index;
  };
  std::vector<Region> regions;
  for (auto [team, t] : {std::pair{"red", &s.red}, std::pair{"blue", &s.blue}}) {
    if (t->start.empty()) fail(fmt::format("teams.{}.start", team), "no start region");
    for (std::size_t j = 0; j < t->start.size(); ++j)
      regions.push_back({t->start.size() == 1 ? fmt::format("teams.{}.start", team) : fmt::format("teams.{}.start[{}]", team, j),
                         team, t, j});
  }
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const auto& [name, team, t, j] = regions[r];
    const auto& b = t->start[j].box;
    if (!(b.min.x < b.max.x && b.min.y < b.max.y)) fail(name, "the region is empty (min must be below max)");
    if (!arena.contains(b.min) || !arena.contains(b.max)) fail(name, "lies outside the arena");
    for (std::size_t q = 0; q < r; ++q)
      if (b.overlaps(regions[q].spec->start[regions[q].index].box))
        fail(name, regions[q].spec->start.size() == 1
                       ? fmt::format("overlaps the {} start region", regions[q].team)
                       : fmt::format("overlaps the {} start region {}", regions[q].team, regions[q].name));
    for (std::size_t i = 0; i < s.obstacles.size(); ++i)
      if (s.obstacles[i].touches(b)) fail(name, fmt::format("touches obstacles[{}]", i));
    const double area = (b.max.x - b.min.x) * (b.max.y - b.min.y);
    const int n = t->count_in(j);
    const double need = n * 4 * s.vehicle_radius_m * s.vehicle_radius_m * 4;
    if (area < need) fail(name, fmt::format("too small for {} vehicles of radius {} m", n, s.vehicle_radius_m));
  }
  if (s.attack_radius_m > s.detection_radius_m)
    fail("weapon.attack_radius_m", "is beyond the detection radius: a target must be detected to be hit");
  // No tunnelling: one step never moves a vehicle further than its radius.
  if (s.max_speed_mps * s.dt_s > 10 * s.vehicle_radius_m)
    fail("time.dt_s", "too long for the speed limit (a vehicle would cross 10 radii in one step)");
}

Scenario mirrored(const Scenario& s) {
  Scenario m = s;
  const TeamFrame turn{true, s.width_m, s.height_m};
  auto turned = [&](const TeamSpec& t) {
    TeamSpec u;
    u.count = t.count;
    for (const auto& b : t.start) {
      std::optional<double> h;
      if (b.heading_deg) h = *b.heading_deg > 0 ? *b.heading_deg - 180 : *b.heading_deg + 180;
      u.start.push_back({Box{turn.point(b.box.max), turn.point(b.box.min)}, h});
    }
    return u;
  };
  m.obstacles.clear();
  for (const auto& o : s.obstacles) {
    std::vector<Vec2> v;
    for (auto p : o.vertices()) v.push_back(turn.point(p));  // a half turn keeps the winding
    m.obstacles.emplace_back(std::move(v));
  }
  m.red = turned(s.blue);
  m.blue = turned(s.red);
  for (auto& t : m.wall_tags) {
    const Vec2 q = turn.point({t.x_m, t.y_m});
    t.x_m = q.x, t.y_m = q.y;
    t.facing_deg = t.facing_deg > 0 ? t.facing_deg - 180 : t.facing_deg + 180;
  }
  // the same vehicles carry the cameras: red's k-th is blue's k-th now, and the other way
  for (auto& v : m.onboard_camera.vehicles) v = v <= s.red.count ? v + m.red.count : v - s.red.count;
  return m;
}

Vec2 TeamSpec::start_centre() const {
  Vec2 sum{0, 0};
  double area = 0;
  for (const auto& b : start) {
    const double a = (b.box.max.x - b.box.min.x) * (b.box.max.y - b.box.min.y);
    sum = sum + (b.box.min + b.box.max) * (0.5 * a);
    area += a;
  }
  return area > 0 ? sum * (1 / area) : sum;
}

bool TeamSpec::starts_at(Vec2 p) const {
  for (const auto& b : start)
    if (b.box.contains(p)) return true;
  return false;
}

int TeamSpec::count_in(std::size_t j) const {
  const auto n = static_cast<int>(start.size()), k = static_cast<int>(j);
  return n == 0 ? 0 : count / n + (k < count % n ? 1 : 0);
}

TeamFrame team_frame(const Scenario& s, const TeamSpec& team) {
  // East of the centre line (on it, north of the centre); a team whose regions centre on the
  // arena's centre (interleaved starts) goes by its first region.
  const Vec2 mid{0.5 * s.width_m, 0.5 * s.height_m};
  auto east = [&](Vec2 c) { return c.x > mid.x || (c.x == mid.x && c.y > mid.y); };
  Vec2 c = team.start_centre();
  if (c == mid && !team.start.empty()) c = (team.start[0].box.min + team.start[0].box.max) * 0.5;
  return {east(c), s.width_m, s.height_m};
}

Scenario load_scenario(const std::string& path) { return read_scenario(yaml::load_file(path, "scenario"), path); }

}  // namespace swarm::sim
